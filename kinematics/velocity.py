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
    """Velocity of a point A seen from the fixed frame {G}, through a moving frame {B}.

    ``V_A^G = V_B^G + R_B^G V_A^B + Ω_B^G × R_B^G P_A^B`` (chapter Eq. 3.195); with ``omega_B = 0`` this is
    Eq. 3.192, with ``v_B = v_A_B = 0`` Eq. 3.194.

    Parameters
    ----------
    v_B : array_like, shape (3,) or (N, 3)
        Velocity [m/s] of the origin of {B}, in {G}.
    R_B : array_like, shape (3, 3) or (N, 3, 3)
        Orientation ``R_B^G`` of {B} in {G}.
    omega_B : array_like, shape (3,) or (N, 3)
        Angular velocity [rad/s] of {B}, in {G}.
    p_A_B : array_like, shape (3,) or (N, 3)
        Position [m] of A in {B} coordinates.
    v_A_B : array_like, shape (3,) or (N, 3), default (0, 0, 0)
        Velocity [m/s] of A relative to {B}, in {B} coordinates.

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        ``V_A^G`` [m/s].

    Raises
    ------
    KinematicsError
        If an argument is not finite or of a wrong shape, or ``R_B`` is not a rotation.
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
    """Joint velocities ``q̇`` for a task velocity ``ẋ`` through a Jacobian.

    Parameters
    ----------
    J : array_like, shape (m, n) or (N, m, n)
        The Jacobian (any rows, e.g. the 6 × dof manipulator Jacobian).
    xdot : array_like, shape (m,) or (N, m)
        Task velocity ``J q̇`` ([m/s] and [rad/s] for the rows of a manipulator Jacobian).
    method : {"pinv", "inverse", "transpose", "dls"}, default "pinv"
        ``"inverse"``: ``J⁻¹ ẋ`` (chapter Eq. 3.223), J square and of full rank; ``"pinv"``: ``J⁺ ẋ``, the
        least-squares, minimum-norm solution; ``"transpose"``: ``Jᵀ ẋ``, the chapter's cheap stand-in for
        ``J⁻¹`` (a descent direction of ``|ẋ − J q̇|²``, not a solution); ``"dls"``: damped least squares
        ``Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ``, which stays bounded near singularities.
    damping : float, default 0.0
        ``λ`` [units of J] of ``"dls"``, > 0 there; must be 0 for the other methods.

    Returns
    -------
    ndarray, shape (n,) or (N, n)
        ``q̇`` [rad/s or m/s].

    Raises
    ------
    KinematicsError
        If ``method`` is unknown, ``damping`` does not suit it, the shapes do not match, or ``"inverse"`` is
        given a non-square or rank-deficient J (a singular configuration).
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
    """Orthonormal basis ``N`` of the null space of ``J``: ``J N = 0``, ``Nᵀ N = I``.

    Joint velocities ``q̇ = N z`` move the joints without moving the task (§3.9.3, redundancy).

    Parameters
    ----------
    J : array_like, shape (m, n)
        The Jacobian.
    tol : float, default 1e-10
        Singular values at most ``tol`` times the largest one count as zero (``NULL_SPACE_TOL``).

    Returns
    -------
    ndarray, shape (n, k)
        The basis, ``k = n − rank J`` columns.

    Raises
    ------
    KinematicsError
        If ``J`` is empty, not finite or not 2-D, or ``tol`` is negative.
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

    ``w`` is proportional to the volume of the velocity ellipsoid ``{J q̇ : |q̇| <= 1}`` and vanishes at a
    singular configuration (in floating point: a value near zero, not 0.0 exactly). For a J with more rows
    than columns (the 6 × 2 Jacobian of a planar 2R arm) ``det(J Jᵀ)`` vanishes identically; the product of
    the singular values, ``sqrt(det(Jᵀ J))``, is returned instead — select the task rows first (``J[[0, 1]]``)
    to measure the chapter's ``J_V``.

    Parameters
    ----------
    J : array_like, shape (m, n) or (N, m, n)
        The Jacobian(s).

    Returns
    -------
    numpy.float64 or ndarray, shape (N,)
        The manipulability, in the units of J to the power ``min(m, n)``.

    Raises
    ------
    KinematicsError
        If ``J`` is empty, not finite or of a wrong shape.
    """
    s = np.linalg.svd(_matrix(J), compute_uv=False)
    return np.prod(s, axis=-1)


