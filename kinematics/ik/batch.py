"""Inverse kinematics of many targets at once, vectorised over the targets with numpy.

The numerical method is the loop of :mod:`kinematics.ik.solver` (chapter §3.9.3, steps 1–5) run on all
targets together: one batched forward-kinematics-and-Jacobian pass per iteration
(:meth:`~kinematics.robot.chain_fk.ChainFK.lanes`, Eq. 3.216), the world-axes error
e = [p_G − p, log(R_G Rᵀ)] of every target, and one batched increment:

* ``"dls"`` — damped least squares Δq = Jᵀ(JJᵀ + λI)⁻¹e (or (JᵀJ + λI)⁻¹Jᵀe with fewer joints than task
  rows), λ = w·½‖e‖² (Chan and Sugihara), undamped near the target (‖e‖² below GAUSS_NEWTON_BELOW), where the
  step is Newton's;
* ``"pinv"`` — Δq = J⁺e; ``"transpose"`` — Δq = αJᵀe with Buss's α.

Each target carries its own state: a target leaves the batch as soon as both errors are within ``tol``
(a per-target convergence mask), and a start that stalls (‖e‖ not down by 10 % within ``patience`` steps) or
runs out of ``max_iter`` steps ends for that target alone. Only the targets whose start failed are started
again — from the seed table's next entries, then from random configurations drawn from ``rng`` — up to
``restarts`` times; a target still far after a few steps races further starts on extra lanes, since a pass
costs about as much for a few lanes as for hundreds (the last targets would otherwise keep many passes going).
Limits are kept as in ``robot.ik``: each iterate is projected onto them (whole turns for a revolute angle where
they suffice, else clamping), and joints at a stop that the step pushes further out are held there while the
step is solved again without them. The first start is ``q0`` (one configuration for all, or one per target), or, without
it, the nearest entry of the robot's seed table (:meth:`~kinematics.ik.seeds.SeedTable.nearest`).

Fewer than SMALL_BATCH targets (with no joint held) are solved one by one by ``robot.ik``'s solver instead: a
batched pass costs about as much as four single solves, so a batch of a few targets would be slower than a loop.

``method="analytic"`` takes every target to the analytic solver (:mod:`kinematics.ik.analytic`: EAIK's batched
call, then the limits, forward-kinematics verification and the branch nearest ``q0`` vectorised over all
branches of all targets).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from math import inf
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..spatial.quaternions import rotation_to_quat, unit_quat_to_axis_angle
from ..validation import check_array, check_choice, check_count, check_flag, check_rng, check_scalar
from .analytic import (
    BATCH_THREADS,
    MAX_JOINTS,
    analytic_chain,
    chain_joints,
    check_fixed,
    check_targets,
    held_within_limits,
    hold_value,
    redundant_hold,
    representatives,
)
from .collision import check_collision_free
from .protocols import IKRobot
from .result import IKBatchResult, IKResult
from .solver import (
    DAMPING,
    FAR_TARGET,
    GAUSS_NEWTON_BELOW,
    MAX_ITER,
    MIN_DAMPING,
    PATIENCE,
    PROGRESS,
    Chain,
    chain,
    solve_ik,
)

METHODS = ("dls", "pinv", "transpose", "analytic")
COLLISION_RETRIES = 20
"""Random starts per target in self-collision that ``collision_free`` tries when joints are held."""
BATCH_RESTARTS = 40
"""Default extra starts per target (a target's racing lanes share them)."""
BATCH_TABLE_STARTS = 4
"""Starts from the seed table's nearest entries before random ones (robot.ik takes two)."""
SMALL_BATCH = 64
"""Fewer targets than this (and no held joints) are solved one by one by ``robot.ik``'s solver: a batched pass
costs about as much as four single solves (measured crossover ≈ 60 targets on the UR5 and the Panda)."""
HANDOFF_LANES = 16
HANDOFF_FRACTION = 50
"""When no more than max(HANDOFF_LANES, N / HANDOFF_FRACTION) lanes are left, they are finished one by one by the
single-target solver (its own seed table and restarts): a batched pass costs about as much for a few lanes as
for hundreds."""
RACE_AFTER = 5
RACE_LANES = 512
RACE_MAX = 8
"""A target whose lanes have not converged after RACE_AFTER steps races another lane from its next start, pass
by pass, up to max(2, RACE_LANES / targets left) lanes (at most RACE_MAX): a pass costs about as much for a few
lanes as for hundreds, so the last targets try several starts at once rather than one after another."""
STEP_LIMIT = 1e6
"""[rad² or m²] An undamped step longer than this, or not finite, is taken again with damping: J was singular."""


def rotation_error(R_target: NDArray[np.float64], R: NDArray[np.float64]) -> NDArray[np.float64]:
    """World-axes rotation vectors of ``R_target Rᵀ``: the log map, angles in [0, π].

    θ = atan2(‖v‖, (tr E − 1)/2) with v = vee(E − Eᵀ)/2 = sin θ · axis, and the rotation vector θ v/‖v‖. Its
    absolute error is about ε θ/sin θ, so only within HALF_TURN_SINE of a half turn, where v loses the axis, is
    the quaternion route (Shepperd's method) taken instead.

    Parameters
    ----------
    R_target : ndarray, shape (N, 3, 3)
        Target orientations.
    R : ndarray, shape (N, 3, 3)
        Current orientations.

    Returns
    -------
    ndarray, shape (N, 3)
        ``θ · axis`` [rad] of each rotation from ``R`` to ``R_target``, in world axes.
    """
    lanes = [np.ascontiguousarray(M.transpose(1, 2, 0)) for M in (R_target, R)]  # einsum is slow on strided lanes
    return rotation_error_lanes(*lanes).T


def position_errors(P_target: NDArray[np.float64], P: NDArray[np.float64]) -> NDArray[np.float64]:
    """``‖P_target − P‖`` per row, without overflow for far targets (``np.hypot``, not the root of a square).

    Parameters
    ----------
    P_target : ndarray, shape (N, 3)
        Target positions [m].
    P : ndarray, shape (N, 3)
        Reached positions [m].

    Returns
    -------
    ndarray, shape (N,)
        The distances [m].
    """
    return cast("NDArray[np.float64]", np.hypot.reduce(P_target - P, axis=1))


def rotation_error_lanes(R_target: NDArray[np.float64], R: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`rotation_error` with the rotations on the last axis.

    Parameters
    ----------
    R_target : ndarray, shape (3, 3, N)
        Target orientations, C-contiguous (einsum is slow on strided ones).
    R : ndarray, shape (3, 3, N)
        Current orientations.

    Returns
    -------
    ndarray, shape (3, N)
        ``θ · axis`` [rad] of each rotation from ``R`` to ``R_target``, in world axes.
    """
    E = np.einsum("ikn,jkn->ijn", R_target, R)
    v = np.stack([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])  # 2 sin θ · axis
    s = np.sqrt(np.einsum("in,in->n", v, v))  # 2 sin θ
    c = E[0, 0] + E[1, 1] + E[2, 2] - 1.0  # 2 cos θ
    theta = np.arctan2(s, c)
    out = v * (theta / np.maximum(s, 1e-300))  # v = 0 at θ = 0 (and at θ = π, taken below)
    far = (s < 2.0 * HALF_TURN_SINE) & (c < 0.0)
    if far.any():
        axis, angle = unit_quat_to_axis_angle(rotation_to_quat(E[:, :, far].transpose(2, 0, 1)))
        out[:, far] = (axis * angle[:, None]).T
    return out


HALF_TURN_SINE = 1e-5
"""sin θ below which (with cos θ < 0) :func:`rotation_error` takes the quaternion route: the rotation vector from
v = vee(E − Eᵀ)/2 is then still within about 3e-11 rad of the true one."""


def spd_solve_lanes(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Solve n symmetric positive definite systems ``A x = b`` at once, by Cholesky factorisations.

    The systems lie on the last axis. The factorisations are done entry by entry over all n systems together
    (each step one numpy operation on n numbers): for a few hundred systems of size 6 far cheaper than a LAPACK
    call per system.

    Parameters
    ----------
    a : ndarray, shape (m, m, n)
        Symmetric positive definite matrices (their lower triangles are read).
    b : ndarray, shape (m, n)
        Right-hand sides.

    Returns
    -------
    ndarray, shape (m, n)
        The solutions x.
    """
    m, n = b.shape
    L: list[list[NDArray[np.float64]]] = [[a[0][0]] * m for _ in range(m)]
    inv: list[NDArray[np.float64]] = []
    for j in range(m):
        d = a[j][j].copy()
        for k in range(j):
            d -= L[j][k] * L[j][k]
        inv_d = 1.0 / np.sqrt(np.maximum(d, 1e-300))
        inv.append(inv_d)
        for i in range(j + 1, m):
            x = a[i][j].copy()
            for k in range(j):
                x -= L[i][k] * L[j][k]
            L[i][j] = x * inv_d
    y: list[NDArray[np.float64]] = []
    for i in range(m):
        x = b[i].copy()
        for k in range(i):
            x -= L[i][k] * y[k]
        y.append(x * inv[i])
    out = np.empty((m, n))
    for i in reversed(range(m)):
        x = y[i]
        for k in range(i + 1, m):
            x = x - L[k][i] * out[k]
        out[i] = x * inv[i]
    return out


SPD_VECTORISED_FROM = 256
"""Systems solved at once from which :func:`spd_solve_lanes` beats numpy's (LAPACK per system) solve."""


def check_q0_batch(robot: IKRobot, q0: ArrayLike | None, n: int) -> NDArray[np.float64] | None:
    """The ``q0`` of a batch as one start per target.

    Parameters
    ----------
    robot : Robot
        The robot.
    q0 : array_like, shape (dof,) or (n, dof), or None
        One configuration [rad or m] for every target, one per target, or None.
    n : int
        The number of targets.

    Returns
    -------
    ndarray, shape (n, dof), or None
        The starts (a copy); None when ``q0`` is None.

    Raises
    ------
    KinematicsError
        If ``q0`` is not finite or of neither shape.
    """
    if q0 is None:
        return None
    Q0 = check_array(q0, "q0", (robot.dof,))
    if Q0.ndim == 1:
        return np.repeat(Q0[None], n, axis=0)
    if len(Q0) != n:
        raise KinematicsError(f"q0 must have shape ({robot.dof},) or ({n}, {robot.dof}) for {n} targets; "
                              f"got shape {Q0.shape}")
    return Q0.copy()


def _lapack_solve_lanes(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`spd_solve_lanes` by numpy's solve (LAPACK, one system at a time): cheaper for a few systems."""
    return cast("NDArray[np.float64]", np.linalg.solve(a.transpose(2, 0, 1), b.T[:, :, None])[:, :, 0].T)


class _Limits:
    """The robot's limits in user coordinates, with the projection of :mod:`kinematics.ik.solver`."""

    def __init__(self, robot: IKRobot) -> None:
        coordinates = robot.coordinates
        self.lower, self.upper = coordinates.lower.copy(), coordinates.upper.copy()
        angular = np.zeros(robot.dof, dtype=bool)
        for joint in coordinates.joints:
            if joint.kind == "revolute":
                angular[joint.idx_user] = True
        self.angular = angular
        self.limited = bool(np.isfinite(self.lower).any() or np.isfinite(self.upper).any())
        self.stops = ~(angular & (self.upper - self.lower >= 2 * np.pi)) & (np.isfinite(self.lower) |
                                                                              np.isfinite(self.upper))
        self.has_stops = bool(self.stops.any())

    def project(self, Q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Into the limits: whole turns for revolute angles where they suffice, else clamping (in place)."""
        lo, hi = self.lower, self.upper
        rows = ((lo > Q) | (hi < Q)).any(axis=1)
        if not rows.any():
            return Q
        q = Q[rows]  # the rows outside, a copy
        out = (lo > q) | (hi < q)
        turned = q.copy()
        a = self.angular
        turns = np.where(hi < q, -np.ceil((q - hi) / (2 * np.pi)), np.ceil((lo - q) / (2 * np.pi)))
        turned[:, a] = q[:, a] + 2 * np.pi * turns[:, a]
        ok = (turned >= lo) & (turned <= hi) & a
        q[out & ok] = turned[out & ok]
        Q[rows] = np.clip(q, lo, hi, out=q)
        return Q


# robot is the self of the method Robot.ik_batch: the docstring documents the parameters after it
def solve_ik_batch(robot: IKRobot, targets: ArrayLike, frame: str | None = None, q0: ArrayLike | None = None,
                   method: str = "dls", tol: float = 1e-6, max_iter: int | None = None, restarts: int | None = None,
                   respect_limits: bool = True, rng: int | np.random.Generator | None = None, *,
                   orientation_tol: float | None = None, fixed: Mapping[str, float] | None = None,
                   damping: float | None = None, patience: int | None = None,
                   collision_free: bool = False) -> IKBatchResult:  # numpydoc ignore=PR01
    """Joint coordinates that put ``frame`` (default ``robot.ee_frame``) at each of N targets.

    Bound as ``robot.ik_batch(targets, frame=None, q0=None, method="dls", tol=1e-6, ...)``: the loop of
    ``robot.ik`` (chapter §3.9.3, steps 1–5) vectorised over the targets, as the module docstring describes.
    An unreachable target gives ``success=False`` in its row, never an exception.

    Parameters
    ----------
    targets : array_like, shape (N, 4, 4) or (N, 3)
        Homogeneous transforms (seed Eq. 3.133) of the frame in the world, or positions [m].
    frame : str, optional
        The frame solved for; None is ``robot.ee_frame``.
    q0 : array_like, shape (dof,) or (N, dof), optional
        First starts [rad or m]: one for all targets or one per target; None takes the seed table's nearest
        entry per target.
    method : {"dls", "pinv", "transpose", "analytic"}, default "dls"
        As in ``robot.ik``; ``"analytic"`` (poses only) takes, per target, the verified analytic branch nearest
        its ``q0`` (EAIK's batched call).
    tol : float, default 1e-6
        Tolerance [m] on the position error and, unless ``orientation_tol`` is given, [rad] on the
        orientation error.
    max_iter : int, optional
        Steps per start; None is the method's default of ``robot.ik``.
    restarts : int, optional
        Extra starts per target after its first; None is ``BATCH_RESTARTS`` (40).
    respect_limits : bool, default True
        Project every iterate onto the joint limits.
    rng : int or numpy.random.Generator, optional
        Draws the random starts.
    orientation_tol : float, optional
        Tolerance [rad] on the orientation error; None is ``tol``.
    fixed : dict of str to float, optional
        ``{joint name: value}`` of joints held (their columns are left out of every step; for ``"analytic"``
        EAIK's held axes). A redundant arm solved analytically without it holds its last chain joints at their
        ``q0`` values.
    damping : float, optional
        The weight w in the damping λ² = w·½‖e‖² of ``"dls"``; None is the default of ``robot.ik``.
    patience : int, optional
        Steps without a 10 % drop of ‖e‖ after which a target's start ends; None is the method's default.
    collision_free : bool, default False
        Solve again, one by one with ``robot.ik(..., collision_free=True)`` and the same method, every solution
        in self-collision; ``IKBatchResult.in_collision`` then reports every returned q.

    Returns
    -------
    IKBatchResult
        ``q`` (N, dof), ``success`` (N,), ``iterations`` (N,), ``position_error`` (N,) [m],
        ``orientation_error`` (N,) [rad], ``message`` and ``in_collision``. Angles that turn freely and the
        coordinates off the chain are as ``robot.ik`` leaves them (nearest each target's ``q0``, or 0).

    Raises
    ------
    KinematicsError
        If ``targets`` is not (N, 4, 4) or (N, 3) finite numbers (``"analytic"`` needs poses), ``frame`` is
        unknown, ``q0`` has a wrong shape, ``method`` is not one of the choices, a tolerance or count is out of
        range, or ``fixed`` names an unknown joint.
    """
    collision_free = check_collision_free(collision_free)
    result = _solve_batch(robot, targets, frame, q0, method, tol, max_iter, restarts, respect_limits, rng,
                          orientation_tol, fixed, damping, patience)
    if not collision_free or len(result) == 0:
        return result
    return _collision_free(robot, result, check_targets(targets), frame, q0, method, tol, max_iter, respect_limits,
                           rng, orientation_tol, fixed, damping, patience)


def _collision_free(robot: IKRobot, result: IKBatchResult, T: NDArray[np.float64], frame: str | None,
                    q0: ArrayLike | None, method: str, tol: float, max_iter: int | None, respect_limits: bool,
                    rng: int | np.random.Generator | None, orientation_tol: float | None,
                    fixed: Mapping[str, float] | None, damping: float | None, patience: int | None) -> IKBatchResult:
    """``result`` with its solutions in self-collision solved again by ``robot.ik(..., collision_free=True)``."""
    colliding = robot.in_collision_batch(result.q)
    q, success, iterations = result.q.copy(), result.success.copy(), result.iterations.copy()
    position_error, orientation_error = result.position_error.copy(), result.orientation_error.copy()
    Q0 = check_q0_batch(robot, q0, len(T))
    retried = np.flatnonzero(colliding & success)
    for i in retried:
        start = None if Q0 is None else Q0[i]
        if method == "analytic":
            again = solve_ik(robot, T[i], frame, start, "analytic", tol, fixed=fixed,
                             collision_free=True)
        elif fixed:  # robot.ik holds no joint: the batch's own solve, from random starts, until one is free
            again = _free_with_held(robot, T[i], frame, method, tol, max_iter, respect_limits, rng, orientation_tol,
                                    fixed, damping, patience)
        else:
            again = solve_ik(robot, T[i], frame, start, method, tol, max_iter, None, respect_limits,
                             rng, orientation_tol=orientation_tol, damping=damping, patience=patience,
                             collision_free=True)
        q[i], success[i] = again.q, again.success and not again.in_collision
        iterations[i] += again.iterations
        position_error[i], orientation_error[i] = again.position_error, again.orientation_error
        colliding[i] = bool(again.in_collision)
    message = (f"{result.message}; {len(retried)} solution{'s' if len(retried) != 1 else ''} in self-collision "
               f"solved again, {int((colliding & result.success).sum())} still colliding")
    return IKBatchResult(q, success & ~colliding, iterations, position_error, orientation_error, message,
                         in_collision=colliding)


def _free_with_held(robot: IKRobot, target: NDArray[np.float64], frame: str | None, method: str, tol: float,
                    max_iter: int | None, respect_limits: bool, rng: int | np.random.Generator | None,
                    orientation_tol: float | None, fixed: Mapping[str, float], damping: float | None,
                    patience: int | None) -> IKResult:
    """One target solved with joints held, from up to COLLISION_RETRIES random starts, until a solution is free of
    self-collision (the last one found, marked colliding, if none is)."""
    generator = np.random.default_rng() if rng is None else check_rng(rng)
    result = None
    for _ in range(COLLISION_RETRIES):
        start = robot.coordinates.sample(generator, 1)
        found = _solve_batch(robot, target[None], frame, start, method, tol, max_iter, 0, respect_limits, generator,
                             orientation_tol, fixed, damping, patience)
        colliding = bool(found.success[0]) and robot.in_collision(found.q[0])
        result = IKResult(found.q[0], bool(found.success[0]), int(found.iterations[0]), float(found.position_error[0]),
                          float(found.orientation_error[0]), found.message, colliding)
        if found.success[0] and not colliding:
            break
    assert result is not None  # COLLISION_RETRIES >= 1
    return result


def _solve_batch(robot: IKRobot, targets: ArrayLike, frame: str | None, q0: ArrayLike | None, method: str,
                 tol: float, max_iter: int | None, restarts: int | None, respect_limits: bool,
                 rng: int | np.random.Generator | None, orientation_tol: float | None,
                 fixed: Mapping[str, float] | None, damping: float | None, patience: int | None) -> IKBatchResult:
    """:func:`solve_ik_batch` without the collision filter."""
    fid = robot.frame_id(frame)
    T = check_targets(targets)
    n = len(T)
    check_choice(method, "method", METHODS)
    tol_p = check_scalar(tol, "tol", positive=True)
    tol_o = tol_p if orientation_tol is None else check_scalar(orientation_tol, "orientation_tol", positive=True)
    respect_limits = check_flag(respect_limits, "respect_limits")
    Q0 = check_q0_batch(robot, q0, n)
    pairs = check_fixed(robot, fixed)
    shared = chain(robot, fid)  # refuses a frame that no joint moves
    if method == "analytic":
        if T.ndim != 3:
            raise KinematicsError("method='analytic' needs full poses: targets of shape (N, 4, 4)")
        return analytic_batch(robot, T, fid, Q0, pairs, tol_p, tol_o)
    max_iter = MAX_ITER[method] if max_iter is None else check_count(max_iter, "max_iter", 1)
    restarts = BATCH_RESTARTS if restarts is None else check_count(restarts, "restarts", 0)
    patience = PATIENCE[method] if patience is None else check_count(patience, "patience", 1)
    damping = DAMPING if damping is None else check_scalar(damping, "damping", nonnegative=True)
    generator = np.random.default_rng() if rng is None else check_rng(rng)
    if n == 0:
        empty = np.empty(0)
        return IKBatchResult(np.empty((0, robot.dof)), np.zeros(0, dtype=bool), np.zeros(0, dtype=np.int64),
                             empty, empty.copy(), "no targets")

    def single(target: int, start: NDArray[np.float64] | None, left: int) -> IKResult:
        """Target ``target`` alone, by robot.ik's solver from ``start`` (None: its seed table), ``left`` restarts."""
        return solve_ik(robot, T[target], frame, start, method, tol_p, max_iter, left, respect_limits, generator,
                        orientation_tol=tol_o, damping=damping, patience=patience)

    if n < SMALL_BATCH and not pairs:  # a pass costs as much as a few single solves: solve one by one
        singles = [single(i, None if Q0 is None else Q0[i], restarts) for i in range(n)]
        q, success, iterations = np.array([r.q for r in singles]), np.array([r.success for r in singles]), \
            np.array([r.iterations for r in singles], dtype=np.int64)
        position_error = np.array([r.position_error for r in singles])
        orientation_error = np.array([r.orientation_error for r in singles])
        message = (f"{int(success.sum())} of {n} targets solved ({method}, tol {tol_p:g}, one by one); "
                   f"{int(iterations.sum())} iterations in all")
        return IKBatchResult(q, success, iterations, position_error, orientation_error, message)
    limits = _Limits(robot)
    use_limits = bool(respect_limits) and limits.limited
    towards, far = _towards(T)  # targets beyond FAR_TARGET are solved for in their direction, as robot.ik does
    if Q0 is None:
        table = shared.seed_table
        table_seeds = table.nearest(towards, True, T.ndim == 3, None, BATCH_TABLE_STARTS)  # the window of robot.ik
        Q = table_seeds[0].copy()
    else:
        Q = Q0.copy()
    for u, v in pairs:
        Q[:, u] = v
    if use_limits:
        Q = limits.project(Q)
    free = np.ones(robot.dof, dtype=bool)
    free[[u for u, _ in pairs]] = False
    solver = _Descent(robot, robot.model.frames[fid].name, towards, method, tol_p, tol_o, damping, patience,
                      max_iter, limits if use_limits else None, free)

    def restart(targets: NDArray[np.intp], starts: NDArray[np.int64]) -> NDArray[np.float64]:
        """New starts for ``targets`` that have made ``starts`` starts: the seed table's next entries for the
        first BATCH_TABLE_STARTS, then random configurations within the limits; held joints kept."""
        start = robot.coordinates.sample(generator, len(targets))
        if Q0 is None:  # the next entries of the seed table (q0, when given, counts as the table's first)
            for rank in range(1, BATCH_TABLE_STARTS):
                use = starts == rank
                start[use] = table_seeds[rank, targets[use]]
        for u, v in pairs:
            start[:, u] = v
        return limits.project(start) if use_limits else start

    if not pairs:  # the stragglers, one by one (robot.ik takes no held joints)
        solver.handoff = lambda target, left: single(target, None, left)
    best_q, success, iterations, position_error, orientation_error = solver.run(Q, restarts, restart)
    _tidy(shared, best_q, Q0, use_limits)
    if far.any():  # the errors against the real targets
        reached = robot.fk_batch(best_q[far], robot.model.frames[fid].name)[:, :3, 3]
        position_error[far] = position_errors(T[far, :3, 3] if T.ndim == 3 else T[far], reached)
        success[far] &= position_error[far] <= tol_p
    found = int(success.sum())
    message = f"{found} of {n} targets solved ({method}, tol {tol_p:g}); {int(iterations.sum())} iterations in all"
    return IKBatchResult(best_q, success, iterations, position_error, orientation_error, message)


def _towards(T: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """``T`` with each target position farther than FAR_TARGET from the origin brought to FAR_TARGET along its
    direction (so that every square stays finite, and the seed table's single precision too), and which were."""
    P = T[:, :3, 3] if T.ndim == 3 else T
    distance = position_errors(P, np.zeros_like(P))
    far = distance > FAR_TARGET
    if not far.any():
        return T, far
    out = T.copy()
    scale = (FAR_TARGET / distance[far])[:, None]
    if T.ndim == 3:
        out[far, :3, 3] *= scale
    else:
        out[far] *= scale
    return out, far


class _Descent:
    """One start for a set of targets: the vectorised loop of steps 5, 2, 1, 3, 4 (see the module docstring).

    The arithmetic keeps the lanes on the last axis (positions (3, n), Jacobians (6, dof, n), errors (6, n)), so
    that each small-matrix product is a handful of numpy operations over all lanes; ``Q`` stays (n, dof)."""

    def __init__(self, robot: IKRobot, frame: str, T: NDArray[np.float64], method: str, tol_p: float,
                 tol_o: float, damping: float, patience: int, max_iter: int, limits: _Limits | None,
                 free: NDArray[np.bool_]) -> None:
        self.robot, self.frame, self.method = robot, frame, method
        pose = T.ndim == 3
        self.p_target = np.ascontiguousarray((T[:, :3, 3] if pose else T).T)
        self.R_target = np.ascontiguousarray(T[:, :3, :3].transpose(1, 2, 0)) if pose else None
        self.tol_p2, self.tol_o2 = tol_p * tol_p, tol_o * tol_o  # a product overflows to inf; ** 2 would raise
        self.damping, self.patience, self.max_iter = damping, patience, max_iter
        self.limits, self.free = limits, free
        self.gauss_newton = GAUSS_NEWTON_BELOW[method]
        fk = robot.chain_fk(frame)
        self.fk = fk if fk.has_jacobians else None
        self.handoff: Callable[[int, int], IKResult] | None = None
        """Solves one target alone with so many restarts (set when robot.ik can: no held joints)."""

    def poses_and_jacobians(self, Q: NDArray[np.float64]
                            ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Positions (3, n), rotations (3, 3, n) and world-axes Jacobians (6, dof, n) of the frame at ``Q``."""
        if self.fk is not None:
            return self.fk.lanes(Q)
        H, J = self.robot.fk_batch(Q, self.frame), self.robot.jacobian_batch(Q, self.frame)
        return H[:, :3, 3].T, H[:, :3, :3].transpose(1, 2, 0), J.transpose(1, 2, 0)

    def run(self, Q: NDArray[np.float64], restarts: int,
            restart: Callable[[NDArray[np.intp], NDArray[np.int64]], NDArray[np.float64]]
            ) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.int64], NDArray[np.float64],
                       NDArray[np.float64]]:
        """Descend from ``Q`` (N, dof), one lane per target to begin with: a lane whose start stalls or runs out of
        steps starts again from ``restart(targets, starts made)`` while the others go on, and a target whose lanes
        are still far after RACE_AFTER steps races more lanes from its next starts; each target has at most
        ``restarts`` starts after its first. A target leaves when one of its lanes converges or it has no lane
        left. Returns the converged (else the best) q, converged, the steps in all, and the position [m] and
        orientation [rad] errors of the q returned (measured where it was reached: no final pass)."""
        n = len(Q)
        Q = Q.copy()
        out_q, ok, steps = Q.copy(), np.zeros(n, dtype=bool), np.zeros(n, dtype=np.int64)
        errors2 = np.full((2, n), inf)  # ‖e_p‖², ‖e_o‖² of out_q (a converged q, else the best failed end), per target
        starts_left = np.full(n, restarts, dtype=np.int64)
        active = np.arange(n)  # per lane: its target (a racing target has several lanes)
        best, stalled, start_steps = np.full(n, inf), np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
        held_out = None if self.free.all() else self.free[None, :, None]
        while len(active):
            if self.handoff is not None and len(active) <= max(HANDOFF_LANES, n // HANDOFF_FRACTION) \
                    and len(active) < n:  # a few stragglers: one by one is cheaper than a pass each
                targets = np.unique(active)
                for target, left in zip(targets.tolist(), starts_left[targets].tolist(), strict=True):
                    result = self.handoff(target, left)
                    steps[target] += result.iterations
                    if result.success or not np.isfinite(errors2[0, target]):  # or the batch had no end for it
                        out_q[target] = result.q
                        p_err, o_err = result.position_error, result.orientation_error  # products: no OverflowError
                        errors2[:, target] = p_err * p_err, o_err * o_err
                    ok[target] = result.success
                break
            p, R, J = self.poses_and_jacobians(Q)
            ep = self.p_target.take(active, axis=1) - p
            pe2 = np.einsum("in,in->n", ep, ep)
            if self.R_target is not None:
                er = rotation_error_lanes(self.R_target.take(active, axis=2), R)
                e = np.concatenate([ep, er])
                oe2 = np.einsum("in,in->n", er, er)
            else:
                e, J, oe2 = ep, J[:3], np.zeros(len(active))
            e2 = pe2 + oe2
            converged = (pe2 <= self.tol_p2) & (oe2 <= self.tol_o2)
            better = e2 < PROGRESS * best
            best = np.where(better, e2, best)
            stalled = np.where(better, 0, stalled + 1)
            failed = ~converged & ((stalled > self.patience) | (start_steps >= self.max_iter))
            if failed.any():  # keep the best failed end; restart the lanes whose targets have starts left
                lanes = np.flatnonzero(failed)
                targets = active[lanes]
                closer = e2[lanes] < errors2[0, targets] + errors2[1, targets]
                out_q[targets[closer]], errors2[:, targets[closer]] = Q[lanes[closer]], (pe2[lanes[closer]],
                                                                                     oe2[lanes[closer]])
                again = self.draw(lanes, active, starts_left)
                if len(again):
                    Q[again] = restart(active[again], restarts - starts_left[active[again]])
                    best[again], stalled[again], start_steps[again] = inf, 0, -1
                    failed[again] = False
                    e[:, again] = 0.0  # no step this pass: the new start is evaluated at the next one
            done = converged | failed
            if converged.any():  # a target's other lanes leave with it
                finished = active[converged]
                out_q[finished], ok[finished] = Q[converged], True
                errors2[:, finished] = pe2[converged], oe2[converged]
                done |= ok[active]
            if done.any():
                keep = ~done
                # compress keeps the lanes axis last in memory (fancy indexing would move it first)
                active, Q, e2 = active[keep], Q[keep], e2[keep]
                J, e = J.compress(keep, axis=2), e.compress(keep, axis=1)
                best, stalled, start_steps = best[keep], stalled[keep], start_steps[keep]
                if len(active) == 0:
                    break
            start_steps += 1
            steps += np.bincount(active[start_steps > 0], minlength=n)  # a racing target's lanes all count
            if held_out is not None:
                J = J * held_out
            dq = self.increment(J, e, e2)
            new = Q + dq
            if self.limits is not None:
                new = self.onto_limits(Q, new, dq, J, e, e2)
            Q = new
            slow = np.flatnonzero(start_steps >= RACE_AFTER)  # still far after RACE_AFTER steps: race a new start
            if len(slow):
                lanes_of = np.bincount(active, minlength=n)
                racing = min(RACE_MAX, max(2, RACE_LANES // int(np.count_nonzero(lanes_of))))
                racers = self.draw(slow[lanes_of[active[slow]] < racing], active, starts_left)
                if len(racers):
                    targets = active[racers]
                    active = np.concatenate([active, targets])
                    Q = np.concatenate([Q, restart(targets, restarts - starts_left[targets])])
                    best = np.concatenate([best, np.full(len(targets), inf)])
                    stalled = np.concatenate([stalled, np.zeros(len(targets), dtype=np.int64)])
                    start_steps = np.concatenate([start_steps, np.zeros(len(targets), dtype=np.int64)])
        position_error, orientation_error = np.sqrt(errors2)
        return out_q, ok, steps, position_error, orientation_error

    @staticmethod
    def draw(lanes: NDArray[np.intp], active: NDArray[np.intp], starts_left: NDArray[np.int64]) -> NDArray[np.intp]:
        """The ``lanes`` whose targets have a start left (one lane per target), those starts taken."""
        lanes = lanes[starts_left[active[lanes]] > 0]
        _, first = np.unique(active[lanes], return_index=True)  # two lanes of one target failing together
        lanes = lanes[first]
        starts_left[active[lanes]] -= 1
        return lanes

    def increment(self, J: NDArray[np.float64], e: NDArray[np.float64], e2: NDArray[np.float64]) -> NDArray[np.float64]:
        """Δq (n, dof) for every lane (step 3 of the chapter), by ``method``, from J (rows, dof, n) and e (rows, n)."""
        rows, cols = J.shape[0], J.shape[1]
        if self.method == "transpose":
            g = np.einsum("ikn,in->kn", J, e)
            Jg = np.einsum("ikn,kn->in", J, g)
            Jg2 = np.einsum("in,in->n", Jg, Jg)
            alpha = np.where(Jg2 > 0.0, np.einsum("in,in->n", e, Jg) / np.where(Jg2 > 0.0, Jg2, 1.0), 1.0)
            return (g * alpha).T
        if self.method == "pinv":
            return (np.linalg.pinv(J.transpose(2, 0, 1), rcond=1e-6) @ e.T[:, :, None])[:, :, 0]
        lam = np.where(e2 < self.gauss_newton, MIN_DAMPING, self.damping * 0.5 * e2 + MIN_DAMPING)
        dq = self._damped(J, e, lam, rows, cols)
        bad = ~(np.einsum("ni,ni->n", dq, dq) < STEP_LIMIT)
        if bad.any():  # a (nearly) singular J with negligible damping: damp it
            dq[bad] = self._damped(J.compress(bad, axis=2), e.compress(bad, axis=1), np.maximum(lam[bad], 1e-4), rows,
                                   cols)
        return dq

    @staticmethod
    def _damped(J: NDArray[np.float64], e: NDArray[np.float64], lam: NDArray[np.float64], rows: int,
                cols: int) -> NDArray[np.float64]:
        solve = spd_solve_lanes if J.shape[2] >= SPD_VECTORISED_FROM else _lapack_solve_lanes
        if rows <= cols:  # Jᵀ (J Jᵀ + λI)⁻¹ e
            A = np.einsum("ikn,jkn->ijn", J, J)
            A[range(rows), range(rows)] += lam
            return np.einsum("ikn,in->nk", J, solve(A, e))
        A = np.einsum("kin,kjn->ijn", J, J)  # (JᵀJ + λI)⁻¹ Jᵀ e
        A[range(cols), range(cols)] += lam
        return solve(A, np.einsum("kin,kn->in", J, e)).T

    def onto_limits(self, Q: NDArray[np.float64], new: NDArray[np.float64], dq: NDArray[np.float64],
                    J: NDArray[np.float64], e: NDArray[np.float64], e2: NDArray[np.float64]) -> NDArray[np.float64]:
        """The next iterates: joints at a stop that the step pushes further out are held and the step solved
        again without them; what still leaves the limits is projected back."""
        limits = self.limits
        assert limits is not None  # called only with limits
        if limits.has_stops:
            lo, hi = limits.lower, limits.upper
            held = limits.stops & (((lo >= Q) & (dq < 0.0)) | ((hi <= Q) & (dq > 0.0)))
            again = held.any(axis=1)
            if again.any():
                Jh = J.compress(again, axis=2) * ~held[again].T[None]
                new[again] = Q[again] + self.increment(Jh, e.compress(again, axis=1), e2[again])
        return limits.project(new)


def _tidy(shared: Chain, Q: NDArray[np.float64], Q0: NDArray[np.float64] | None, use_limits: bool) -> None:
    """As robot.ik leaves its answers, in place: the coordinates off the chain at ``Q0``'s values (nearest 0 within
    the limits without), the angles that turn freely moved by whole turns to the value within the limits nearest
    ``Q0`` (nearest 0 without). Neither changes the frame's pose."""
    off = shared.off_chain
    if len(off):
        base = shared.hold[off] if Q0 is None else Q0[:, off]
        Q[:, off] = np.clip(base, shared.user_lower[off], shared.user_upper[off]) if use_limits else base
    if shared.turns:
        cols, lower, upper = (np.array(v) for v in zip(*shared.turns, strict=True))
        centre = 0.0 if Q0 is None else Q0[:, cols]
        Q[:, cols] = representatives(Q[:, cols], lower, upper, centre)[0]


def analytic_batch(robot: IKRobot, T: NDArray[np.float64], fid: int, Q0: NDArray[np.float64] | None,
                   pairs: tuple[tuple[int, float], ...], tol: float = 1e-6, orientation_tol: float | None = None,
                   threads: int = BATCH_THREADS) -> IKBatchResult:
    """``method="analytic"`` for N poses: per target, the verified analytic branch nearest its start.

    Parameters
    ----------
    robot : Robot
        The robot.
    T : ndarray, shape (N, 4, 4)
        Target poses of the frame, in the world.
    fid : int
        Pinocchio frame index.
    Q0 : ndarray, shape (N, dof), or None
        The configuration each branch should be nearest; None is the zero configuration.
    pairs : tuple of (int, float)
        Held joints as (user index, value) pairs.
    tol : float, default 1e-6
        Tolerance [m] on the position error for ``success``, and [rad] on the orientation error unless
        ``orientation_tol`` is given.
    orientation_tol : float, optional
        Tolerance [rad] on the orientation error; None is ``tol``.
    threads : int, default BATCH_THREADS
        Worker threads of EAIK's batched call.

    Returns
    -------
    IKBatchResult
        ``iterations`` 0; ``success`` False (with the start) where no branch reaches the target within the
        limits, or where an error exceeds its tolerance.
    """
    n = len(T)
    held = [u for u, _ in pairs]
    extra = redundant_hold(chain_joints(robot, fid), held)
    note = ""
    if extra:
        names = [robot.joint_names[u] for u in extra]
        source = "q0" if Q0 is not None else "the value within the limits nearest 0"
        note = f"; {', '.join(names)} held at {source} (the arm has more than {MAX_JOINTS} joints on the chain)"
    held_all = tuple(sorted(held + extra))
    chain_ = analytic_chain(robot, fid, held_all)
    centre = np.repeat(chain_.base_row[None], n, axis=0) if Q0 is None else Q0  # the rest: values nearest 0
    fixed_values = dict(pairs)
    lower, upper = robot.coordinates.lower, robot.coordinates.upper
    values = np.empty((n, len(held_all)))
    for k, u in enumerate(held_all):
        values[:, k] = fixed_values[u] if u in fixed_values else (
            centre[:, u] if Q0 is not None else hold_value(lower[u], upper[u]))
    if held_all:  # within the limits: the given ones moved by whole turns (or refused), the starts' also clipped
        given = np.array([u in fixed_values for u in held_all])
        values[:, given] = held_within_limits(robot, [u for u in held_all if u in fixed_values], values[0, given],
                                              given=True)
        values[:, ~given] = held_within_limits(robot, [u for u in held_all if u not in fixed_values],
                                               values[:, ~given], given=False)
    if not held_all:  # one solver for the whole batch
        q, success, H = chain_.solve_batch(T, (), centre, threads)
    else:  # one per set of values of the held joints
        q, success, H = centre.copy(), np.zeros(n, dtype=bool), np.empty((n, 4, 4))
        groups = np.unique(values, axis=0, return_inverse=True)[1].reshape(-1)
        for g in np.unique(groups):
            members = np.flatnonzero(groups == g)
            key = tuple(float(v) for v in values[members[0]])
            q[members], success[members], H[members] = chain_.solve_batch(T[members], key, centre[members], threads)
    position_error = position_errors(T[:, :3, 3], H[:, :3, 3])
    orientation_error = np.linalg.norm(rotation_error(T[:, :3, :3], H[:, :3, :3]), axis=1)
    success &= (position_error <= tol) & (orientation_error <= (tol if orientation_tol is None else orientation_tol))
    message = f"{int(success.sum())} of {n} targets solved (analytic){note}"
    return IKBatchResult(q, success, np.zeros(n, dtype=np.int64), position_error, orientation_error, message)
