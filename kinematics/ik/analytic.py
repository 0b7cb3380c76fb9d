"""Analytic inverse kinematics: every solution branch, by geometric decomposition (EAIK).

The solver is EAIK (Ostermeier, Külz and Althoff, "Automatic Geometric Decomposition for
Analytical Inverse Kinematics", RA-L 2025). It reads an arm as the product of exponentials of
its joint screws at the zero configuration — joint axes ``H`` (n, 3) and the offsets ``P``
(n + 1, 3) between consecutive points on them — and splits the pose equation into the
subproblems of Paden and Kahan when the axes intersect or are parallel in one of the patterns it
knows: 1R–3R chains, and 6R arms with a spherical wrist or three parallel axes (the UR family,
PUMA 560, SO-100/101, the Kinova j2s6s200 ...). The chapter's closed forms (§3.8.2, the planar 2R of
Eqs. 3.170–3.189) are the simplest of them; the hand-derived UR solution in
:mod:`kinematics.closed_form.ur` is the cross-check the tests compare with.

Here ``H`` and ``P`` are read from the robot's Pinocchio model at the zero configuration, in
world axes, so any source works (example-robot-data, DH tables, xacro, MJCF) and the base and
tool transforms are part of the model: ``P[0]`` runs from the world origin to the first axis,
``P[n]`` from the last axis to the frame, and EAIK is given the frame's rotation at q = 0 (its
``R6T``). The target is therefore the frame's pose in the world, for every frame rigidly attached
to the last moving link of a chain of revolute (or continuous) joints.

Joints. The chain is the joints from the root to ``frame``. Joints off the chain (fingers, other
branches) do not move the frame: they are held at the value within their limits nearest 0
(:func:`hold_value`). Chain joints named in ``fixed`` are held at the given value (EAIK's
``fixed_axes``); more than six free chain joints, a prismatic, planar or free-flying joint on the
chain, or an axis pattern EAIK does not know raise :class:`~kinematics.KinematicsError`.

Rows. EAIK returns one row per branch, some flagged least squares (``is_LS``: the target is not
reached exactly, e.g. out of reach). Each row is processed as the contract asks: least-squares
rows whose residual is small (below :data:`POLISH_BELOW`) are polished by Gauss–Newton steps, the
others dropped; each angle becomes its representative (mod 2π) within the limits nearest 0 (or
nearest a given ``centre``), rows that cannot be brought into the limits are dropped; every row is
verified by forward kinematics (Pinocchio) to :data:`FK_TOL` on every entry of the 4×4 pose; rows
equal mod 2π (within :data:`DUPLICATE_TOL`) are kept once. An unreachable target gives ``k = 0``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from math import dist, hypot, inf, pi, sqrt, tau
from operator import sub
from typing import Any

import eigenpy
import numpy as np
import pinocchio as pin
from eaik.pybindings import EAIK
from numpy.typing import ArrayLike, NDArray
from pinocchio import forwardKinematics, updateFramePlacement

from ..errors import KinematicsError
from ..validation import check_array, check_flag, check_scalar, check_transform
from .collision import check_collision_free, drop_colliding
from .protocols import IKRobot

FK_TOL = 1e-9
"""Every returned row reproduces the target to this, on every entry of the 4×4 pose [m or 1]."""
POLISH_BELOW = 1e-4
"""A least-squares row whose pose residual (largest |ΔH| entry) is below this is polished; above, dropped."""
POLISH_STEPS = 6
"""Gauss–Newton steps at most per polished row."""
REPAIR_STEPS = 40
"""Gauss–Newton steps at most per row that misses the target by more than POLISH_BELOW (EAIK's rows at a
singular target, where a branch is a continuum); the steps stop when the residual stalls."""
LIMIT_SLACK = 1e-8
"""[rad] A branch angle this far outside a joint limit is taken as on it (set onto it, then verified by FK)."""
DUPLICATE_TOL = 1e-7
"""[rad] Rows whose angles all agree mod 2π within this are one branch."""
MAX_JOINTS = 6
"""EAIK solves chains of 1 to 6 revolute joints; longer chains need joints held."""
BATCH_THREADS = 2
"""Worker threads EAIK's batched call uses (this machine's cores)."""
_SOLVER_CACHE = 64
"""Solvers kept per chain for distinct values of the held joints."""
_FEW_ROWS = 64
"""Below this many configurations, Pinocchio's forward kinematics one by one is cheaper than one batched call
(``robot.chain_fk``, whose fixed cost of ~0.1 ms is that of some seventy single ones)."""


def hold_value(lower: float, upper: float) -> float:
    """The value within ``[lower, upper]`` nearest 0: where a joint that does not move the frame is held.

    Parameters
    ----------
    lower : float
        Lower limit [rad or m] (may be −inf).
    upper : float
        Upper limit [rad or m] (may be inf).

    Returns
    -------
    float
        0 clipped to the limits.
    """
    return min(max(0.0, lower), upper)


def representatives(Q: NDArray[np.float64], lower: NDArray[np.float64], upper: NDArray[np.float64],
                    centre: NDArray[np.float64] | float = 0.0) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Angles moved by whole turns to their representatives within the limits nearest a centre.

    The representative nearest the centre is c + wrap(θ − c) (θ itself when |θ − c| <= π); if it lies below the
    limits, every one inside lies above it and the first turn up that enters is the nearest (likewise from above).
    An angle within :data:`LIMIT_SLACK` outside a limit counts as inside and is put on the limit: a branch on a
    joint stop comes out of the solver a rounding error beyond it.

    Parameters
    ----------
    Q : ndarray, shape (..., n)
        Joint angles [rad].
    lower : ndarray, shape (n,)
        Lower limits [rad].
    upper : ndarray, shape (n,)
        Upper limits [rad].
    centre : ndarray or float, default 0.0
        The angles [rad] the representatives should be nearest; broadcasts with ``Q``.

    Returns
    -------
    Q : ndarray, shape (..., n)
        The representatives.
    inside : ndarray of bool, shape (...)
        Per row, whether every angle could be brought within its limits.
    """
    w = Q - centre
    if w.size and np.abs(w).max() <= pi:  # the usual case: every angle within half a turn of the centre is its own
        w = np.array(Q, dtype=np.float64)
    else:
        w += pi
        np.remainder(w, tau, out=w)
        w += centre - pi
    low, high = lower - LIMIT_SLACK, upper + LIMIT_SLACK
    fits = (w >= low) & (w <= high)
    if not fits.all():
        out = ~fits  # only the angles outside are turned
        x, lo, hi = w[out], np.broadcast_to(low, w.shape)[out], np.broadcast_to(high, w.shape)[out]
        below, above = x < lo, x > hi
        x = np.where(below, x + tau * np.ceil((lo - x) / tau), x)
        x = np.where(above, x - tau * np.ceil((x - hi) / tau), x)
        w[out], fits[out] = x, (x >= lo) & (x <= hi)
    np.clip(w, lower, upper, out=w)  # those within the slack onto the limits
    return w, np.all(fits, axis=-1)


