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

RTB is installed only in the benchmark's own virtual environment, never as a dependency:

    python3 -m venv /tmp/rtb-venv
    /tmp/rtb-venv/bin/pip install roboticstoolbox-python    # pulls numpy, scipy, spatialmath
    /tmp/rtb-venv/bin/pip install -e /work/main             # this package (pin, example-robot-data)
    /tmp/rtb-venv/bin/python benchmarks/ik.py               # 1000 targets per robot
    /tmp/rtb-venv/bin/python benchmarks/ik.py --n 200 --robot ur5

Without RTB (e.g. ``/work/venv/bin/python benchmarks/ik.py``) RTB's rows read "not installed".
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


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1000, help="targets per robot (default 1000)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the target draws")
    parser.add_argument("--robot", choices=[name for name, _ in ROBOTS], action="append",
                        help="only this robot (repeatable; default: all)")
    args = parser.parse_args(argv)

    print(f"{args.n} random reachable targets per robot, joint limits on, verified to {TOL:g} m / {TOL:g} rad")
    if rtb is None:
        print("Robotics Toolbox for Python: not installed (see the commands at the top of this file)")
    header = f"{'robot':6s} {'solver':38s} {'success':>8s} {'verified':>9s} {'median':>9s} {'mean':>9s} {'p90':>9s} {'max':>9s} {'iter':>5s} {'first':>8s}"
    print(header + "\n" + "-" * len(header))
    failed = False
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