def is_singular(J: ArrayLike, tol: float = SINGULARITY_TOL) -> bool | NDArray[np.bool_]:
    """Test whether ``J`` loses rank: its smallest singular value (of min(m, n)) is below ``tol``.

    Parameters
    ----------
    J : array_like, shape (m, n) or (N, m, n)
        The Jacobian(s).
    tol : float, default 1e-6
        Threshold [units of J] on the smallest singular value (``SINGULARITY_TOL``).

    Returns
    -------
    bool or ndarray of bool, shape (N,)
        True where singular.

    Raises
    ------
    KinematicsError
        If ``J`` is empty, not finite or of a wrong shape, or ``tol`` is negative.
    """
    tol = check_scalar(tol, "tol", nonnegative=True)
    s = np.linalg.svd(_matrix(J), compute_uv=False)
    singular = s[..., -1] < tol
    return bool(singular) if singular.ndim == 0 else singular


def task_rows(J: NDArray[np.float64], rows: Sequence[int] | None = None) -> NDArray[np.float64]:
    """Select task rows of a Jacobian; None keeps all.

    Parameters
    ----------
    J : ndarray, shape (..., 6, n)
        Jacobian(s) with rows ``[vx, vy, vz, ωx, ωy, ωz]``.
    rows : sequence of int, optional
        Distinct row indices in 0..5 (``(0, 1)`` for the planar ``J_V`` of chapter Eq. 3.208).

    Returns
    -------
    ndarray, shape (..., len(rows), n)
        The selected rows.

    Raises
    ------
    KinematicsError
        If ``rows`` are not distinct integers in 0..5.
    """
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
    """Pose error ``[p* − p; log(R* Rᵀ)]``: position and rotation vector in world axes.

    Parameters
    ----------
    H_target : ndarray, shape (4, 4)
        The target pose.
    H : ndarray, shape (4, 4)
        The current pose.

    Returns
    -------
    ndarray, shape (6,)
        Position error [m] then rotation-vector error [rad].
    """
    return np.concatenate([H_target[:3, 3] - H[:3, 3], matrix_to_rotvec(H_target[:3, :3] @ H[:3, :3].T)])


def null_space_motion(robot: RobotLike, q: ArrayLike, steps: int, step: float = 0.01, frame: str | None = None,
                      joints: ArrayLike | None = None, rows: Sequence[int] | None = None,
                      direction: ArrayLike | None = None, tol: float = POSE_TOL,
                      max_corrections: int = 10) -> NDArray[np.float64]:
    """Self-motion of a redundant arm: a joint path along which ``frame`` stays put.

    A predictor–corrector continuation on the set ``{q : fk(q) = fk(q0)}``. Predictor: a step of length
    ``step`` along the null space of the world Jacobian (§3.9.3): the previous direction (at first
    ``direction``, default the first null-space basis vector) projected onto the current null space, so
    the path does not turn back. Corrector: Newton steps ``Δq = J⁺ e`` on the pose error ``e`` until
    ``|e| <= tol``, which removes the drift a straight step makes on the curved set. Joint limits are
    not enforced.

    Parameters
    ----------
    robot : Robot
        The robot (``dof``, ``ee_frame``, ``fk``, ``jacobian`` are used).
    q : array_like, shape (dof,)
        The start configuration [rad or m].
    steps : int
        Number of steps (>= 0).
    step : float, default 0.01
        Step length [rad or m, joint-space norm], > 0.
    frame : str, optional
        The frame held still; None is ``robot.ee_frame``.
    joints : array_like of int, optional
        Indices into q of the joints allowed to move; None is all.
    rows : sequence of int, optional
        Task rows held (see :func:`task_rows`): ``(0, 1)`` holds only the x, y position of a planar arm's tip.
    direction : array_like, shape (len(joints),), optional
        The first direction; None is the first null-space basis vector.
    tol : float, default 1e-13
        Pose error [m, rad] to which each step is corrected (``POSE_TOL``).
    max_corrections : int, default 10
        Most Newton steps per step.

    Returns
    -------
    ndarray, shape (steps + 1, dof)
        The path, starting at ``q``.

    Raises
    ------
    KinematicsError
        If an argument is invalid, or the Jacobian has no null space (or ``direction`` no component in it).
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