def distinct(rows: NDArray[np.float64], tol: float = DUPLICATE_TOL) -> NDArray[np.float64]:
    """The rows without those within ``tol`` (Euclidean) of an earlier row.

    Rows made of representatives (:func:`representatives`, one per angle mod 2π for a given centre) are equal
    mod 2π exactly when they are equal, so plain distances suffice (for a dozen rows, on Python floats: cheaper
    than numpy's broadcasting).

    Parameters
    ----------
    rows : ndarray, shape (k, n)
        Configurations [rad].
    tol : float, default DUPLICATE_TOL
        Distance [rad] below which two rows are one.

    Returns
    -------
    ndarray, shape (m, n)
        The distinct rows in their order, ``m <= k`` (``rows`` itself when all are distinct).
    """
    # a quick necessary test first: rows within tol of each other have keys w·row within tol·Σw of each other
    keys = sorted(rows.dot(_KEY_WEIGHTS[: rows.shape[1]]).tolist())
    if len(keys) < 2 or min(map(sub, keys[1:], keys)) >= tol * _KEY_SPAN:
        return rows
    kept: list[list[float]] = []
    keep = []
    for row in rows.tolist():
        fresh = all(dist(row, other) >= tol for other in kept)
        keep.append(fresh)
        if fresh:
            kept.append(row)
    return rows if len(kept) == len(rows) else rows[keep]


SQRT3 = sqrt(3.0)
_KEY_WEIGHTS = 1.0 + np.modf(np.sqrt(np.arange(2, 66)))[0]
"""Weights in [1, 2) of the key that :func:`distinct` sorts rows by (irrational: distinct rows get distinct keys)."""
_KEY_SPAN = float(_KEY_WEIGHTS.sum())


