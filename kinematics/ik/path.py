"""``robot.ik_path``: a Cartesian path of N poses turned into a continuous joint path.

Each pose is solved starting from the previous solution (the first from ``q0``): analytically where the arm has
a decomposition (:mod:`kinematics.ik.analytic`) — every branch, each angle moved by whole turns to its
representative nearest the previous one, and the branch nearest the previous configuration kept, so the path
stays on one branch and never jumps by 2π — else numerically (:func:`kinematics.ik.solver.solve_ik` warm-started
from the previous solution, which stays on its branch when it can).

The report. Along a continuous joint path, consecutive configurations differ by about J⁺Δx, where Δx is the
twist between consecutive poses: ‖Δq‖ ≤ ‖J⁺‖ ‖Δx‖ = ‖Δx‖ / σ_min(J) to first order. A step that exceeds
this bound by more than ``JUMP_FACTOR`` is a *jump* (a change of branch); a pose whose solution has
σ_min(J) < ``SINGULAR_BELOW`` is *near a singularity* (§3.9.3: there the joint rates grow without bound);
a pose no solution reaches is *unreachable* (the previous configuration is kept there). The message names
the stretches of each kind by pose index.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_choice, check_scalar
from .analytic import analytic_chain, check_fixed, check_targets
from .batch import BatchRobot, rotation_error
from .nearest import held_values, nearest_row
from .result import IKBatchResult
from .solver import solve_ik

SINGULAR_BELOW = 1e-3
"""A pose whose solution has a smallest singular value of J below this is reported as near a singularity."""
JUMP_FACTOR = 3.0
"""A joint step longer than this times ‖Δx‖/σ_min(J) (plus JUMP_SLACK) is reported as a jump."""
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


def solve_ik_path(robot: BatchRobot, poses: ArrayLike, frame: str | None = None, q0: ArrayLike | None = None,
                  method: str = "auto", tol: float = 1e-6, fixed: Mapping[str, float] | None = None) -> IKPathResult:
    """A continuous joint path ``q`` (N, dof) through the N poses (N, 4, 4) of ``frame`` (default
    ``robot.ee_frame``), each solve started from the previous solution (the first from ``q0``).

    ``method``: ``"auto"`` (analytic where the arm has a decomposition, else ``"dls"``), ``"analytic"``, or a
    numerical method of ``robot.ik``; ``fixed`` holds joints for the analytic method. Returns an
    :class:`IKPathResult` whose message reports the unreachable stretches, those near a singularity and any
    jump (see the module docstring for the bounds).
    """
    fid = robot.frame_id(frame)
    T = check_targets(poses, "poses")
    if T.ndim != 3:
        raise KinematicsError(f"poses must have shape (N, 4, 4); got shape {T.shape}")
    check_choice(method, "method", PATH_METHODS)
    tol = check_scalar(tol, "tol", positive=True)
    q_prev = None if q0 is None else robot.check_q(q0, "q0").copy()
    pairs = check_fixed(robot, fixed)
    n, dof = len(T), robot.dof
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
    Q = np.empty((n, dof))
    success = np.zeros(n, dtype=bool)
    iterations = np.zeros(n, dtype=np.int64)
    for i in range(n):
        if chain is not None:
            rows = chain.solve(T[i], values, centre=q_prev)
            if len(rows):
                Q[i], success[i] = rows[nearest_row(rows, q_prev)], True
            else:
                Q[i] = chain.base_row if q_prev is None else q_prev
        else:
            result = solve_ik(robot, T[i], frame, q0=q_prev, method=used, tol=tol)  # type: ignore[arg-type]
            Q[i], success[i], iterations[i] = result.q, result.success, result.iterations
            if not result.success and q_prev is not None:
                Q[i] = q_prev
        if success[i]:
            q_prev = Q[i].copy()
    name = robot.model.frames[fid].name
    H = robot.fk_batch(Q, name)
    position_error = np.linalg.norm(T[:, :3, 3] - H[:, :3, 3], axis=1)
    orientation_error = np.linalg.norm(rotation_error(T[:, :3, :3], H[:, :3, :3]), axis=1)
    success &= (position_error <= tol) & (orientation_error <= tol)
    J = robot.jacobian_batch(Q, name)
    sigma_min = np.linalg.svd(J, compute_uv=False)[:, -1] if dof >= 6 else np.linalg.svd(J, compute_uv=False).min(1)
    singular = success & (sigma_min < SINGULAR_BELOW)
    jumps = np.zeros(n, dtype=bool)
    if n > 1:
        twist = np.array([pin.log6(pin.SE3(T[i]).actInv(pin.SE3(T[i + 1]))).vector for i in range(n - 1)])
        dx = np.linalg.norm(twist, axis=1)
        dq = np.linalg.norm(Q[1:] - Q[:-1], axis=1)
        bound = dx / np.maximum(np.minimum(sigma_min[1:], sigma_min[:-1]), 1e-12)
        jumps[1:] = success[1:] & success[:-1] & (dq > JUMP_FACTOR * bound + JUMP_SLACK)
    parts = [part for part in (_describe("unreachable", ~success), _describe("near a singularity", singular),
                               _describe("a jump (change of branch)", jumps)) if part]
    message = (f"{int(success.sum())} of {n} poses solved ({used})" + (": " + "; ".join(parts) if parts else "")
               + note)
    return IKPathResult(Q, success, iterations, position_error, orientation_error, message, singular, jumps, used)
