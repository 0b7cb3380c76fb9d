"""Whole-body velocity kinematics of a mobile manipulator whose base obeys a wheeled model (chapter §3.2,
§3.6.4).

The robot's coordinates hold a planar base joint ``(x, y, θ)`` and the arm's joints; its
Jacobian ``J(q)`` (6 × dof) takes ``q̇``. The base cannot move along every (ẋ, ẏ, θ̇): only
along ``G(q_base) u`` of its wheeled model. Substituting gives the whole-body Jacobian

    J_wb(q) = J(q) · T(q),   T(q) = [[G(q_base), 0], [0, I]],

whose columns are the base controls u (in the place of the base's three coordinates) and
then the other joints, in ``robot.joint_names`` order. Every velocity it produces honours the
base's constraints, the nonholonomic ones of a differential drive included.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array
from .models import WheeledRobot

if TYPE_CHECKING:  # the robot package imports Pinocchio, which kinematics.mobile does not need
    from ..robot import Robot
    from ..robot.coordinates import JointCoordinates


def _base_joint(robot: Robot) -> JointCoordinates:
    planar = [joint for joint in robot.coordinates.joints if joint.kind == "planar"]
    if len(planar) != 1:
        raise KinematicsError(
            f"robot must have exactly one planar base joint; {robot.name!r} has {len(planar)}"
            + (f" ({', '.join(j.name for j in planar)})" if planar else "")
        )
    return planar[0]


def whole_body_velocity_map(robot: Robot, base: WheeledRobot, q: ArrayLike) -> NDArray[np.float64]:
    """``T(q)`` ``(dof, dof − 3 + m)``: (base controls u, other joint rates) → q̇ of every coordinate."""
    q = check_array(q, "q", (robot.dof,), batch=False)
    u = _base_joint(robot).idx_user
    m = base.m
    T = np.zeros((robot.dof, robot.dof - 3 + m))
    T[u : u + 3, u : u + m] = base.G(q[u : u + 3])
    rest_rows = [i for i in range(robot.dof) if not u <= i < u + 3]
    rest_cols = [j for j in range(T.shape[1]) if not u <= j < u + m]
    T[rest_rows, rest_cols] = 1.0
    return T


def whole_body_names(robot: Robot, base: WheeledRobot) -> list[str]:
    """Names of the columns of :func:`whole_body_jacobian`: the base controls, then the other joints."""
    joint = _base_joint(robot)
    names = robot.joint_names
    u = joint.idx_user
    return names[:u] + [f"{joint.name}_{c}" for c in base.controls] + names[u + 3 :]


def whole_body_jacobian(
    robot: Robot, base: WheeledRobot, q: ArrayLike, frame: str | None = None, reference: str = "world"
) -> NDArray[np.float64]:
    """``J_wb = J(q) T(q)`` ``(6, dof − 3 + m)``, rows ``[vx, vy, vz, ωx, ωy, ωz]`` of ``frame``.

    ``reference`` as for ``robot.jacobian`` (``"world"``: frame-origin velocity and angular
    velocity in world axes). Columns: see :func:`whole_body_names`; units per unit of each
    control (m/s, rad/s) and of each joint rate.
    """
    return robot.jacobian(q, frame, reference) @ whole_body_velocity_map(robot, base, q)