def check_fixed(robot: IKRobot, fixed: Mapping[str, float] | None) -> tuple[tuple[int, float], ...]:
    """The ``fixed`` argument, validated, as sorted (user index, value) pairs.

    Parameters
    ----------
    robot : Robot
        The robot.
    fixed : dict of str to float, or None
        ``{joint name: value}`` [rad or m] of revolute, continuous or prismatic joints.

    Returns
    -------
    tuple of (int, float)
        ``(user index, value)`` pairs sorted by index; empty for None.

    Raises
    ------
    KinematicsError
        If ``fixed`` is not a mapping, names a joint the robot does not have (or one of several numbers), or
        a value is not a finite number.
    """
    if fixed is None:
        return ()
    if not isinstance(fixed, Mapping):
        raise KinematicsError(f"fixed must be a dict {{joint name: value}} or None; got {fixed!r:.80}")
    index = {joint.name: joint.idx_user for joint in robot.coordinates.joints
             if joint.kind in ("revolute", "continuous", "prismatic")}
    pairs = []
    for name, value in fixed.items():
        if name not in index:
            raise KinematicsError(
                f"fixed must name joints of {robot.name} ({', '.join(index)}); got {name!r:.80}"
            )
        pairs.append((index[name], check_scalar(value, f"fixed[{name!r}]")))
    return tuple(sorted(pairs))


def held_within_limits(robot: IKRobot, held: Sequence[int], values: NDArray[np.float64],
                       given: bool) -> NDArray[np.float64]:
    """Values of held joints in their limits: a revolute angle moved by whole turns (the same pose), else clipped.

    Every analytic row lies within the limits, the held joints too.

    Parameters
    ----------
    robot : Robot
        The robot.
    held : sequence of int
        User indices of the held joints.
    values : ndarray, shape (..., len(held))
        Their values [rad or m].
    given : bool
        Whether the values are the user's ``fixed`` (one that no turn brings inside is then an error) or taken
        from a start (clipped onto the limits).

    Returns
    -------
    ndarray, shape (..., len(held))
        The values within the limits.

    Raises
    ------
    KinematicsError
        If a given value lies outside its joint's limits by more than whole turns can mend.
    """
    index = list(held)
    lower, upper = robot.coordinates.lower[index], robot.coordinates.upper[index]
    values = np.array(values, dtype=np.float64)
    if np.all((values >= lower) & (values <= upper)):
        return values
    kinds = {joint.idx_user: joint.kind for joint in robot.coordinates.joints}
    turns = np.array([kinds[u] in ("revolute", "continuous") for u in index], dtype=bool)
    if given:  # one set of values, the user's
        for k, v in enumerate(values.tolist()):
            inside = lower[k] - LIMIT_SLACK <= v <= upper[k] + LIMIT_SLACK
            if not inside and turns[k]:
                turned, fits = representatives(np.array([v]), lower[k:k + 1], upper[k:k + 1], v)
                inside, values[k] = bool(fits), turned[0]
            if not inside:
                raise KinematicsError(
                    f"fixed[{robot.joint_names[index[k]]!r}] = {v:.6g} lies outside the joint's limits "
                    f"[{lower[k]:.6g}, {upper[k]:.6g}]" + (" (no whole turn brings it inside)" if turns[k] else ""))
    else:
        values = np.where(turns, representatives(values, lower, upper, values)[0], values)
    return np.clip(values, lower, upper)


