"""Jacobians beyond the geometric one (chapter §3.9): its time derivative and the analytic Jacobian.

Both are functions of a :class:`~kinematics.robot.Robot`'s public interface (``model``, ``data``,
``coordinates``, ``frame_id``, ``check_q``, ``fk``, ``jacobian``) and never import the robot package;
the Robot binds them as the methods ``robot.jacobian_dot`` and ``robot.analytic_jacobian``.

* ``J̇ = d/dt J(q(t))`` along the joint velocity ``q̇`` (6, dof): with it the acceleration of a frame
  is ``[a; α] = J q̈ + J̇ q̇`` (the derivative of Eq. 3.212's ``ẋ = J q̇``). Pinocchio computes the
  time variation in its own velocity coordinates (``computeJointJacobiansTimeVariation``,
  ``getFrameJacobianTimeVariation``); since ``J_user = J T(q)``, where ``T`` maps user rates to
  Pinocchio's velocity (the identity but for planar and free joints), ``J̇_user = J̇ T + J Ṫ``.
* The analytic Jacobian (6, dof): rows ``[ẋ, ẏ, ż, α̇, β̇, γ̇]``, the rates of the frame origin in
  world axes and of the Euler angles that :func:`~kinematics.spatial.matrix_to_euler` returns.
  Its angular rows are ``E⁻¹ J_ω`` with ``ω = E(α, β, γ) [α̇, β̇, γ̇]``
  (:func:`~kinematics.spatial.euler.euler_rate_matrix`); E is singular at gimbal lock (Eqs. 3.80–3.82).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import Any, Protocol, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pinocchio import (
    LOCAL,
    LOCAL_WORLD_ALIGNED,
    computeJointJacobiansTimeVariation,
    getFrameJacobian,
    getFrameJacobianTimeVariation,
    updateFramePlacement,
)

from .errors import KinematicsError
from .spatial.euler import FRAMES, LOCK_TOL, ORDERS, rate_matrix, rotation_to_euler
from .validation import ROBOT, check_choice, check_kind, check_scalar

REFERENCES = {"world": LOCAL_WORLD_ALIGNED, "local": LOCAL}
_T = TypeVar("_T")


class JointLike(Protocol):
    @property
    def kind(self) -> str: ...


class CoordinatesLike(Protocol):
    """What the functions here use of :class:`~kinematics.robot.coordinates.Coordinates`."""

    @property
    def joints(self) -> Sequence[JointLike]: ...

    def to_pinocchio(self, q: NDArray[np.float64]) -> NDArray[np.float64]: ...

    def velocity_to_pinocchio(self, q: NDArray[np.float64], qdot: NDArray[np.float64]) -> NDArray[np.float64]: ...

    def jacobian_rate_to_user(self, J: NDArray[np.float64], dJ: NDArray[np.float64], q: NDArray[np.float64],
                              qdot: NDArray[np.float64]) -> NDArray[np.float64]: ...


class RobotLike(Protocol):
    """What the functions here use of a :class:`~kinematics.robot.Robot` (a protocol: no import of it)."""

    @property
    def model(self) -> Any: ...

    @property
    def data(self) -> Any: ...

    @property
    def coordinates(self) -> CoordinatesLike: ...

    def frame_id(self, frame: str | None = ..., name: str = ...) -> int: ...

    def check_q(self, q: ArrayLike, name: str = ...) -> NDArray[np.float64]: ...

    def cache(self, key: Hashable, build: Callable[..., _T], *args: Any) -> _T: ...

    def fk(self, q: ArrayLike, frame: str | None = ...) -> NDArray[np.float64]: ...

    def jacobian(self, q: ArrayLike, frame: str | None = ..., reference: str = ...) -> NDArray[np.float64]: ...


# robot is the self of the method Robot.jacobian_dot: the docstring documents the parameters after it
def jacobian_dot(robot: RobotLike, q: ArrayLike, qdot: ArrayLike, frame: str | None = None,
                 reference: str = "world") -> NDArray[np.float64]:  # numpydoc ignore=PR01
    """Time derivative ``J̇ = dJ/dt`` of the geometric Jacobian as q moves with velocity ``qdot``.

    Bound as ``robot.jacobian_dot(q, qdot, frame=None, reference="world")``. The derivative is of the very
    matrix ``robot.jacobian(q, frame, reference)`` (rows ``[vx, vy, vz, ωx, ωy, ωz]``, chapter Eq. 3.212),
    so ``[v̇; ω̇] = J q̈ + J̇ q̇`` for ``"world"``; continuous, planar and free joints included.

    Parameters
    ----------
    q : array_like, shape (dof,)
        Joint coordinates [rad or m].
    qdot : array_like, shape (dof,)
        Joint velocities [rad/s or m/s].
    frame : str, optional
        The frame; None is ``robot.ee_frame``.
    reference : {"world", "local"}, default "world"
        As for :meth:`kinematics.Robot.jacobian`.

    Returns
    -------
    ndarray, shape (6, dof)
        ``J̇``, in the units of J per second.

    Raises
    ------
    KinematicsError
        If ``q`` or ``qdot`` is not ``dof`` finite numbers, ``frame`` is unknown or ``reference`` is not one
        of the choices.
    """
    q = check_kind(robot, "robot", *ROBOT).check_q(q)
    qdot = robot.check_q(qdot, "qdot")
    fid = robot.frame_id(frame)
    rf = REFERENCES[check_choice(reference, "reference", tuple(REFERENCES))]
    model, data, coordinates = robot.model, robot.data, robot.coordinates
    if robot.cache("user_q_is_pinocchio_q", _same_coordinates, coordinates):  # revolute and prismatic joints only
        computeJointJacobiansTimeVariation(model, data, q, qdot)
        updateFramePlacement(model, data, fid)
        return getFrameJacobianTimeVariation(model, data, fid, rf).reshape(6, -1)
    v = coordinates.velocity_to_pinocchio(q, qdot)
    computeJointJacobiansTimeVariation(model, data, coordinates.to_pinocchio(q), v)
    updateFramePlacement(model, data, fid)
    J = getFrameJacobian(model, data, fid, rf).reshape(6, -1)
    dJ = getFrameJacobianTimeVariation(model, data, fid, rf).reshape(6, -1)
    return coordinates.jacobian_rate_to_user(J, dJ, q, qdot)


def _same_coordinates(coordinates: CoordinatesLike) -> bool:
    """Whether user coordinates and rates are Pinocchio's q and v (no continuous, planar or free joint)."""
    return all(joint.kind in ("revolute", "prismatic") for joint in coordinates.joints)


