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

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_choice, check_scalar
from .analytic import analytic_chain, check_fixed, check_targets
from .batch import BatchRobot, rotation_error, solve_ik_batch
from .collision import check_collision_free, collision_free_mask
from .nearest import held_values, nearest_row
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
    """An :class:`IKBatchResult` along a path, with the report: ``singular`` (N,) poses near a singularity,
    ``jumps`` (N,) poses reached by a step longer than the continuity bound (pose 0 never), ``method`` used."""

    singular: NDArray[np.bool_]
    jumps: NDArray[np.bool_]
    method: str


def stretches(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """Runs of True in ``mask`` as (first, last) index pairs."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1).tolist(), (np.flatnonzero(edges == -1) - 1).tolist(), strict=True))


def _describe(label: str, mask: NDArray[np.bool_]) -> str:
    runs = [f"{a}" if a == b else f"{a}–{b}" for a, b in stretches(mask)]
    return f"{label} at poses {', '.join(runs)}" if runs else ""


def world_twists(T_prev: NDArray[np.float64], T: NDArray[np.float64]) -> NDArray[np.float64]:
    """Δx (N, 6) from poses T_prev to T (N, 4, 4): [p − p_prev, log(R R_prevᵀ)] in world axes, the rows of the
    world Jacobian."""
    return np.concatenate([T[:, :3, 3] - T_prev[:, :3, 3], rotation_error(T[:, :3, :3], T_prev[:, :3, :3])], axis=1)


def predicted_steps(robot: BatchRobot, frame: str, Q_prev: NDArray[np.float64], T_prev: NDArray[np.float64],
                    T: NDArray[np.float64], free: NDArray[np.bool_]) -> NDArray[np.float64]:
    """‖J⁺Δx‖ (N,): the length of the joint step that a continuous path takes from each of ``Q_prev`` for the
    pose step T_prev → T, to first order, with the joints of ``free`` (dof,) moving."""
    J = robot.jacobian_batch(Q_prev, frame) * free
    dq = np.linalg.pinv(J, rcond=1e-10) @ world_twists(T_prev, T)[:, :, None]
    return np.linalg.norm(dq[:, :, 0], axis=1)


def _too_far(robot: BatchRobot, frame: str, q_prev: NDArray[np.float64], q: NDArray[np.float64],
             T_prev: NDArray[np.float64], T: NDArray[np.float64], free: NDArray[np.bool_]) -> bool:
    """Whether the step from ``q_prev`` to ``q`` is longer than the continuity bound for the pose step T_prev → T."""
    bound = predicted_steps(robot, frame, q_prev[None], T_prev[None], T[None], free)[0]
    return bool(np.linalg.norm(q - q_prev) > JUMP_FACTOR * bound + JUMP_SLACK)


def solve_ik_path(robot: BatchRobot, poses: ArrayLike, frame: str | None = None, q0: ArrayLike | None = None,
                  method: str = "auto", tol: float = 1e-6, fixed: Mapping[str, float] | None = None, *,
                  collision_free: bool = False) -> IKPathResult:
    """A continuous joint path ``q`` (N, dof) through the N poses (N, 4, 4) of ``frame`` (default
    ``robot.ee_frame``), each solve started from the previous solution (the first from ``q0``).

    ``method``: ``"auto"`` (analytic where the arm has a decomposition, else ``"dls"``), ``"analytic"``, or a
    numerical method of ``robot.ik``; ``fixed`` holds joints for the analytic method. Returns an
    :class:`IKPathResult` whose message reports the unreachable stretches, those near a singularity and any
    jump (see the module docstring for the bounds). ``collision_free=True``: each pose takes the nearest
    branch (or Newton solution) free of self-collision; poses where none is free count as unreachable, and
    ``in_collision`` reports every returned q.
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
    n, dof = len(T), robot.dof
    name = robot.model.frames[fid].name
    chain, note = None, ""
    if method in ("auto", "analytic"):
        held, values, note = held_values(robot, fid, q_prev, pairs)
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
                rows = rows[collision_free_mask(robot, rows)]  # type: ignore[arg-type]  # a Robot has in_collision_batch
            if len(rows):
                candidate = rows[nearest_row(rows, q_prev)]
            if q_prev is not None and (candidate is None or
                                       _too_far(robot, name, q_prev, candidate, T[i - 1], T[i], free)):
                # at a singularity the analytic branch through q_prev may be missing (a continuum of solutions):
                # a warm-started Newton solve, with the same joints held, stays on it
                newton = solve_ik_batch(robot, T[i:i + 1], frame, q0=q_prev, tol=tol, restarts=0,
                                        fixed={robot.joint_names[u]: v for u, v in zip(held, values, strict=True)},
                                        collision_free=collision_free)
                q_newton = newton.q[0]
                if newton.success[0] and (candidate is None or np.linalg.norm(q_newton - q_prev)
                                          < np.linalg.norm(candidate - q_prev)):
                    candidate = q_newton
                    iterations[i] = newton.iterations[0]
        else:
            result = solve_ik(robot, T[i], frame, q0=q_prev, method=used, tol=tol,  # type: ignore[arg-type]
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
    position_error = np.linalg.norm(T[:, :3, 3] - H[:, :3, 3], axis=1)
    orientation_error = np.linalg.norm(rotation_error(T[:, :3, :3], H[:, :3, :3]), axis=1)
    success &= (position_error <= tol) & (orientation_error <= tol)
    colliding = robot.in_collision_batch(Q) if collision_free else None  # type: ignore[attr-defined]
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