class AnalyticChain:
    """The geometry of the chain to one frame, read once from the Pinocchio model, with its EAIK solvers.

    The solvers, one per set of values of the held joints, are built on demand; the chain is kept in the
    robot's cache.

    Parameters
    ----------
    robot : Robot
        The robot.
    fid : int
        Pinocchio frame index of the frame solved for.
    held : tuple of int
        User indices of the joints held.

    Raises
    ------
    KinematicsError
        If a joint on the chain is not revolute or continuous, no joint moves the frame, or more than six
        chain joints are free.
    """

    def __init__(self, robot: IKRobot, fid: int, held: tuple[int, ...]) -> None:
        model = robot.model
        self.robot, self.fid, self.model = robot, fid, model
        self.frame = model.frames[fid].name
        coordinates = robot.coordinates
        self.lower, self.upper = coordinates.lower.copy(), coordinates.upper.copy()
        self.dof = robot.dof
        self.same_q = model.nq == robot.dof and all(j.kind in ("revolute", "prismatic") for j in coordinates.joints)
        joints = coordinates.joints
        support = list(model.supports[model.frames[fid].parentJoint])[1:]
        data = model.createData()
        q_zero = pin.neutral(model)
        pin.forwardKinematics(model, data, q_zero)
        pin.updateFramePlacements(model, data)
        axes, points, chain = [], [], []
        for j in support:
            joint = joints[j - 1]
            if joint.kind not in ("revolute", "continuous"):
                raise KinematicsError(
                    f"{robot.name}: no analytic solution is known for {self.frame!r}: joint {joint.name!r} on its "
                    f"chain is {joint.kind} (the geometric decomposition covers revolute joints only)"
                )
            S = np.asarray(data.joints[j].S).reshape(6, -1)[:, 0]
            axes.append(data.oMi[j].rotation @ S[3:])
            points.append(data.oMi[j].translation.copy())
            chain.append(joint.idx_user)
        if not chain:
            raise KinematicsError(f"{robot.name}: frame {self.frame!r} is moved by no joint")
        self.chain = chain
        """User indices of the chain joints, root first."""
        self.names = [joints[j - 1].name for j in support]
        self.held = held
        free = [u for u in chain if u not in held]
        self._free = free
        if len(free) > MAX_JOINTS:
            raise KinematicsError(
                f"{robot.name}: {len(free)} joints move {self.frame!r} ({', '.join(self.names)}); the analytic "
                f"solver takes at most {MAX_JOINTS}: hold the others with fixed={{joint name: value}}, "
                f"e.g. fixed={{{self.names[-1]!r}: 0.0}}"
            )
        frame_zero = data.oMf[fid]
        self.H = np.array(axes)
        self.P = np.vstack([points[0], np.diff(np.array(points), axis=0), frame_zero.translation - points[-1]])
        self.R_tool = frame_zero.rotation.copy()
        self.base_row = np.array([hold_value(lo, hi) for lo, hi in zip(self.lower, self.upper, strict=True)])
        """A full configuration with every off-chain joint at its hold value (chain entries overwritten)."""
        self.chain_lower, self.chain_upper = self.lower[chain], self.upper[chain]
        self._solvers: dict[tuple[float, ...], Any] = {}
        self._position_of = {u: k for k, u in enumerate(chain)}
        self._whole = chain == list(range(self.dof)) and not held
        self._full_turns = bool(np.all(self.chain_lower <= -pi) and np.all(self.chain_upper >= pi))
        self._free_columns = [self._velocity_index(u) for u in free]
        """Whether every chain joint's limits hold [−π, π] (then an angle in it is its own representative)."""

    def solver(self, values: tuple[float, ...]) -> Any:
        """The EAIK robot with the held chain joints at given values.

        Parameters
        ----------
        values : tuple of float
            Values [rad] of the held joints, in the order of ``self.held``.

        Returns
        -------
        eaik.pybindings.EAIK.Robot
            The solver, from the chain's cache when it was built before.

        Raises
        ------
        KinematicsError
            If EAIK knows no geometric decomposition of the chain's axes.
        """
        solver = self._solvers.get(values)
        if solver is None:
            fixed_axes = [(self._position_of[u], v) for u, v in zip(self.held, values, strict=True)
                          if u in self._position_of]
            try:
                solver = EAIK.Robot(self.H.T, self.P.T, self.R_tool, fixed_axes, True)
            except RuntimeError as error:
                raise KinematicsError(f"{self.robot.name}: no analytic solution for {self.frame!r}: {error}") from None
            if not solver.has_known_decomposition():
                held = [self.names[self._position_of[u]] for u in self.held if u in self._position_of]
                raise KinematicsError(
                    f"{self.robot.name}: no analytic solution is known for {self.frame!r}: its joint axes "
                    f"({len(self.chain)} on the chain{', ' + ', '.join(held) + ' held' if held else ''}) match no "
                    f"geometric decomposition (EAIK: {solver.get_kinematic_family()}); use the numerical robot.ik"
                )
            if len(self._solvers) >= _SOLVER_CACHE:
                self._solvers.pop(next(iter(self._solvers)))
            self._solvers[values] = solver
        return solver

    def residual(self, q: NDArray[np.float64], T: NDArray[np.float64], data: pin.Data) -> float:
        """The largest entry of ``|ΔH|`` between the frame's pose at ``q`` and ``T``.

        Parameters
        ----------
        q : ndarray, shape (dof,)
            Joint coordinates [rad or m].
        T : ndarray, shape (4, 4)
            The target pose, in the world.
        data : pinocchio.Data
            The Pinocchio data the forward kinematics writes.

        Returns
        -------
        float
            ``max |H(q) − T|`` [m or 1].
        """
        q_pin = q if self.same_q else self.robot.coordinates.to_pinocchio(q)
        pin.forwardKinematics(self.model, data, q_pin)
        H = pin.updateFramePlacement(self.model, data, self.fid).homogeneous
        return float(np.abs(H - T).max())

    def polish(self, q: NDArray[np.float64], T: NDArray[np.float64], data: pin.Data,
               steps: int = POLISH_STEPS, damped: bool = False) -> NDArray[np.float64] | None:
        """Gauss–Newton steps on the free chain joints from ``q`` until it reproduces ``T`` to :data:`FK_TOL`.

        Parameters
        ----------
        q : ndarray, shape (dof,)
            The start [rad or m], a row of EAIK that misses the target.
        T : ndarray, shape (4, 4)
            The target pose, in the world.
        data : pinocchio.Data
            The Pinocchio data the steps write.
        steps : int, default POLISH_STEPS
            Steps at most; they also stop when two in a row do not halve ‖e‖² of the error twist.
        damped : bool, default False
            Damped least-squares steps (for a start far from the target) instead of Gauss–Newton.

        Returns
        -------
        ndarray, shape (dof,), or None
            The polished configuration; None when the steps do not reach :data:`FK_TOL`.
        """
        free = self._free
        target = pin.SE3(T)
        q = q.copy()
        solve = self.robot.thread_cache(("analytic_polish", len(free)), _Polisher, len(free))
        best, stalled = inf, 0
        for _ in range(steps):
            q_pin = q if self.same_q else self.robot.coordinates.to_pinocchio(q)
            pin.forwardKinematics(self.model, data, q_pin)
            M = pin.updateFramePlacement(self.model, data, self.fid)
            if float(np.abs(M.homogeneous - T).max()) <= FK_TOL:
                return q
            e = pin.log6(M.actInv(target)).vector
            size = float(e.dot(e))
            best, stalled = (size, 0) if size < 0.5 * best else (best, stalled + 1)
            if stalled >= 2:  # a least-squares point: the target is out of reach
                return None
            J = pin.computeFrameJacobian(self.model, data, q_pin, self.fid, pin.LOCAL).reshape(6, -1)
            J = J[:, self._free_columns]
            if damped:  # damped least squares, λ² = ½‖e‖²/10 as robot.ik's: Gauss–Newton overshoots near a singularity
                q[free] += J.T @ np.linalg.solve(J @ J.T + (0.05 * size) * np.eye(6), e)
            else:
                q[free] += solve(J, e)
        return q if self.residual(q, T, data) <= FK_TOL else None

    def _repaired(self, row: NDArray[np.float64], miss: float, T: NDArray[np.float64], values: tuple[float, ...],
                  centre: NDArray[np.float64] | None, data: pin.Data) -> NDArray[np.float64] | None:
        """A row that missed ``T`` by ``miss`` (largest |ΔH| entry), polished, brought into the limits and verified
        again; None if it cannot be."""
        near = miss <= POLISH_BELOW
        polished = self.polish(row, T, data, POLISH_STEPS if near else REPAIR_STEPS, damped=not near)
        if polished is None:
            return None
        new, inside = self.assemble(polished[None, self.chain], values, centre)
        return new[0] if inside[0] and self.residual(new[0], T, data) <= FK_TOL else None

    def _velocity_index(self, u: int) -> int:
        for joint in self.robot.coordinates.joints:
            if joint.idx_user == u:
                return int(self.model.joints[self.model.getJointId(joint.name)].idx_v)
        raise KinematicsError(f"no joint at coordinate {u}")  # pragma: no cover - chain indices come from the model

    def solve(self, T: NDArray[np.float64], values: tuple[float, ...], centre: NDArray[np.float64] | None = None,
              data: pin.Data | None = None, verify: bool = True) -> NDArray[np.float64]:
        """Every verified branch for the frame pose ``T`` with the held joints at ``values``.

        Parameters
        ----------
        T : ndarray, shape (4, 4)
            The frame's pose in the world.
        values : tuple of float
            Values [rad] of the held joints.
        centre : ndarray, shape (dof,), optional
            The angles the representatives are nearest; None is 0.
        data : pinocchio.Data, optional
            The Pinocchio data of the checks; None is ``robot.data``.
        verify : bool, default True
            Check every row by forward kinematics; False drops EAIK's least-squares rows and keeps its exact
            ones unchecked.

        Returns
        -------
        ndarray, shape (k, dof)
            One row per branch, within the limits, each reproducing ``T`` to :data:`FK_TOL`, distinct mod 2π.
        """
        solution = self.solver(values).calculate_IK(T)
        Q = solution.Q
        if len(Q) == 0:
            return np.empty((0, self.dof))
        least_squares = solution.is_LS.tolist()  # a dozen flags: cheaper as Python bools
        if centre is None and self._full_turns and self._whole and np.abs(Q).max() <= pi:
            rows, keep = Q.copy(), [True] * len(Q)  # the usual case: EAIK's angles are the representatives nearest 0
            # (a copy: EAIK's own array is read-only, and the rows are the caller's)
        else:
            rows, inside = self.assemble(Q, values, centre)
            keep = inside.tolist()
        if not verify:
            keep = [fits and not ls for fits, ls in zip(keep, least_squares, strict=True)]
            rows = rows if all(keep) else rows[keep]
            return distinct(rows) if len(rows) > 1 else rows
        if data is None:
            data = self.robot.data
        target = pin.SE3(T)
        # Pinocchio's SE3.isApprox(M, prec) bounds ‖ΔR‖_F by prec·‖R‖_F = prec·√3 and ‖Δp‖ by prec·‖p‖: with this
        # prec, passing it implies every entry of ΔH within FK_TOL (a failure is checked entry by entry)
        prec = FK_TOL / max(SQRT3, hypot(T[0, 3], T[1, 3], T[2, 3]))
        model, fid, same_q = self.model, self.fid, self.same_q
        if same_q and all(keep) and True not in least_squares:  # the usual case: every row exact and within the limits
            keep = []
            for row in rows:  # by Pinocchio's forward kinematics, one call per row (the cheapest way in Python)
                forwardKinematics(model, data, row)
                M = updateFramePlacement(model, data, fid)
                keep.append(M.isApprox(target, prec))
            missed = [i for i, ok in enumerate(keep) if not ok]
        else:
            missed = []
            for i, row in enumerate(rows):
                if keep[i]:  # within the limits
                    forwardKinematics(model, data, row if same_q else self.robot.coordinates.to_pinocchio(row))
                    keep[i] = not least_squares[i] and updateFramePlacement(model, data, fid).isApprox(target, prec)
                    if not keep[i]:
                        missed.append(i)
        for i in missed:  # checked entry by entry; a row that misses is polished (a least-squares row, one at a
            row = rows[i]  # singular target, one a rounding error off), or dropped
            forwardKinematics(model, data, row if same_q else self.robot.coordinates.to_pinocchio(row))
            miss = float(np.abs(updateFramePlacement(model, data, fid).homogeneous - T).max())
            repaired = row if miss <= FK_TOL else self._repaired(row, miss, T, values, centre, data)
            if repaired is not None:
                rows[i], keep[i] = repaired, True
        rows = rows if all(keep) else rows[keep]
        return distinct(rows) if len(rows) > 1 else rows

    def assemble(self, Q: NDArray[np.float64], values: tuple[float, ...], centre: NDArray[np.float64] | None
                 ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """Full configurations from the chain angles of EAIK's branches.

        Each chain angle becomes the representative within its limits nearest ``centre`` (0 without); the
        joints off the chain are at ``centre`` (their hold values without), the held ones at ``values``.

        Parameters
        ----------
        Q : ndarray, shape (k, len(chain))
            Chain angles [rad], one branch per row.
        values : tuple of float
            Values [rad] of the held joints.
        centre : ndarray, shape (dof,) or (k, dof), or None
            The configuration the representatives are nearest.

        Returns
        -------
        rows : ndarray, shape (k, dof)
            The configurations.
        inside : ndarray of bool, shape (k,)
            Whether each row's angles fit the limits.
        """
        Q = np.asarray(Q)
        if centre is None and self._full_turns and np.abs(Q).max() <= pi:
            inside = np.ones(len(Q), dtype=bool)  # EAIK's angles are already the representatives nearest 0
        else:
            c = 0.0 if centre is None else centre if self._whole else centre[..., self.chain]
            Q, inside = representatives(Q, self.chain_lower, self.chain_upper, c)
        if self._whole:
            return Q, inside
        rows = np.empty((len(Q), self.dof))
        rows[:] = self.base_row if centre is None else centre
        rows[:, self.chain] = Q
        for u, v in zip(self.held, values, strict=True):
            rows[:, u] = v
        return rows, inside

    def solve_batch(self, T: NDArray[np.float64], values: tuple[float, ...], centre: NDArray[np.float64],
                    threads: int = BATCH_THREADS) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.float64]]:
        """For N poses, the verified branch nearest each target's centre.

        Vectorised over all branches of all targets: EAIK's batched call, then the branch nearest the centre
        per target is verified by one batched forward kinematics; where it fails (one of EAIK's least-squares
        rows), the next nearest by a second, and so on.

        Parameters
        ----------
        T : ndarray, shape (N, 4, 4)
            The frame's poses in the world.
        values : tuple of float
            Values [rad] of the held joints.
        centre : ndarray, shape (N, dof)
            The configuration each branch should be nearest.
        threads : int, default BATCH_THREADS
            Worker threads of EAIK's batched call.

        Returns
        -------
        q : ndarray, shape (N, dof)
            The nearest verified branch (angles the representatives nearest the centre); the centre where none.
        found : ndarray of bool, shape (N,)
            Whether a branch reaches each target.
        H : ndarray, shape (N, 4, 4)
            The frame's pose at each ``q``.
        """
        n = len(T)
        # EAIK takes the (N, 4, 4) array as it is (a list of its rows costs a view each)
        branches = [solution.Q for solution in self.solver(values).calculate_IK_batched(T, threads)]
        counts = np.fromiter(map(len, branches), dtype=np.intp, count=n)
        out, found = centre.copy(), np.zeros(n, dtype=bool)
        total = int(counts.sum())
        if total == 0:
            return out, found, self.robot.fk_batch(out, self.frame)
        Q = np.concatenate([b for b in branches if len(b)])
        owner = np.repeat(np.arange(n), counts)
        start = np.cumsum(counts) - counts  # each target's first row in Q
        C = centre[owner]
        rows, inside = self.assemble(Q, values, C)
        D = rows - C
        # padded (N, most branches): target i's row j at [i, j]; inf where it has fewer rows or one is outside
        distance = np.full((n, int(counts.max())), np.inf)
        slot = np.arange(total) - start[owner]
        distance[owner, slot] = np.where(inside, np.einsum("ki,ki->k", D, D), np.inf)
        H_out = np.empty((n, 4, 4))
        pending = np.arange(n)  # the targets without a verified row
        while len(pending):  # the nearest row of each, by one batched FK; a pass more per least-squares row nearer
            best = distance[pending].argmin(axis=1)
            left = np.isfinite(distance[pending, best])
            pending, best = pending[left], best[left]
            index = start[pending] + best
            H = self.poses(rows[index])
            good = np.abs(H - T[pending]).reshape(len(pending), 16).max(axis=1) <= FK_TOL
            done = pending[good]
            out[done], found[done], H_out[done] = rows[index[good]], True, H[good]
            distance[pending[~good], best[~good]] = np.inf  # a failed row (EAIK's least squares) is not chosen again
            pending = pending[~good]
        missing = ~found
        if missing.any():
            H_out[missing] = self.poses(out[missing])
        return out, found, H_out

    def poses(self, Q: NDArray[np.float64]) -> NDArray[np.float64]:
        """The frame's poses at many configurations: batched (``robot.chain_fk``), or one by one for a few.

        Parameters
        ----------
        Q : ndarray, shape (N, dof)
            Joint coordinates [rad or m].

        Returns
        -------
        ndarray, shape (N, 4, 4)
            The poses, in the world.
        """
        if len(Q) >= _FEW_ROWS:
            return self.robot.chain_fk(self.frame)(Q)
        H = np.empty((len(Q), 4, 4))
        data = self.robot.data
        for i, q in enumerate(Q):
            forwardKinematics(self.model, data, q if self.same_q else self.robot.coordinates.to_pinocchio(q))
            H[i] = updateFramePlacement(self.model, data, self.fid).homogeneous
        return H


