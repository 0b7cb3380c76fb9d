"""How long an explorer takes to answer a slider: the update callback (redraw) plus the PNG the widget shows,
against a baseline measured in the same run — an empty figure of the same size rendered to PNG, which is what
any matplotlib-in-a-widget explorer pays at least.

Each explorer and the baseline are timed alternately, ``--repeat`` times, and the medians are compared.

    python benchmarks/explorers.py              # 15 repetitions
    python benchmarks/explorers.py --quick      # 5

Exits 1 if a slider takes more than LIMIT times the baseline.
"""

from __future__ import annotations

import argparse
import io
import statistics
import sys
import time

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg

from kinematics import plotting

LIMIT = 4.0
"""Largest accepted ratio of (update + live PNG) to the empty figure's PNG."""

SLIDERS = {
    "euler_explorer": ("beta", -1.5, 1.5),
    "dh_explorer": ("theta", -3.0, 3.0),
    "ik_2r_explorer": ("x", -0.9, 0.9),
    "icr_explorer": ("phi3", -3.0, 3.0),
    "differential_drive_explorer": ("v_r", -1.0, 1.0),
    "bicycle_explorer": ("alpha", -1.3, 1.3),
}


def baseline(figsize: tuple[float, float], dim: int) -> float:
    from matplotlib.figure import Figure

    figure = Figure(figsize=figsize, dpi=plotting.DPI)
    figure.add_subplot(projection="3d" if dim == 3 else None)
    FigureCanvasAgg(figure)
    start = time.perf_counter()
    figure.savefig(io.BytesIO(), format="png")
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--quick", action="store_true", help="5 repetitions")
    args = parser.parse_args()
    repeat = 5 if args.quick else args.repeat
    rng = np.random.default_rng(0)
    worst = 0.0
    print(f"{'explorer':30s} {'slider [ms]':>12s} {'baseline [ms]':>14s} {'ratio':>6s}")
    for name, (control, low, high) in SLIDERS.items():
        explorer = getattr(plotting, name)()
        ours, base = [], []
        for _ in range(repeat):
            start = time.perf_counter()
            explorer.update(**{control: float(rng.uniform(low, high))})
            explorer.png(tight=False)  # what the widget's image shows
            ours.append(time.perf_counter() - start)
            base.append(baseline(explorer.figsize, explorer.dim))
        ratio = statistics.median(ours) / statistics.median(base)
        worst = max(worst, ratio)
        print(f"{name:30s} {1000 * statistics.median(ours):12.1f} {1000 * statistics.median(base):14.1f} {ratio:6.2f}")
    print(f"worst ratio {worst:.2f} (limit {LIMIT})")
    return 0 if worst <= LIMIT else 1


if __name__ == "__main__":
    sys.exit(main())
