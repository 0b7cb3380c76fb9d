"""``robot.ik_path``: a Cartesian path of N poses turned into a continuous joint path.

Each pose is solved starting from the previous solution (the first from ``q0``): analytically where the arm has
a decomposition (:mod:`kinematics.ik.analytic`) — every branch, each angle moved by whole turns to its
representative nearest the previous one, and the branch nearest the previous configuration kept, so the path
stays on one branch and never jumps by 2π — else numerically (:func:`kinematics.ik.solver.solve_ik` warm-started
from the previous solution, which stays on its branch when it can).

The report. Along a continuous joint path, consecutive configurations differ by about J⁺Δx, where Δx is the
twist between consecutive poses (so ‖Δq‖ ≤ ‖J⁺‖ ‖Δx‖ = ‖Δx‖ / σ_min(J) to first order). A step longer than
``JUMP_FACTOR`` times ‖J⁺Δx‖ is a *jump* (a change of branch): where the analytic branch nearest the previous
configuration is one, the warm-started Newton solve is tried instead (at a singularity the branch through the
previous configuration can be missing from the analytic ones: a continuum of solutions). A pose whose solution has
σ_min(J) < ``SINGULAR_BELOW`` is *near a singularity* (§3.9.3: there the joint rates grow without bound);
a pose no solution reaches is *unreachable* (the previous configuration is kept there). The message names
the stretches of each kind by pose index.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_choice, check_count, check_flag, check_rng, check_scalar
from .analytic import analytic_chain, check_fixed, check_targets
from .batch import position_errors, rotation_error, solve_ik_batch
from .collision import check_collision_free, collision_free_mask
from .nearest import held_values, nearest_row
from .protocols import IKRobot
from .result import IKBatchResult
from .solver import solve_ik

SINGULAR_BELOW = 1e-3
"""A pose whose solution has a smallest singular value of J below this is reported as near a singularity."""
JUMP_FACTOR = 3.0
"""A joint step longer than this times ‖J⁺Δx‖ (plus JUMP_SLACK) is a jump."""
JUMP_SLACK = 1e-6
"""[rad] Slack of the jump test, for steps of nearly zero length."""
PATH_METHODS = ("auto", "analytic", "dls", "pinv", "transpose")


@dataclass(frozen=True)
class IKPathResult(IKBatchResult):
    """An :class:`~kinematics.IKBatchResult` along a path, with the report of its continuity.

    Parameters
    ----------
    q : ndarray, shape (N, dof)
        The joint path [rad or m]; at an unreachable pose the previous configuration.
    success : ndarray of bool, shape (N,)
        Whether each pose is reached within ``tol`` (and, with ``collision_free``, free of self-collision).
    iterations : ndarray of int, shape (N,)
        Newton steps per pose (0 where the analytic branch was kept).
    position_error : ndarray, shape (N,)
        ``‖p_target − p(q)‖`` [m] per pose.
    orientation_error : ndarray, shape (N,)
        Rotation angle [rad] from each frame orientation to its target's.
    message : str
        The stretches that are unreachable, near a singularity, or reached by a jump, by pose index.
    singular : ndarray of bool, shape (N,)
        Poses whose solution has a smallest singular value of J below ``SINGULAR_BELOW`` (1e-3, §3.9.3).
    jumps : ndarray of bool, shape (N,)
        Poses reached by a step longer than the continuity bound (a change of branch; pose 0 never).
    method : str
        The method used: ``"analytic"``, or the numerical method.
    in_collision : ndarray of bool, shape (N,), or None, default None
        Whether each ``q`` is in self-collision, with ``collision_free``; None when not checked. Keyword only.
    """

    singular: NDArray[np.bool_]
    jumps: NDArray[np.bool_]
    method: str


def stretches(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """The runs of True in a boolean mask.

    Parameters
    ----------
    mask : ndarray of bool, shape (N,)
        The mask.

    Returns
    -------
    list of (int, int)
        ``(first, last)`` index of each run, in order.
    """
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1).tolist(), (np.flatnonzero(edges == -1) - 1).tolist(), strict=True))


def _describe(label: str, mask: NDArray[np.bool_]) -> str:
    runs = [f"{a}" if a == b else f"{a}–{b}" for a, b in stretches(mask)]
    return f"{label} at poses {', '.join(runs)}" if runs else ""


def world_twists(T_prev: NDArray[np.float64], T: NDArray[np.float64]) -> NDArray[np.float64]:
    """The world-axes twists Δx from poses ``T_prev`` to poses ``T``, in the rows of the world Jacobian.

    Parameters
    ----------
    T_prev : ndarray, shape (N, 4, 4)
        The poses stepped from.
    T : ndarray, shape (N, 4, 4)
        The poses stepped to.

    Returns
    -------
    ndarray, shape (N, 6)
        ``[p − p_prev, log(R R_prevᵀ)]`` [m, rad], linear first like the Jacobian's rows (Eq. 3.212).
    """
    return np.concatenate([T[:, :3, 3] - T_prev[:, :3, 3], rotation_error(T[:, :3, :3], T_prev[:, :3, :3])], axis=1)


def predicted_steps(robot: IKRobot, frame: str, Q_prev: NDArray[np.float64], T_prev: NDArray[np.float64],
                    T: NDArray[np.float64], free: NDArray[np.bool_]) -> NDArray[np.float64]:
    """The length ‖J⁺Δx‖ of the joint step a continuous path takes for each pose step, to first order.

    Parameters
    ----------
    robot : Robot
        The robot.
    frame : str
        The frame of the path.
    Q_prev : ndarray, shape (N, dof)
        The configurations [rad or m] stepped from.
    T_prev : ndarray, shape (N, 4, 4)
        Their poses.
    T : ndarray, shape (N, 4, 4)
        The poses stepped to.
    free : ndarray of bool, shape (dof,)
        The joints that move (held joints' columns are left out of J).

    Returns
    -------
    ndarray, shape (N,)
        ``‖J⁺Δx‖`` [rad or m], with Δx from :func:`world_twists`.
    """
    J = robot.jacobian_batch(Q_prev, frame) * free
    dq = np.linalg.pinv(J, rcond=1e-10) @ world_twists(T_prev, T)[:, :, None]
    return cast("NDArray[np.float64]", np.hypot.reduce(dq[:, :, 0], axis=1))  # no overflow for a far pose


def _too_far(robot: IKRobot, frame: str, q_prev: NDArray[np.float64], q: NDArray[np.float64],
             T_prev: NDArray[np.float64], T: NDArray[np.float64], free: NDArray[np.bool_]) -> bool:
    """Whether the step from ``q_prev`` to ``q`` is longer than the continuity bound for the pose step T_prev → T."""
    bound = predicted_steps(robot, frame, q_prev[None], T_prev[None], T[None], free)[0]
    return bool(np.linalg.norm(q - q_prev) > JUMP_FACTOR * bound + JUMP_SLACK)


# robot is the self of the method Robot.ik_path: the docstring documents the parameters after it
def solve_ik_path(robot: IKRobot, poses: ArrayLike, frame: str | None = None, q0: ArrayLike | None = None,
                  method: str = "auto", tol: float = 1e-6, fixed: Mapping[str, float] | None = None, *,
                  max_iter: int | None = None, restarts: int | None = None, respect_limits: bool = True,
                  rng: int | np.random.Generator | None = None,
                  collision_free: bool = False) -> IKPathResult:  # numpydoc ignore=PR01
    """A continuous joint path through N poses of ``frame`` (default ``robot.ee_frame``).

    Bound as ``robot.ik_path(poses, frame=None, q0=None, method="auto", tol=1e-6, fixed=None)``. Each pose is
    solved starting from the previous solution (the first from ``q0``), analytically (§3.8.2) where the arm
    has a decomposition, else by the loop of §3.9.3; the module docstring gives the continuity bounds.

    Parameters
    ----------
    poses : array_like, shape (N, 4, 4)
        Homogeneous transforms (seed Eq. 3.133) of the frame in the world, in path order.
    frame : str, optional
        The frame; None is ``robot.ee_frame``.
    q0 : array_like, shape (dof,), optional
        The configuration [rad or m] the path starts near.
    method : {"auto", "analytic", "dls", "pinv", "transpose"}, default "auto"
        ``"auto"``: analytic where the arm has a decomposition with no joint held (``fixed`` may hold the
        redundant ones), else ``"dls"``; or a method of ``robot.ik``. ``"analytic"`` on a redundant arm without
        ``fixed`` holds its last chain joints at their ``q0`` values and says so in the report.
    tol : float, default 1e-6
        Tolerance [m, rad] on both errors of each pose.
    fixed : dict of str to float, optional
        ``{joint name: value}`` of joints held by the analytic method.
    max_iter : int, optional
        Steps per start of each numerical solve, as in ``robot.ik`` (also of the warm-started Newton solves of
        the analytic method). Keyword only.
    restarts : int, optional
        Random starts after the warm start of each numerical solve, as in ``robot.ik``. Keyword only.
    respect_limits : bool, default True
        Keep every numerical iterate within the joint limits, as in ``robot.ik``. Keyword only.
    rng : int or numpy.random.Generator, optional
        Draws the random starts, one generator for the whole path; None draws fresh ones, so a path that needs
        random starts can differ from call to call: give a seed for a repeatable path. Keyword only.
    collision_free : bool, default False
        Take at each pose the nearest branch (or Newton solution) free of self-collision; poses where none is
        free count as unreachable, and ``in_collision`` reports every returned q.

    Returns
    -------
    IKPathResult
        ``q`` (N, dof) and the fields of an :class:`~kinematics.IKBatchResult`, with ``singular``,
        ``jumps`` and ``method``; the message names the unreachable stretches, those near a singularity and
        any jump.

    Raises
    ------
    KinematicsError
        If ``poses`` is not (N, 4, 4) homogeneous transforms, ``frame`` is unknown, ``q0`` is not ``dof``
        finite numbers, ``method`` is not one of the choices, ``tol`` is not positive, ``fixed`` is given to a
        numerical method, or ``method="analytic"`` for a robot with no known decomposition.
    """
    collision_free = check_collision_free(collision_free)
    fid = robot.frame_id(frame)
    T = check_targets(poses, "poses")
    if T.ndim != 3:
        raise KinematicsError(f"poses must have shape (N, 4, 4); got shape {T.shape}")
    check_choice(method, "method", PATH_METHODS)
    tol = check_scalar(tol, "tol", positive=True)
    q_prev = None if q0 is None else robot.check_q(q0, "q0").copy()
    pairs = check_fixed(robot, fixed)
    generator = check_rng(rng) if rng is not None else None  # one generator for the whole path
    max_iter = None if max_iter is None else check_count(max_iter, "max_iter", 1)
    restarts = None if restarts is None else check_count(restarts, "restarts", 0)
    respect_limits = check_flag(respect_limits, "respect_limits")
    n, dof = len(T), robot.dof
    name = robot.model.frames[fid].name
    chain, note = None, ""
    if method in ("auto", "analytic"):
        held, values, note = held_values(robot, fid, q_prev, pairs)
        if method == "auto" and note and not pairs:  # redundant: a joint held at q0 loses the poses that move it
            note = ""
        else:
            try:
                chain = analytic_chain(robot, fid, held)
                chain.solver(values)
            except KinematicsError:
                if method == "analytic":
                    raise
                chain, note = None, ""
    elif pairs:
        raise KinematicsError("fixed applies to the analytic method of ik_path")
    used = "analytic" if chain is not None else ("dls" if method == "auto" else method)
    free = np.ones(dof, dtype=bool)
    if chain is not None:
        free[list(held)] = False
    Q = np.empty((n, dof))
    success = np.zeros(n, dtype=bool)
    iterations = np.zeros(n, dtype=np.int64)
    for i in range(n):
        candidate = None
        if chain is not None:
            rows = chain.solve(T[i], values, centre=q_prev)
            if collision_free and len(rows):
                rows = rows[collision_free_mask(robot, rows)]
            if len(rows):
                candidate = rows[nearest_row(rows, q_prev)]
            if q_prev is not None and (candidate is None or
                                       _too_far(robot, name, q_prev, candidate, T[i - 1], T[i], free)):
                # at a singularity the analytic branch through q_prev may be missing (a continuum of solutions):
                # a warm-started Newton solve, with the same joints held, stays on it
                newton = solve_ik_batch(robot, T[i:i + 1], frame, q0=q_prev, tol=tol, max_iter=max_iter, restarts=0,
                                        respect_limits=respect_limits,
                                        fixed={robot.joint_names[u]: v for u, v in zip(held, values, strict=True)},
                                        collision_free=collision_free)
                q_newton = newton.q[0]
                if newton.success[0] and (candidate is None or np.linalg.norm(q_newton - q_prev)
                                          < np.linalg.norm(candidate - q_prev)):
                    candidate = q_newton
                    iterations[i] = newton.iterations[0]
        else:
            result = solve_ik(robot, T[i], frame, q0=q_prev, method=used, tol=tol, max_iter=max_iter,
                              restarts=restarts, respect_limits=respect_limits, rng=generator,
                              collision_free=collision_free)
            iterations[i] = result.iterations
            if result.success and not result.in_collision:
                candidate = result.q
        if candidate is not None:
            Q[i], success[i] = candidate, True
            q_prev = candidate.copy()
        else:
            rest = np.clip(np.zeros(dof), robot.coordinates.lower, robot.coordinates.upper)
            Q[i] = q_prev if q_prev is not None else rest
    H = robot.fk_batch(Q, name)
    position_error = position_errors(T[:, :3, 3], H[:, :3, 3])
    orientation_error = np.linalg.norm(rotation_error(T[:, :3, :3], H[:, :3, :3]), axis=1)
    success &= (position_error <= tol) & (orientation_error <= tol)
    colliding = robot.in_collision_batch(Q) if collision_free else None
    if colliding is not None:
        success &= ~colliding
    J = robot.jacobian_batch(Q, name)
    sigma_min = np.linalg.svd(J, compute_uv=False)[:, -1] if dof >= 6 else np.linalg.svd(J, compute_uv=False).min(1)
    singular = success & (sigma_min < SINGULAR_BELOW)
    jumps = np.zeros(n, dtype=bool)
    if n > 1:
        bound = predicted_steps(robot, name, Q[:-1], T[:-1], T[1:], free)
        dq = np.linalg.norm(Q[1:] - Q[:-1], axis=1)
        jumps[1:] = success[1:] & success[:-1] & (dq > JUMP_FACTOR * bound + JUMP_SLACK)
    parts = [part for part in (_describe("unreachable", ~success), _describe("near a singularity", singular),
                               _describe("a jump (change of branch)", jumps)) if part]
    message = (f"{int(success.sum())} of {n} poses solved ({used})" + (": " + "; ".join(parts) if parts else "")
               + note)
    return IKPathResult(Q, success, iterations, position_error, orientation_error, message, singular, jumps, used,
                        in_collision=colliding)
