"""How long ``import kinematics`` takes, as a ratio to ``import numpy`` (which it needs), in fresh interpreters.

    python benchmarks/import_time.py [--runs 15]

Each run starts two new interpreters, one importing numpy alone and one importing kinematics (numpy
included), alternating; the medians and their ratio are printed. The package imports numpy and the
standard library only (tests/test_package.py::test_import_is_light checks which modules load); the rest
is its own modules. Target: at most 2× numpy's import. Exits 1 if it is missed.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys

CODE = "import time; t = time.perf_counter(); import {module}; print(time.perf_counter() - t)"
TARGET = 2.0


def seconds(module: str) -> float:
    out = subprocess.run([sys.executable, "-X", "frozen_modules=on", "-c", CODE.format(module=module)],
                         capture_output=True, text=True, check=True).stdout
    return float(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args(argv)
    seconds("kinematics")  # compile the bytecode once
    numpy, kinematics = [], []
    for k in range(args.runs):
        order = [("numpy", numpy), ("kinematics", kinematics)]
        for module, times in order if k % 2 == 0 else order[::-1]:
            times.append(seconds(module))
    t_numpy, t_kin = statistics.median(numpy), statistics.median(kinematics)
    ratio = t_kin / t_numpy
    print(f"import numpy       {t_numpy * 1e3:7.1f} ms (median of {args.runs})")
    print(f"import kinematics  {t_kin * 1e3:7.1f} ms (numpy included)")
    print(f"ratio              {ratio:7.2f}   target ≤ {TARGET}×  {'ok' if ratio <= TARGET else 'MISSED'}")
    return 0 if ratio <= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
