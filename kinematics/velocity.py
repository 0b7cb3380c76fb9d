"""Velocity kinematics (chapter §3.9): point velocities, inverse velocity, null space, singularity.

Jacobians are any ``(m, n)`` matrices — usually the ``(6, dof)`` manipulator Jacobian with rows
``[vx, vy, vz, ωx, ωy, ωz]`` (Eq. 3.212), or a selection of its rows (``J[[0, 1]]`` is the
planar ``J_V`` of Eq. 3.208). Functions on matrices accept a leading batch dimension
``(N, m, n)`` except :func:`null_space`, whose width depends on the rank.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import KinematicsError
from .spatial.axis_angle import matrix_to_rotvec
from .validation import check_array, check_choice, check_count, check_rotation, check_scalar

METHODS = ("inverse", "pinv", "transpose", "dls")
NULL_SPACE_TOL = 1e-10
"""Singular values below this fraction of the largest one count as zero in :func:`null_space`."""
SINGULARITY_TOL = 1e-6
"""A Jacobian whose smallest singular value is below this [m/rad or rad/rad] is singular."""
POSE_TOL = 1e-13
"""Pose error [m, rad] to which :func:`null_space_motion` restores the frame after each step."""


class RobotLike(Protocol):
    """What :func:`null_space_motion` uses of a :class:`~kinematics.robot.Robot` (a protocol: the
    algorithms never import the robot package)."""

    @property
    def dof(self) -> int: ...

    @property
    def ee_frame(self) -> str: ...

    def fk(self, q: ArrayLike, frame: str | None = ...) -> NDArray[np.float64]: ...

    def jacobian(self, q: ArrayLike, frame: str | None = ..., reference: str = ...) -> NDArray[np.float64]: ...


def point_velocity(
    v_B: ArrayLike, R_B: ArrayLike, omega_B: ArrayLike, p_A_B: ArrayLike, v_A_B: ArrayLike = (0.0, 0.0, 0.0)
) -> NDArray[np.float64]:
    """Velocity ``V_A^G`` [m/s] of a point A seen from the fixed frame {G} (Eq. 3.195).

    ``V_A^G = V_B^G + R_B^G V_A^B + Ω_B^G × R_B^G P_A^B``: frame {B} has origin velocity
    ``v_B`` [m/s], orientation ``R_B`` and angular velocity ``omega_B`` [rad/s], all in {G};
    A sits at ``p_A_B`` [m] and moves with ``v_A_B`` [m/s], both in {B} coordinates. With
    ``omega_B = 0`` this is Eq. 3.192; with ``v_B = v_A_B = 0`` it is Eq. 3.194.
    """
    v_B, omega_B = check_array(v_B, "v_B", (3,)), check_array(omega_B, "omega_B", (3,))
    p, v_A = check_array(p_A_B, "p_A_B", (3,)), check_array(v_A_B, "v_A_B", (3,))
    R = check_rotation(R_B, "R_B")
    r = np.einsum("...ij,...j->...i", R, p)  # P_A^B turned into {G} axes
    return v_B + np.einsum("...ij,...j->...i", R, v_A) + np.cross(omega_B, r)


def _matrix(J: ArrayLike) -> NDArray[np.float64]:
    J = check_array(J, "J", (None, None))
    if 0 in J.shape[-2:]:
        raise KinematicsError(f"J must have at least one row and one column; got shape {J.shape}")
    return J


def inverse_velocity(J: ArrayLike, xdot: ArrayLike, method: str = "pinv", damping: float = 0.0) -> NDArray[np.float64]:
    """Joint velocities ``q̇`` (n,) for a task velocity ``ẋ`` (m,) through ``J`` (m, n) (Eq. 3.223).

    ``method``:

    * ``"inverse"``: ``J⁻¹ ẋ`` (Eq. 3.223); ``J`` must be square and of full rank;
    * ``"pinv"``: ``J⁺ ẋ``, the least-squares, minimum-norm solution;
    * ``"transpose"``: ``Jᵀ ẋ``, the chapter's cheap stand-in for ``J⁻¹`` (a descent direction
      of ``|ẋ − J q̇|²``, not a solution);
    * ``"dls"``: damped least squares ``Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ`` with ``λ = damping > 0``, which
      stays bounded near singularities.

    ``damping`` [same units as J] is used by ``"dls"`` only and must be 0 for the others.
    """
    check_choice(method, "method", METHODS)
    J = _matrix(J)
    m, n = J.shape[-2:]
    xdot = check_array(xdot, "xdot", (m,))
    damping = check_scalar(damping, "damping", nonnegative=True)
    if method == "dls" and damping == 0.0:
        raise KinematicsError("damping must be > 0 for method 'dls' (it is λ in Jᵀ(JJᵀ + λ²I)⁻¹); got 0.0")
    if method != "dls" and damping != 0.0:
        raise KinematicsError(f"damping applies only to method 'dls'; got damping={damping} with method {method!r}")
    if method == "inverse":
        if m != n:
            raise KinematicsError(f"method 'inverse' needs a square J; got shape {J.shape} (use 'pinv' or 'dls')")
        rank = np.min(np.linalg.matrix_rank(J))
        if rank < n:
            raise KinematicsError(
                f"method 'inverse' needs J of full rank {n}; got rank {rank} "
                "(a singular configuration: use 'pinv' or 'dls')"
            )
        return cast("NDArray[np.float64]", np.linalg.solve(J, xdot[..., None])[..., 0])  # numpy's stubs: `floating`
    Jt = np.swapaxes(J, -1, -2)
    if method == "transpose":
        return _apply(Jt, xdot)
    if method == "pinv":
        return _apply(np.linalg.pinv(J), xdot)
    A = J @ Jt + damping**2 * np.eye(m)
    return _apply(Jt, np.linalg.solve(A, xdot[..., None])[..., 0])


def _apply(A: NDArray[np.floating[Any]], x: NDArray[np.floating[Any]]) -> NDArray[np.float64]:
    return np.einsum("...ij,...j->...i", A, x)


def null_space(J: ArrayLike, tol: float = NULL_SPACE_TOL) -> NDArray[np.float64]:
    """Orthonormal basis ``N`` (n, k) of the null space of ``J`` (m, n): ``J N = 0``, ``Nᵀ N = I``.

    ``k = n − rank J``, the rank counting singular values above ``tol`` times the largest one.
    Joint velocities ``q̇ = N z`` move the joints without moving the task (§3.9.3, redundancy).
    """
    J = check_array(J, "J", (None, None), batch=False)
    if 0 in J.shape:
        raise KinematicsError(f"J must have at least one row and one column; got shape {J.shape}")
    tol = check_scalar(tol, "tol", nonnegative=True)
    _, s, Vt = np.linalg.svd(J)
    rank = int(np.sum(s > tol * s[0])) if s[0] > 0 else 0
    return Vt[rank:].T.copy()


def manipulability(J: ArrayLike) -> np.float64 | NDArray[np.float64]:
    """Yoshikawa's manipulability ``w = sqrt(det(J Jᵀ))``, the product of the singular values of J.

    ``w`` is proportional to the volume of the velocity ellipsoid ``{J q̇ : |q̇| <= 1}`` and is zero
    exactly at a singular configuration. For a J with more rows than columns (e.g. the 6 × 2
    Jacobian of a planar 2R arm) ``det(J Jᵀ)`` vanishes identically; the product of the singular
    values, ``sqrt(det(Jᵀ J))``, is returned instead — select the task rows first (``J[[0, 1]]``)
    to measure the chapter's ``J_V``. Returns a float, or an array ``(N,)`` for a batch.
    """
    s = np.linalg.svd(_matrix(J), compute_uv=False)
    return np.prod(s, axis=-1)


def is_singular(J: ArrayLike, tol: float = SINGULARITY_TOL) -> bool | NDArray[np.bool_]:
    """True where the smallest singular value of ``J`` (of its min(m, n)) is below ``tol``, i.e. J loses rank."""
    tol = check_scalar(tol, "tol", nonnegative=True)
    s = np.linalg.svd(_matrix(J), compute_uv=False)
    singular = s[..., -1] < tol
    return bool(singular) if singular.ndim == 0 else singular


def task_rows(J: NDArray[np.float64], rows: Sequence[int] | None = None) -> NDArray[np.float64]:
    """The rows ``rows`` (distinct indices into the 6 rows ``[vx, vy, vz, ωx, ωy, ωz]``) of ``J``; None keeps all."""
    if rows is None:
        return J
    try:
        index = [int(r) for r in rows]
        valid = (
            len(index) > 0
            and not any(isinstance(r, (bool, np.bool_)) for r in rows)
            and len(set(index)) == len(index)
            # not strict: a one-shot iterator of rows is spent by now, and zip pairs nothing (as it always did)
            and all(r == i and 0 <= i < 6 for r, i in zip(rows, index, strict=False))
        )
    except (TypeError, ValueError):
        valid = False
    if not valid:
        raise KinematicsError(f"rows must be distinct row indices in 0..5 (e.g. (0, 1) for vx, vy); got {rows!r:.80}")
    return J[..., index, :]


def pose_error(H_target: NDArray[np.float64], H: NDArray[np.float64]) -> NDArray[np.float64]:
    """``[p* − p; log(R* Rᵀ)]`` (6,): position [m] and rotation-vector [rad] error in world axes."""
    return np.concatenate([H_target[:3, 3] - H[:3, 3], matrix_to_rotvec(H_target[:3, :3] @ H[:3, :3].T)])


def null_space_motion(robot: RobotLike, q: ArrayLike, steps: int, step: float = 0.01, frame: str | None = None,
                      joints: ArrayLike | None = None, rows: Sequence[int] | None = None,
                      direction: ArrayLike | None = None, tol: float = POSE_TOL,
                      max_corrections: int = 10) -> NDArray[np.float64]:
    """Self-motion of a redundant arm: a joint path ``(steps + 1, dof)`` along which ``frame`` stays put.

    A predictor–corrector continuation on the set ``{q : fk(q) = fk(q0)}``. Predictor: a step of
    length ``step`` [rad or m, joint-space norm] along the null space of the world Jacobian
    (§3.9.3): the previous direction (at first ``direction``, default the first null-space
    basis vector) projected onto the current null space, so the path does not turn back.
    Corrector: Newton steps ``Δq = J⁺ e`` on the pose error ``e`` (position, rotation vector)
    until ``|e| <= tol``, which removes the drift a straight step makes on the curved set.
    ``joints`` (indices into q, default all) are the joints allowed to move; the others stay fixed.
    ``rows`` (see :func:`task_rows`) restricts the task, e.g. ``(0, 1)`` holds only the x, y
    position of a planar arm's tip. Joint limits are not enforced.
    """
    # ndarray.copy() is Any to mypy on Python 3.10 (numpy's stubs use typing.Self)
    q = cast("NDArray[np.float64]", check_array(q, "q", (robot.dof,), batch=False).copy())
    joints = np.arange(robot.dof) if joints is None else np.asarray(joints, dtype=int)
    step = check_scalar(step, "step", positive=True)
    H_goal = robot.fk(q, frame)
    d = None if direction is None else check_array(direction, "direction", (len(joints),), batch=False)
    path = [q.copy()]
    for k in range(check_count(steps, "steps", 0)):
        N = null_space(task_rows(robot.jacobian(q, frame), rows)[:, joints])
        if N.shape[1] == 0:
            raise KinematicsError(
                f"the Jacobian of {frame or robot.ee_frame} has no null space at step {k}: no self-motion"
            )
        d = N[:, 0] if d is None else N @ (N.T @ d)
        if np.linalg.norm(d) < 1e-12:
            raise KinematicsError(f"direction has no component in the null space at step {k}")
        d = d / np.linalg.norm(d)
        q[joints] += step * d
        for _ in range(max_corrections):
            e = task_rows(pose_error(H_goal, robot.fk(q, frame))[:, None], rows)[:, 0]
            if np.linalg.norm(e) <= tol:
                break
            q[joints] += np.linalg.pinv(task_rows(robot.jacobian(q, frame), rows)[:, joints]) @ e
        path.append(q.copy())
    return np.array(path)