# robot is the self of the method Robot.analytic_jacobian: the docstring documents the parameters after it
def analytic_jacobian(robot: RobotLike, q: ArrayLike, frame: str | None = None, order: str = "ZYX",
                      euler_frame: str = "current",
                      lock_tol: float = LOCK_TOL) -> NDArray[np.float64]:  # numpydoc ignore=PR01
    """The analytic Jacobian: rows ``[ẋ, ẏ, ż, α̇, β̇, γ̇]`` per unit joint rate.

    Bound as ``robot.analytic_jacobian(q, frame=None, order="ZYX", euler_frame="current")``. Rows 0–2 are the
    velocity of the origin of ``frame`` in world axes (those of the geometric world Jacobian); rows 3–5 the
    rates of the Euler angles ``matrix_to_euler(R, order, euler_frame)`` of its orientation R, ``E⁻¹ J_ω``
    (chapter Eqs. 3.80–3.82). Near gimbal lock these rates grow like ``1/cos β`` (``1/sin β`` for proper
    Euler orders); at lock they do not exist.

    Parameters
    ----------
    q : array_like, shape (dof,)
        Joint coordinates [rad or m].
    frame : str, optional
        The frame; None is ``robot.ee_frame``.
    order : str, default "ZYX"
        One of the 12 Euler orders, as for :func:`kinematics.matrix_to_euler`.
    euler_frame : {"current", "fixed"}, default "current"
        The Euler frame, as ``frame`` of :func:`kinematics.matrix_to_euler`.
    lock_tol : float, default 1e-10
        Gimbal-lock threshold, as for :func:`kinematics.matrix_to_euler`.

    Returns
    -------
    ndarray, shape (6, dof)
        The analytic Jacobian [m/s and rad/s per rad/s or m/s].

    Raises
    ------
    KinematicsError
        If ``q`` is at gimbal lock of the chosen angles (within ``lock_tol``), or an argument is invalid.
    """
    check_kind(robot, "robot", *ROBOT)
    i, j, k = map("XYZ".index, check_choice(order, "order", ORDERS))
    check_choice(euler_frame, "euler_frame", FRAMES)
    lock_tol = check_scalar(lock_tol, "lock_tol", positive=True)
    q = robot.check_q(q)
    J = robot.jacobian(q, frame, "world")
    angles, locked = rotation_to_euler(robot.fk(q, frame)[:3, :3], (i, j, k), euler_frame, lock_tol)
    if locked:
        where = "β = ±π/2" if order[0] != order[2] else "β = 0 or π"
        raise KinematicsError(
            f"q puts the {order} Euler angles ({euler_frame} frame) of {frame or 'the end effector'} at gimbal "
            f"lock ({where}), where their rates are not defined; choose another order or use the geometric jacobian"
        )
    E = rate_matrix(angles, (i, j, k), euler_frame)
    return np.concatenate([J[:3], np.linalg.solve(E, J[3:])])
