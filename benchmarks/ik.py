"""Numerical IK: ``robot.ik`` against the Robotics Toolbox for Python's C++ ``ik_LM``, in one run.

For each robot, ``--n`` random reachable targets are drawn the same way on both sides — the
pose of a configuration drawn uniformly within the joint limits — ours from the
example-robot-data model, RTB's from its own model of the same robot (``rtb.models.Panda()``;
the ETS of ``rtb.models.DH.UR5()``). Joint limits are on for both. The solvers take turns in
blocks of ``BLOCK`` targets (the order alternating), so a drift of the machine's load hits all
of them alike, and each runs warm as in a user's loop. Rows:

* ``robot.ik (dls)`` — our defaults (no ``q0``: the first start comes from the seed table);
* ``robot.ik, q0 random`` — the same with a random ``q0``, for a view without the seed table's
  first start;
* ``RTB ik_LM`` — its defaults (ilimit 30, slimit 100, tol 1e-6, joint limits on);
* ``RTB ik_LM, tol=5e-13`` — RTB stops when ½‖e‖² < tol, so its default accepts ‖e‖ up to
  1.4e-3; this tol makes ‖e‖ < 1e-6, our accuracy.

For the UR5, the analytic solver (``kin.closed_form``) joins in on targets drawn the same way:

* ``closed_form.ur_ik`` — one call per target, all (up to 8) solutions;
* ``closed_form.ur_ik_batch`` — all targets in one call (the best of ``BATCH_REPEATS`` calls),
  its time divided by the number of targets.

Its targets are the poses of ``tool0`` in the robot's ``base`` link (DH frame {0}; a constant
transform from the world, applied before timing). A solve counts as verified if it returns at
least one solution and every solution puts ``tool0`` on the target within 1e-6 m and 1e-6 rad
within the limits. The issue asks the analytic solver to be at least ``ANALYTIC_SPEEDUP`` times
faster per target than ``robot.ik``: that is the batch row; the single call is pure Python,
so it is shown for scale.

Every answer is checked afterwards with forward kinematics: "verified" counts a solve only if
its flag says success *and* the pose is within 1e-6 m and 1e-6 rad *and* q is within the
limits. Times are per solve (perf_counter around the call); "iter" is the median iteration
count; "first" is the first solve, untimed in the statistics (ours builds the seed table there).

Panda: our model has the two finger joints (9 DOF); IK runs over all of them, the fingers'
columns of the ``panda_hand`` Jacobian are zero, so they keep their start values. RTB's Panda
has 7 joints.

At scale (issue 13), in the same run, each a ratio against its anchor measured alongside:

* ``ik_batch`` (numerical, 2000 targets per robot, one call) per target against RTB's ``ik_LM`` in a loop over
  2000 targets of its own model (goal: 10× faster at ≥ 99.5 % verified success), and against our ``robot.ik``
  (the vectorisation: at least 5× below);
* ``robot.ik_solutions`` (every branch, limits, FK verification) against EAIK's own ``calculate_IK`` on the same
  arm built from the same axes (goal ≤ 3×), and against the numerical ``robot.ik`` (goal ≥ 10× faster);
* ``robot.ik_batch(method="analytic")`` per target against EAIK's ``IK_batched`` on the same poses (goal ≤ 1.5×);
* ``kin.workspace.reachability_map`` throughput (IK queries per second) on 1 and 2 dask workers of the process
  scheduler, and on the threaded scheduler with 2 (goal: 2 processes ≥ 1.6× one); then one map of at least
  ``--reach-queries`` queries (default 10⁶), and the numerical map against the analytic one on the UR5, cell
  by cell (the agreement; a numerical success that the analytic map denies would be a bug).

``--baseline DIR`` also times ``robot.ik`` of another checkout's package (e.g. ``/work/main``), interleaved with
ours, so a change's cost on the single-target path is measured in one run (the package is copied under another
name; its imports are relative).

RTB is installed only in the benchmark's own virtual environment, never as a dependency:

    python3 -m venv /tmp/rtb-venv
    /tmp/rtb-venv/bin/pip install roboticstoolbox-python    # pulls numpy, scipy, spatialmath
    /tmp/rtb-venv/bin/pip install -e /work/main             # this package (pin, example-robot-data)
    /tmp/rtb-venv/bin/python benchmarks/ik.py               # 1000 targets per robot
    /tmp/rtb-venv/bin/python benchmarks/ik.py --n 200 --robot ur5

Without RTB (e.g. ``/work/venv/bin/python benchmarks/ik.py``) RTB's rows read "not installed".
``--only scale`` runs the issue-13 comparisons alone (``--only batch`` and ``--only analytic`` a part of them),
``--only single`` the single-target ones.
Exits 1 if our verified success rate is below 99.5 %, if the analytic batch is not
``ANALYTIC_SPEEDUP`` times faster per target than our median, or, with RTB present, if our
median time exceeds that of RTB's defaults.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import kinematics as kin

TOL = 1e-6
"""[m] and [rad]: the verification tolerance on both sides (our ``tol``, RTB's check afterwards)."""
MIN_SUCCESS = 0.995
BLOCK = 20
"""Targets a solver takes in a row before the next solver's turn: each runs warm, as in a user's loop,
and slow drifts of the machine's load reach all solvers alike."""
RTB_MATCHED_TOL = 0.5 * TOL**2
"""RTB stops when ½‖e‖² < tol; this tol makes ‖e‖ < TOL, so both errors are within TOL like ours."""
ROBOTS = (("panda", "panda_hand"), ("ur5", "tool0"))
ANALYTIC_SPEEDUP = 20
"""The analytic UR solver's batch must be at least this many times faster per target than robot.ik."""
BATCH_REPEATS = 15

try:
    import roboticstoolbox as rtb
except ImportError:  # pragma: no cover - depends on the environment
    rtb = None


def pose_errors(H: np.ndarray, G: np.ndarray) -> tuple[float, float]:
    """Position error [m] and rotation angle [rad] between poses H and G (independent of both solvers)."""
    position = float(np.linalg.norm(G[:3, 3] - H[:3, 3]))
    cos = (np.trace(G[:3, :3] @ H[:3, :3].T) - 1.0) / 2.0
    skew = G[:3, :3] @ H[:3, :3].T
    sin = np.linalg.norm([skew[2, 1] - skew[1, 2], skew[0, 2] - skew[2, 0], skew[1, 0] - skew[0, 1]]) / 2.0
    return position, float(np.arctan2(sin, cos))


class Ours:
    label = "kinematics robot.ik (dls)"

    def __init__(self, name: str, frame: str, rng: np.random.Generator, q0_random: bool = False):
        self.robot, self.frame, self.rng, self.q0_random = kin.load(name), frame, rng, q0_random
        if q0_random:
            self.label = "kinematics robot.ik, q0 random"
        self.lower, self.upper = self.robot.lower, self.robot.upper

    def targets(self, n: int, rng: np.random.Generator) -> np.ndarray:
        Q = np.array([self.robot.random_q(rng) for _ in range(n)])
        return self.robot.fk_batch(Q, self.frame)

    def warm_up(self, target: np.ndarray) -> float:
        start = time.perf_counter()
        self.robot.ik(target, self.frame)
        return time.perf_counter() - start

    def solve(self, target: np.ndarray):
        q0 = self.robot.random_q(self.rng) if self.q0_random else None
        start = time.perf_counter()
        result = self.robot.ik(target, self.frame, q0=q0, rng=self.rng)
        elapsed = time.perf_counter() - start
        return elapsed, result.success, result.q, result.iterations

    def verify(self, q: np.ndarray, target: np.ndarray) -> bool:
        position, angle = pose_errors(self.robot.fk(q, self.frame), target)
        inside = bool(np.all(q >= self.lower) and np.all(q <= self.upper))
        return position <= TOL and angle <= TOL and inside


class Analytic:
    label = "closed_form.ur_ik (one call)"

    def __init__(self, robot):
        self.robot = robot
        self.lower, self.upper = robot.lower, robot.upper
        self.base = robot.fk(np.zeros(robot.dof), "base")  # DH frame {0} in the world (constant)

    def targets(self, n: int, rng: np.random.Generator) -> np.ndarray:
        Q = np.array([self.robot.random_q(rng) for _ in range(n)])
        return np.linalg.inv(self.base) @ self.robot.fk_batch(Q, "tool0")

    def warm_up(self, target: np.ndarray) -> float:
        start = time.perf_counter()
        kin.closed_form.ur_ik(target, "ur5", self.lower, self.upper)
        return time.perf_counter() - start

    def solve(self, target: np.ndarray):
        start = time.perf_counter()
        solutions = kin.closed_form.ur_ik(target, "ur5", self.lower, self.upper)
        elapsed = time.perf_counter() - start
        return elapsed, len(solutions) > 0, solutions, 0

    def verify(self, solutions: np.ndarray, target: np.ndarray) -> bool:
        world = self.base @ target
        return len(solutions) > 0 and all(
            max(pose_errors(self.robot.fk(q, "tool0"), world)) <= TOL
            and bool(np.all(q >= self.lower) and np.all(q <= self.upper)) for q in solutions)

    def batch(self, targets: np.ndarray) -> dict:
        """The row of ``ur_ik_batch`` on all targets at once: time per target, best of BATCH_REPEATS."""
        best = np.inf
        for _ in range(BATCH_REPEATS):
            start = time.perf_counter()
            Q = kin.closed_form.ur_ik_batch(targets, "ur5", self.lower, self.upper)
            best = min(best, time.perf_counter() - start)
        found = np.isfinite(Q[:, :, 0])
        verified = np.mean([found[k].any() and self.verify(Q[k][found[k]], t) for k, t in enumerate(targets)])
        per_target = best / len(targets) * 1e6
        return dict(label="closed_form.ur_ik_batch (per target)", success=found.any(axis=1).mean(), verified=verified,
                    median=per_target, mean=per_target, p90=np.nan, max=np.nan, iterations=0, first=np.nan)


class RTB:
    label = "RTB ik_LM (C++)"

    def __init__(self, name: str, tol: float | None = None):
        self.options = {} if tol is None else {"tol": tol}
        if tol is not None:
            self.label = f"RTB ik_LM (C++), tol={tol:g}"
        model = rtb.models.Panda() if name == "panda" else rtb.models.DH.UR5()
        self.ets = model.ets()
        self.lower, self.upper = self.ets.qlim[0], self.ets.qlim[1]

    def targets(self, n: int, rng: np.random.Generator) -> np.ndarray:
        Q = rng.uniform(self.lower, self.upper, size=(n, self.ets.n))
        return np.array([self.ets.eval(q) for q in Q])

    def warm_up(self, target: np.ndarray) -> float:
        start = time.perf_counter()
        self.ets.ik_LM(target, **self.options)
        return time.perf_counter() - start

    def solve(self, target: np.ndarray):
        start = time.perf_counter()
        solution = self.ets.ik_LM(target, **self.options)
        elapsed = time.perf_counter() - start
        return elapsed, bool(solution.success), np.asarray(solution.q), int(solution.iterations)

    def verify(self, q: np.ndarray, target: np.ndarray) -> bool:
        position, angle = pose_errors(self.ets.eval(q), target)
        inside = bool(np.all(q >= self.lower) and np.all(q <= self.upper))
        return position <= TOL and angle <= TOL and inside


def run(solvers: list, n: int, seed: int) -> list[dict]:
    """Solve every target with every solver, in blocks of BLOCK targets taken in turn (the order of the
    solvers alternating from block to block); one row of statistics per solver."""
    targets = [solver.targets(n, np.random.default_rng([seed, k])) for k, solver in enumerate(solvers)]
    warm = [solver.warm_up(t[0]) for solver, t in zip(solvers, targets)]
    records = [[] for _ in solvers]
    for block, start in enumerate(range(0, n, BLOCK)):
        order = range(len(solvers)) if block % 2 == 0 else reversed(range(len(solvers)))
        for k in order:
            records[k] += [solvers[k].solve(target) for target in targets[k][start:start + BLOCK]]
    rows = []
    for solver, target_list, record, first in zip(solvers, targets, records, warm):
        times = np.array([r[0] for r in record]) * 1e6
        flagged = np.array([r[1] for r in record])
        verified = np.array([r[1] and solver.verify(r[2], t) for r, t in zip(record, target_list)])
        iterations = np.array([r[3] for r in record])
        rows.append(dict(label=solver.label, success=flagged.mean(), verified=verified.mean(),
                         median=np.median(times), mean=times.mean(), p90=np.percentile(times, 90),
                         max=times.max(), iterations=np.median(iterations), first=first * 1e3))
    return rows

# -- at scale (issue 13) -------------------------------------------------------------------------------------
BATCH_N = 2000
BATCH_SPEEDUP_RTB = 10
"""ik_batch per target must be this many times faster than RTB's ik_LM loop."""
BATCH_SPEEDUP_IK = 5
"""... and this many times faster than our robot.ik per target."""
WRAPPER_LIMIT = 3.0
"""robot.ik_solutions at most this many times EAIK's own call."""
ANALYTIC_VS_NUMERICAL = 10
"""robot.ik_solutions at least this many times faster than robot.ik."""
ANALYTIC_BATCH_LIMIT = 1.5
"""The analytic batch per target at most this many times EAIK's IK_batched."""
WORKER_SPEEDUP = 1.6
"""Reachability throughput on 2 dask workers at least this many times that on 1."""
goals: list[tuple[str, bool]] = []


def goal(label: str, met: bool) -> str:
    goals.append((label, met))
    return "goal met" if met else "GOAL MISSED"


def verified_batch(robot, frame, Q, targets) -> float:
    """Fraction of batch answers that FK (Pinocchio, one by one) confirms within TOL and the limits."""
    ok = [bool(s) and max(pose_errors(robot.fk(q, frame), t)) <= TOL and bool(np.all(q >= robot.lower)
          and np.all(q <= robot.upper)) for q, s, t in zip(Q.q, Q.success, targets)]
    return float(np.mean(ok))


def batch_rows(seed: int, n: int, repeats: int = 3) -> None:
    """ik_batch against RTB's ik_LM loop and against robot.ik, per target: ``repeats`` rounds, each solver in turn,
    in CPU time (time.process_time: the machine is shared, and descheduling would otherwise count), medians."""
    print(f"\nik_batch: {n} targets in one call, per-target CPU times, median of {repeats} interleaved rounds")
    for name, frame in ROBOTS:
        robot = kin.load(name)
        targets = robot.fk_batch(robot.random_q_batch(n, np.random.default_rng([seed, 13])), frame)
        robot.ik_batch(targets[:50], frame, rng=0)  # warm: the seed table
        robot.ik(targets[0], frame)
        theirs = RTB(name, tol=RTB_MATCHED_TOL) if rtb is not None else None
        rtb_targets = theirs.targets(n, np.random.default_rng([seed, 14])) if theirs is not None else None
        ours, singles, loops, rtb_good = [], [], [], 0.0
        for _ in range(repeats):
            t0 = time.process_time()
            result = robot.ik_batch(targets, frame, rng=1)
            ours.append((time.process_time() - t0) / n * 1e6)
            t0 = time.process_time()
            for t in targets[:200]:
                robot.ik(t, frame)
            singles.append((time.process_time() - t0) / 200 * 1e6)
            if theirs is not None:
                good = 0
                t0 = time.process_time()
                answers = [theirs.solve(t) for t in rtb_targets]
                loops.append((time.process_time() - t0) / n * 1e6)
                good = sum(bool(a[1]) and theirs.verify(a[2], t) for a, t in zip(answers, rtb_targets))
                rtb_good = good / n
        verified = verified_batch(robot, frame, result, targets)
        ours_med, single = float(np.median(ours)), float(np.median(singles))
        ok_ik = single >= BATCH_SPEEDUP_IK * ours_med
        print(f"{name:6s} ik_batch {ours_med:7.1f} µs/target (verified {100 * verified:5.1f}%); robot.ik {single:6.1f} "
              f"µs/target → {single / ours_med:4.1f}× ({goal(f'{name} ik_batch ≥ {BATCH_SPEEDUP_IK}× robot.ik', ok_ik)})")
        goals.append((f"{name} ik_batch verified ≥ {100 * MIN_SUCCESS:g}%", verified >= MIN_SUCCESS))
        if theirs is not None:
            per = float(np.median(loops))
            met = per >= BATCH_SPEEDUP_RTB * ours_med and verified >= MIN_SUCCESS
            print(f"{name:6s} RTB ik_LM loop (tol matched to 1e-6) {per:7.1f} µs/target (verified {100 * rtb_good:5.1f}%) "
                  f"→ ik_batch {per / ours_med:4.1f}× faster ({goal(f'{name} ik_batch ≥ {BATCH_SPEEDUP_RTB}× RTB', met)})")


def hp_robot(robot, frame):
    """EAIK's own solver for the arm, built from the same joint axes (what robot.ik_solutions wraps)."""
    from eaik.IK_HP import HPRobot
    from kinematics.ik.analytic import analytic_chain

    chain = analytic_chain(robot, robot.frame_id(frame), ())
    # HPRobot takes the tool's rotation as the identity: targets are given as T·diag(R0ᵀ, 1)
    return HPRobot(chain.H, chain.P), chain.R_tool


def analytic_rows(seed: int, n: int) -> None:
    """ik_solutions against EAIK's own call and robot.ik; the analytic batch against EAIK's IK_batched."""
    print(f"\nanalytic IK, UR5 ({n} targets, CPU time per call, interleaved in blocks)")
    robot, frame = kin.load("ur5"), "tool0"
    targets = robot.fk_batch(robot.random_q_batch(n, np.random.default_rng([seed, 15])), frame)
    eaik_robot, R0 = hp_robot(robot, frame)
    tool = np.eye(4)
    tool[:3, :3] = R0.T
    eaik_targets = targets @ tool
    robot.ik_solutions(targets[0])
    robot.ik(targets[0])
    times = {"ik_solutions": [], "unverified": [], "eaik": [], "ik": []}
    calls = {"ik_solutions": lambda k: robot.ik_solutions(targets[k]),
             "unverified": lambda k: robot.ik_solutions(targets[k], verify=False),
             "eaik": lambda k: eaik_robot.IK(eaik_targets[k]), "ik": lambda k: robot.ik(targets[k])}
    for start in range(0, n, BLOCK):  # in blocks, the order alternating; CPU time per call
        block = range(start, min(start + BLOCK, n))
        for key in (list(calls) if (start // BLOCK) % 2 == 0 else list(calls)[::-1]):
            call = calls[key]
            for k in block:
                t0 = time.process_time()
                call(k)
                times[key].append(time.process_time() - t0)
    med = {key: float(np.median(v)) * 1e6 for key, v in times.items()}
    counts = [len(robot.ik_solutions(t)) for t in targets[:200]]
    print(f"ur5    robot.ik_solutions median {med['ik_solutions']:6.1f} µs ({np.mean(counts):.1f} verified branches "
          f"on average); EAIK calculate_IK {med['eaik']:6.1f} µs → {med['ik_solutions'] / med['eaik']:4.2f}× "
          f"({goal(f'ik_solutions ≤ {WRAPPER_LIMIT}× EAIK', med['ik_solutions'] <= WRAPPER_LIMIT * med['eaik'])})")
    print(f"ur5    robot.ik_solutions(verify=False) median {med['unverified']:6.1f} µs → "
          f"{med['unverified'] / med['eaik']:4.2f}× EAIK's call")
    print(f"ur5    robot.ik (numerical) median {med['ik']:6.1f} µs → ik_solutions {med['ik'] / med['ik_solutions']:4.1f}× "
          f"faster ({goal(f'ik_solutions ≥ {ANALYTIC_VS_NUMERICAL}× robot.ik', med['ik'] >= ANALYTIC_VS_NUMERICAL * med['ik_solutions'])})")
    ours, theirs = np.inf, np.inf
    for _ in range(5):  # CPU time: both use two threads
        t0 = time.process_time()
        result = robot.ik_batch(targets, method="analytic")
        ours = min(ours, time.process_time() - t0)
        t0 = time.process_time()
        eaik_robot.IK_batched(eaik_targets, 2)
        theirs = min(theirs, time.process_time() - t0)
    ours, theirs = ours / n * 1e6, theirs / n * 1e6
    verified = verified_batch(robot, frame, result, targets)
    print(f"ur5    ik_batch(method='analytic') {ours:5.1f} µs/target (verified {100 * verified:5.1f}%); EAIK "
          f"IK_batched {theirs:5.1f} µs/target → {ours / theirs:4.2f}× "
          f"({goal(f'analytic batch ≤ {ANALYTIC_BATCH_LIMIT}× EAIK IK_batched', ours <= ANALYTIC_BATCH_LIMIT * theirs)})")


def reach_rows(seed: int, queries: int) -> None:
    """Reachability throughput on 1 vs 2 dask workers, threads vs processes, one large map, and the numerical
    map against the analytic one cell by cell."""
    from kinematics.workspace import reachability_map

    robot = kin.load("ur5")
    print("\nreachability maps, UR5 (dask)")
    settings = {"resolution": 0.1, "orientations": 24, "rng": seed, "progress": False}
    reachability_map(robot, scheduler="sync", **settings)  # warm: the solver, imports
    rows = {}
    for label, options in (("processes, 1 worker", {"workers": 1}), ("processes, 2 workers", {"workers": 2}),
                           ("threads, 2 workers", {"scheduler": "threads", "workers": 2}),
                           ("processes, 1 worker ", {"workers": 1}), ("processes, 2 workers ", {"workers": 2})):
        t0 = time.perf_counter()
        m = reachability_map(robot, **settings, **options)
        elapsed = time.perf_counter() - t0
        rows.setdefault(label.strip(), []).append(m.reached.size / elapsed)
    rate = {label: float(np.median(values)) for label, values in rows.items()}
    for label, value in rate.items():
        print(f"ur5    {label:22s} {value:9.0f} queries/s")
    speedup = rate["processes, 2 workers"] / rate["processes, 1 worker"]
    print(f"ur5    2 workers / 1 worker: {speedup:4.2f}× ({goal(f'2 dask workers ≥ {WORKER_SPEEDUP}× one', speedup >= WORKER_SPEEDUP)});"
          f" threads / processes (2 each): {rate['threads, 2 workers'] / rate['processes, 2 workers']:4.2f}×")
    # one map of at least `queries` queries: resolution 0.05 m and 50 orientations give about 1.5 million
    big = {"resolution": 0.05, "orientations": max(50, 1), "rng": seed}
    t0 = time.perf_counter()
    m = reachability_map(robot, **big, progress=False)  # (progress=True shows dask's bar)
    elapsed = time.perf_counter() - t0
    print(f"ur5    map of {len(m)} voxels × {m.orientations.shape[0]} orientations = {m.reached.size:,} IK queries "
          f"in {elapsed:.1f} s ({m.reached.size / elapsed:,.0f}/s); reachable voxels {int((m.reachability > 0).sum())}, "
          f"dexterous (all orientations) {int((m.reachability == 1).sum())}")
    goals.append((f"reachability map ≥ {queries:,} queries", m.reached.size >= queries))
    # numerical against analytic, cell by cell (a bounded budget per query)
    settings = {"resolution": 0.1, "orientations": 24, "rng": seed, "progress": False}
    analytic = reachability_map(robot, method="analytic", **settings)
    t0 = time.perf_counter()
    numerical = reachability_map(robot, method="dls", **settings)
    elapsed = time.perf_counter() - t0
    agree = float((numerical.reached == analytic.reached).mean())
    false_positive = int((numerical.reached & ~analytic.reached).sum())
    missed = int((~numerical.reached & analytic.reached).sum())
    print(f"ur5    numerical (dls, max_iter {40}, 2 restarts) vs analytic, {analytic.reached.size:,} cells: agreement "
          f"{100 * agree:5.2f}%, {missed} reachable cells missed, {false_positive} false successes "
          f"({numerical.reached.size / elapsed:,.0f} queries/s numerical)")
    goals.append(("numerical map: no false successes", false_positive == 0))


def baseline_rows(path: str, seed: int, n: int) -> None:
    """robot.ik of another checkout (copied as a package of another name) against ours, interleaved."""
    import importlib
    import shutil
    import tempfile

    folder = tempfile.mkdtemp()
    shutil.copytree(f"{path}/kinematics", f"{folder}/kinematics_baseline")
    sys.path.insert(0, folder)
    baseline = importlib.import_module("kinematics_baseline")
    print(f"\nrobot.ik against the package at {path} (interleaved, {n} targets)")
    for name, frame in ROBOTS:
        mine, theirs = kin.load(name), baseline.load(name)
        targets = mine.fk_batch(mine.random_q_batch(n, np.random.default_rng([seed, 16])), frame)
        mine.ik(targets[0], frame)
        theirs.ik(targets[0], frame)
        times = {"ours": [], "baseline": []}
        for start in range(0, n, BLOCK):
            order = (("ours", mine), ("baseline", theirs))
            for key, robot in (order if (start // BLOCK) % 2 == 0 else order[::-1]):
                for t in targets[start:start + BLOCK]:
                    t0 = time.perf_counter()
                    robot.ik(t, frame)
                    times[key].append(time.perf_counter() - t0)
        a, b = np.median(times["ours"]) * 1e6, np.median(times["baseline"]) * 1e6
        print(f"{name:6s} robot.ik median: this checkout {a:6.1f} µs, baseline {b:6.1f} µs → {a / b:4.2f}×")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1000, help="targets per robot (default 1000)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the target draws")
    parser.add_argument("--robot", choices=[name for name, _ in ROBOTS], action="append",
                        help="only this robot (repeatable; default: all)")
    parser.add_argument("--only", choices=["single", "scale", "batch", "analytic"],
                        help="only the single-target rows, the at-scale rows, or of these the ik_batch or analytic ones")
    parser.add_argument("--batch-n", type=int, default=BATCH_N, help=f"targets of the batch rows (default {BATCH_N})")
    parser.add_argument("--reach-queries", type=int, default=1_000_000, help="least IK queries of the large map")
    parser.add_argument("--baseline", help="a checkout whose robot.ik is timed against ours (e.g. /work/main)")
    args = parser.parse_args(argv)
    failed = False
    if args.only != "single":
        if args.only in (None, "scale", "batch"):
            batch_rows(args.seed, args.batch_n)
        if args.only in (None, "scale", "analytic"):
            analytic_rows(args.seed, 1000)
        if args.only in (None, "scale"):
            reach_rows(args.seed, args.reach_queries)
        print("\ngoals: " + ", ".join(f"{label}: {'met' if met else 'MISSED'}" for label, met in goals))
        failed |= not all(met for _, met in goals)
        if args.only is not None:
            return 1 if failed else 0

    if args.baseline:
        baseline_rows(args.baseline, args.seed, 500)
    print(f"{args.n} random reachable targets per robot, joint limits on, verified to {TOL:g} m / {TOL:g} rad")
    if rtb is None:
        print("Robotics Toolbox for Python: not installed (see the commands at the top of this file)")
    header = f"{'robot':6s} {'solver':38s} {'success':>8s} {'verified':>9s} {'median':>9s} {'mean':>9s} {'p90':>9s} {'max':>9s} {'iter':>5s} {'first':>8s}"
    print(header + "\n" + "-" * len(header))
    for name, frame in ROBOTS:
        if args.robot and name not in args.robot:
            continue
        rng = np.random.default_rng([args.seed, 99])
        solvers = [Ours(name, frame, rng), Ours(name, frame, rng, q0_random=True)]
        if rtb is not None:
            solvers += [RTB(name), RTB(name, tol=RTB_MATCHED_TOL)]
        analytic = [Analytic(solvers[0].robot)] if name == "ur5" else []
        rows = run(solvers + analytic, args.n, args.seed)
        if analytic:
            targets = analytic[0].targets(args.n, np.random.default_rng([args.seed, len(solvers)]))  # those of run()
            rows.append(analytic[0].batch(targets))
        for row in rows:
            times = " ".join(f"{'—':>9s}" if np.isnan(row[key]) else f"{row[key]:7.{1 if row[key] < 10 else 0}f}µs"
                             for key in ("median", "mean", "p90", "max"))
            first = f"{'—':>8s}" if np.isnan(row["first"]) else f"{row['first']:6.1f}ms"
            print(f"{name:6s} {row['label']:38s} {100 * row['success']:7.1f}% {100 * row['verified']:8.1f}% "
                  f"{times} {row['iterations']:5.0f} {first}")
        if rtb is None:
            print(f"{name:6s} {RTB.label:38s} not installed")
        else:
            ours = rows[0]
            for theirs in rows[2:4]:  # RTB's two rows
                print(f"{name:6s} ours/{theirs['label']}: median {ours['median'] / theirs['median']:.2f}, "
                      f"mean {ours['mean'] / theirs['mean']:.2f}")
            failed |= ours["median"] > rows[2]["median"]
        if analytic:
            single, batch = rows[-2], rows[-1]
            print(f"{name:6s} robot.ik median / analytic: one call {rows[0]['median'] / single['median']:.1f}×, "
                  f"batch {rows[0]['median'] / batch['median']:.1f}× (at least {ANALYTIC_SPEEDUP}× asked)")
            failed |= rows[0]["median"] < ANALYTIC_SPEEDUP * batch["median"] or min(single["verified"], batch["verified"]) < 1.0
        failed |= rows[0]["verified"] < MIN_SUCCESS
    print("(times per solve; iter = median iterations; first = the first solve, which builds our seed table)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
