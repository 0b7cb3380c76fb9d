"""The package as a whole: a light import, a complete ``__all__``, one exception root."""

import doctest
import importlib
import json
import pkgutil
import subprocess
import sys

import kinematics as kin

HEAVY = ("pinocchio", "matplotlib", "meshcat", "yourdfpy", "trimesh", "scipy", "sympy", "dask", "distributed", "eaik",
         "mujoco", "coal", "ipywidgets", "xacro", "tornado", "zmq", "eigenpy")
"""Packages that ``import kinematics`` must not load (each costs 0.1–1 s, or starts threads): the names that
need them load them on first use. How long the import takes is measured by benchmarks/import_time.py."""


def run_fresh(code):
    """Run ``code`` in a new interpreter (no modules inherited from pytest) and return its stdout."""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_import_is_light():
    code = (
        "import json, sys\n"
        "before = set(sys.modules)\n"
        "import kinematics\n"
        "new = sorted(set(sys.modules) - before)\n"
        f"heavy = sorted(m for m in new if m.split('.')[0] in {HEAVY!r})\n"
        "threads = __import__('threading').active_count()\n"
        "roots = sorted({m.split('.')[0] for m in new})\n"
        "print(json.dumps({'heavy': heavy, 'threads': threads, 'third_party': roots}))\n"
    )
    report = json.loads(run_fresh(code))
    assert report["heavy"] == [], report["heavy"]
    assert report["threads"] == 1  # no server, no pool started
    assert set(report["third_party"]) - set(sys.stdlib_module_names) <= {"kinematics", "numpy"}, report["third_party"]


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
