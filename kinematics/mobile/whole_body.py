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
from ..validation import ROBOT, check_array, check_kind
from .models import WheeledRobot

if TYPE_CHECKING:  # the robot package imports Pinocchio, which kinematics.mobile does not need
    from ..robot import Robot
    from ..robot.coordinates import JointCoordinates


def _base_joint(robot: Robot, base: WheeledRobot) -> JointCoordinates:
    """The robot's one planar joint (checking that ``robot`` is a Robot and ``base`` a wheeled model)."""
    check_kind(robot, "robot", *ROBOT)
    if not isinstance(base, WheeledRobot):
        raise KinematicsError(f"base must be a WheeledRobot (e.g. kin.mobile.drive_model(description)); got "
                              f"{type(base).__name__}")
    planar = [joint for joint in robot.coordinates.joints if joint.kind == "planar"]
    if len(planar) != 1:
        raise KinematicsError(
            f"robot must have exactly one planar base joint; {robot.name!r} has {len(planar)}"
            + (f" ({', '.join(j.name for j in planar)})" if planar else "")
        )
    return planar[0]


def whole_body_velocity_map(robot: Robot, base: WheeledRobot, q: ArrayLike) -> NDArray[np.float64]:
    """The map ``T(q)`` from (base controls, other joint rates) to the rates of every coordinate.

    ``T(q) = [[G(q_base), 0], [0, I]]``, with ``G`` of the base's wheeled model (chapter Eq. 3.5) in the place
    of the planar base joint's three coordinates.

    Parameters
    ----------
    robot : Robot
        A robot with exactly one planar base joint.
    base : WheeledRobot
        The base's kinematic model.
    q : array_like, shape (dof,)
        Joint coordinates [m, rad].

    Returns
    -------
    ndarray, shape (dof, dof − 3 + m)
        ``T(q)``.

    Raises
    ------
    KinematicsError
        If ``robot`` is not a Robot with exactly one planar joint, ``base`` not a WheeledRobot, or ``q`` is not
        ``dof`` finite numbers.
    """
    u = _base_joint(robot, base).idx_user
    q = check_array(q, "q", (robot.dof,), batch=False)
    m = base.m
    T = np.zeros((robot.dof, robot.dof - 3 + m))
    T[u : u + 3, u : u + m] = base.G(q[u : u + 3])
    rest_rows = [i for i in range(robot.dof) if not u <= i < u + 3]
    rest_cols = [j for j in range(T.shape[1]) if not u <= j < u + m]
    T[rest_rows, rest_cols] = 1.0
    return T


def whole_body_names(robot: Robot, base: WheeledRobot) -> list[str]:
    """Names of the columns of :func:`whole_body_jacobian`: the base controls, then the other joints.

    Parameters
    ----------
    robot : Robot
        A robot with exactly one planar base joint.
    base : WheeledRobot
        The base's kinematic model.

    Returns
    -------
    list of str
        ``<base joint>_<control>`` in the base's place, the other names of ``robot.joint_names`` around it.

    Raises
    ------
    KinematicsError
        If ``robot`` is not a Robot with exactly one planar joint, or ``base`` not a WheeledRobot.
    """
    joint = _base_joint(robot, base)
    names = robot.joint_names
    u = joint.idx_user
    return names[:u] + [f"{joint.name}_{c}" for c in base.controls] + names[u + 3 :]


def whole_body_jacobian(
    robot: Robot, base: WheeledRobot, q: ArrayLike, frame: str | None = None, reference: str = "world"
) -> NDArray[np.float64]:
    """The whole-body Jacobian ``J_wb = J(q) T(q)`` of a manipulator on a wheeled base.

    Every velocity it produces honours the base's constraints, the nonholonomic ones of a differential
    drive included (see the module docstring).

    Parameters
    ----------
    robot : Robot
        A robot with exactly one planar base joint.
    base : WheeledRobot
        The base's kinematic model.
    q : array_like, shape (dof,)
        Joint coordinates [m, rad].
    frame : str, optional
        The frame; None is ``robot.ee_frame``.
    reference : {"world", "local"}, default "world"
        As for :meth:`kinematics.Robot.jacobian`.

    Returns
    -------
    ndarray, shape (6, dof − 3 + m)
        Rows ``[vx, vy, vz, ωx, ωy, ωz]`` of ``frame``; columns :func:`whole_body_names`, per unit of each
        control (m/s, rad/s) and of each joint rate.

    Raises
    ------
    KinematicsError
        If ``robot`` is not a Robot with exactly one planar joint, ``base`` not a WheeledRobot, or another
        argument is invalid.
    """
    T = whole_body_velocity_map(robot, base, q)  # checks robot and base first
    return robot.jacobian(q, frame, reference) @ T
