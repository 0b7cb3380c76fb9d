"""Twists: accuracy of se3_exp / se3_log over thousands of samples, and their speed against Pinocchio.

Accuracy. For each group of rotation angles (uniform in [0, π], small, within 1e-9 of 0, near π,
within 1e-9 of π, exactly 0) ``--samples`` twists ``[v, ω]`` (v ~ N(0, 1) [m], random axes) are
drawn; the reference transform is scipy's ``expm`` of the 4×4 twist matrix. Printed: the largest
entry of |se3_exp(ξ) − expm| , of |se3_log(expm) − ξ| (the generating twist), of the same against
scipy's ``logm`` (for θ <= 3: towards π the principal logarithm is ill-conditioned), and
of Pinocchio's exp6 / log6 against the same references, for comparison.

Speed. A batch of 10^5 twists through se3_exp and se3_log against a Python loop over Pinocchio's
exp6 / log6 (the way one would use them from numpy), timed alternately in one run, best of
``--repeat``; printed as ratios ours / Pinocchio.

    python benchmarks/se3.py              # 2000 samples per group, 10^5 for the timing, 7 repetitions
    python benchmarks/se3.py --quick      # 500 samples, 2·10^4, 3 repetitions

Exits 1 if an error of ours exceeds 1e-13.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
import pinocchio as pin
import scipy.linalg

import kinematics as kin

LIMIT = 1e-13
"""Largest accepted error of se3_exp / se3_log against the references [m or rad]."""
LOGM_BELOW = 3.0
"""logm is compared only for rotation angles up to this [rad]: the principal logarithm degrades towards π."""


def hat(xi: np.ndarray) -> np.ndarray:
    v, w = xi[:3], xi[3:]
    return np.array([[0.0, -w[2], w[1], v[0]], [w[2], 0.0, -w[0], v[1]], [-w[1], w[0], 0.0, v[2]], [0.0] * 4])


def groups(n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    angles = {
        "θ uniform in [0, π]": rng.uniform(0.0, np.pi, n),
        "θ in 1e-12 .. 0.1": 10.0 ** rng.uniform(-12, -1, n),
        "θ within 1e-9 of 0": rng.uniform(0.0, 1e-9, n),
        "θ = 0": np.zeros(n),
        "π − θ in 1e-9 .. 0.1": np.pi - 10.0 ** rng.uniform(-9, -1, n),
        "θ within 1e-9 of π": np.pi - rng.uniform(0.0, 1e-9, n),
    }
    out = {}
    for name, theta in angles.items():
        axes = rng.normal(size=(n, 3))
        axes /= np.linalg.norm(axes, axis=1, keepdims=True)
        out[name] = np.concatenate([rng.normal(size=(n, 3)), axes * theta[:, None]], axis=1)
    return out


def accuracy(n: int, rng: np.random.Generator) -> float:
    print(f"accuracy: {n} twists per group, largest entry of the difference")
    header = f"{'group':22s} {'exp−expm':>9s} {'log−ξ':>9s} {'log−logm':>9s} | {'pin exp6':>9s} {'pin log6':>9s}"
    print(header)
    worst = 0.0
    for name, xi in groups(n, rng).items():
        H = np.array([scipy.linalg.expm(hat(x)) for x in xi])
        exp_err = np.abs(kin.se3_exp(xi) - H).max()
        log_err = np.abs(kin.se3_log(H) - xi).max()
        logm = "—"
        away = H[np.linalg.norm(xi[:, 3:], axis=1) <= LOGM_BELOW][:500]
        if len(away):
            L = np.array([scipy.linalg.logm(h).real for h in away])
            ref = np.stack([L[:, 0, 3], L[:, 1, 3], L[:, 2, 3], L[:, 2, 1], L[:, 0, 2], L[:, 1, 0]], axis=1)
            logm = f"{np.abs(kin.se3_log(away) - ref).max():9.1e}"
        pin_exp = np.abs(np.array([pin.exp6(x).homogeneous for x in xi]) - H).max()
        pin_log = np.abs(np.array([pin.log6(h).vector for h in H]) - xi).max()
        print(f"{name:22s} {exp_err:9.1e} {log_err:9.1e} {logm:>9s} | {pin_exp:9.1e} {pin_log:9.1e}")
        worst = max(worst, exp_err, log_err)
    return worst


def speed(n: int, repeat: int, rng: np.random.Generator) -> None:
    xi = next(iter(groups(n, rng).values()))
    H = kin.se3_exp(xi)
    pairs = {
        "se3_exp (batch) / pin.exp6 (loop)": (lambda: kin.se3_exp(xi), lambda: [pin.exp6(x).homogeneous for x in xi]),
        "se3_log (batch) / pin.log6 (loop)": (lambda: kin.se3_log(H), lambda: [pin.log6(h).vector for h in H]),
    }
    print(f"\nspeed: {n} transforms, best of {repeat}, timed alternately")
    for name, (ours, theirs) in pairs.items():
        best = [np.inf, np.inf]
        for k in range(repeat):
            for side in ((0, 1) if k % 2 == 0 else (1, 0)):
                start = time.perf_counter()
                (ours if side == 0 else theirs)()
                best[side] = min(best[side], time.perf_counter() - start)
        print(f"  {name}: {best[0] / best[1]:.3f}  ({best[0] * 1e3:.1f} ms vs {best[1] * 1e3:.1f} ms)")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--samples", type=int, default=None)
    parser.add_argument("--repeat", type=int, default=None)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    worst = accuracy(args.samples or (500 if args.quick else 2000), rng)
    speed(20_000 if args.quick else 100_000, args.repeat or (3 if args.quick else 7), rng)
    print(f"\nworst error of ours: {worst:.1e} (limit {LIMIT:g})")
    return 0 if worst <= LIMIT else 1


if __name__ == "__main__":
    sys.exit(main())