class _Polisher:
    """One thread's least-squares solver J⁺e for the Gauss–Newton steps of a polish (no allocation per step)."""

    def __init__(self, columns: int) -> None:
        self._cod = eigenpy.CompleteOrthogonalDecomposition(6, columns)

    def __call__(self, J: NDArray[np.float64], e: NDArray[np.float64]) -> NDArray[np.float64]:
        self._cod.compute(J)
        return np.reshape(self._cod.solve(e), J.shape[1])


def analytic_chain(robot: IKRobot, fid: int, held: tuple[int, ...]) -> AnalyticChain:
    """The robot's analytic chain of one frame with some joints held, from the robot's cache.

    Parameters
    ----------
    robot : Robot
        The robot.
    fid : int
        Pinocchio frame index.
    held : tuple of int
        User indices of the held joints.

    Returns
    -------
    AnalyticChain
        The shared chain, built on first use.
    """
    return robot.cache(("analytic", fid, held), AnalyticChain, robot, fid, held)


# robot is the self of the method Robot.ik_solutions: the docstring documents the parameters after it
def ik_solutions(robot: IKRobot, target: ArrayLike, frame: str | None = None,
                 fixed: Mapping[str, float] | None = None, *, verify: bool = True,
                 collision_free: bool = False) -> NDArray[np.float64]:  # numpydoc ignore=PR01
    """Every analytic solution that puts ``frame`` (default ``robot.ee_frame``) at ``target``.

    Bound as ``robot.ik_solutions(target, frame=None, fixed=None)``. The chapter's closed forms (§3.8.2, the
    planar 2R of Eqs. 3.170–3.189) generalised by EAIK's geometric decomposition (see the module docstring):
    every frame rigidly attached to the last link of a chain of revolute joints that EAIK decomposes — 1R–3R
    chains, 6R arms with a spherical wrist or three parallel axes; longer chains with joints held by
    ``fixed``. Joints off the chain are held at the value within their limits nearest 0.

    Parameters
    ----------
    target : array_like, shape (4, 4)
        The frame's homogeneous transform (seed Eq. 3.133) in the world.
    frame : str, optional
        The frame; None is ``robot.ee_frame``.
    fixed : dict of str to float, optional
        ``{joint name: value}`` [rad] of chain joints held, e.g. ``{"panda_joint7": 0.0}`` for the Panda.
    verify : bool, default True
        Check every row by forward kinematics. False skips the check (about two thirds of the call's time) and
        drops EAIK's least-squares rows instead of polishing them: EAIK's exact rows reproduce the target to
        ~1e-12, so this is for inner loops that check their own results. Keyword only.
    collision_free : bool, default False
        Drop the rows in self-collision (``kinematics.ik.drop_colliding``). Keyword only.

    Returns
    -------
    ndarray, shape (k, dof)
        One row per branch, at most 8 for a 6R arm: each within the limits, each angle the representative
        (mod 2π) within them nearest 0, reproducing the target to ``FK_TOL`` (1e-9) and distinct mod 2π;
        ``k = 0`` when the target is out of reach.

    Raises
    ------
    KinematicsError
        If ``target`` is not one 4×4 homogeneous transform, ``frame`` is unknown, ``fixed`` is invalid, or the
        robot or frame has no known decomposition (a prismatic joint on the chain, more than six free joints,
        or an axis pattern EAIK does not know).
    """
    fid = robot.frame_id(frame)
    pairs = check_fixed(robot, fixed)
    try:
        shape = None if isinstance(target, (str, bytes)) else np.shape(target)
    except ValueError:  # ragged: check_transform says so
        shape = None
    if shape == (3,) or (shape is not None and len(shape) == 3 and shape[1:] == (4, 4)):
        raise KinematicsError(f"target must be one 4×4 pose; got shape {shape} (robot.ik takes a position, "
                              "robot.ik_batch many poses)")
    T = check_transform(target, "target")
    verify = check_flag(verify, "verify")
    collision_free = check_collision_free(collision_free)
    held, values = (tuple(u for u, _ in pairs), tuple(v for _, v in pairs)) if pairs else ((), ())
    if held:
        values = tuple(held_within_limits(robot, held, np.array(values), given=True).tolist())
    rows = analytic_chain(robot, fid, held).solve(T, values, verify=verify)
    return drop_colliding(robot, rows) if collision_free and len(rows) else rows


