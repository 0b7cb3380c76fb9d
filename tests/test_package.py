"""The package as a whole: a light import, a complete ``__all__``, one exception root."""

import doctest
import importlib
import json
import pkgutil
import subprocess
import sys

import kinematics as kin

HEAVY = ("pinocchio", "matplotlib", "meshcat")


def run_fresh(code):
    """Run ``code`` in a new interpreter (no modules inherited from pytest) and return its stdout."""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_import_is_fast_and_light():
    code = (
        "import json, sys, time\n"
        "start = time.perf_counter()\n"
        "import kinematics\n"
        "elapsed = time.perf_counter() - start\n"
        f"heavy = sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r})\n"
        "print(json.dumps({'elapsed': elapsed, 'heavy': heavy}))\n"
    )
    reports = [json.loads(run_fresh(code)) for _ in range(3)]  # best of three: the machine is shared
    assert reports[0]["heavy"] == []
    fastest = min(r["elapsed"] for r in reports)
    assert fastest < 0.5, f"import kinematics took {fastest:.2f} s"


def test_star_import_matches_all():
    code = (
        "from kinematics import *\n"
        "import kinematics\n"
        "missing = [n for n in kinematics.__all__ if n not in globals()]\n"
        "print(len(kinematics.__all__), missing)\n"
    )
    count, missing = run_fresh(code).split(maxsplit=1)
    assert int(count) > 0 and missing.strip() == "[]"


def test_every_name_in_all_exists_once():
    assert len(kin.__all__) == len(set(kin.__all__))
    for name in kin.__all__:
        assert hasattr(kin, name), name


def test_exception_hierarchy():
    assert issubclass(kin.KinematicsError, ValueError)
    assert issubclass(kin.URDFError, kin.KinematicsError)
    assert issubclass(kin.UnreachableError, kin.KinematicsError)
    assert issubclass(kin.GimbalLockWarning, UserWarning)


def test_every_docstring_example_runs():
    """The examples in the docstrings are doctests: each module's run, none fails."""
    attempted = 0
    for info in pkgutil.walk_packages(kin.__path__, "kinematics."):
        if info.name.endswith("__main__"):
            continue
        result = doctest.testmod(importlib.import_module(info.name), optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.failed == 0, info.name
        attempted += result.attempted
    assert attempted >= 5