def redundant_hold(chain: Sequence[int], held: Sequence[int]) -> list[int]:
    """The chain joints to hold so that at most :data:`MAX_JOINTS` stay free.

    The last ones are held first: a redundant arm's last joint only turns its tool.

    Parameters
    ----------
    chain : sequence of int
        User indices of the chain joints, root first.
    held : sequence of int
        User indices already held.

    Returns
    -------
    list of int
        The further joints to hold (empty when at most six are free).
    """
    free = [u for u in chain if u not in held]
    extra = len(free) - MAX_JOINTS
    return free[len(free) - extra:] if extra > 0 else []


def chain_joints(robot: IKRobot, fid: int) -> list[int]:
    """The joints on the way from the root to a frame.

    Parameters
    ----------
    robot : Robot
        The robot.
    fid : int
        Pinocchio frame index.

    Returns
    -------
    list of int
        Their user indices, root first.
    """
    model = robot.model
    joints = robot.coordinates.joints
    return [joints[j - 1].idx_user for j in list(model.supports[model.frames[fid].parentJoint])[1:]]


def check_targets(targets: ArrayLike, name: str = "targets") -> NDArray[np.float64]:
    """Many targets, validated: homogeneous transforms or positions.

    Parameters
    ----------
    targets : array_like, shape (N, 4, 4) or (N, 3)
        Poses (seed Eq. 3.133) or positions [m].
    name : str, default "targets"
        The argument's name, for the error message.

    Returns
    -------
    ndarray, shape (N, 4, 4) or (N, 3)
        The targets as float64.

    Raises
    ------
    KinematicsError
        If ``targets`` has neither shape, is not finite, or holds a transform that is not homogeneous.
    """
    shape: tuple[Any, ...]
    try:
        shape = np.shape(targets)
    except ValueError:
        shape = ("ragged",)
    if len(shape) == 3 and tuple(shape[1:]) == (4, 4):
        return check_transform(targets, name)
    if len(shape) == 2 and shape[1] == 3:
        return check_array(targets, name, (None, 3), batch=False)
    raise KinematicsError(f"{name} must have shape (N, 4, 4) (poses) or (N, 3) (positions); got shape {shape}")

