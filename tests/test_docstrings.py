"""Every public docstring passes numpydoc's validation, with the checks of the docs build.

The names: everything in ``kinematics.__all__``, the public members of ``kinematics.Robot``, and every public
function, class and method of the modules listed below (for ``kinematics.robot``, the names of its
``__all__``). The check set comes from ``docs/docstring_rules.py``, which ``docs/conf.py`` uses too, so the
rule holds without building the docs.
"""

import functools
import importlib
import importlib.util
import inspect
import pkgutil
import re
from pathlib import Path

import pytest
from numpydoc.docscrape import FunctionDoc
from numpydoc.validate import get_validation_checks, validate

import kinematics as kin

_RULES_FILE = Path(__file__).resolve().parent.parent / "docs" / "docstring_rules.py"
_spec = importlib.util.spec_from_file_location("docstring_rules", _RULES_FILE)
assert _spec is not None and _spec.loader is not None
rules = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(rules)

CHECKS = get_validation_checks(rules.CHECKS)

MODULES = ("kinematics", "kinematics.errors", "kinematics.validation", "kinematics.files", "kinematics.velocity",
           "kinematics.jacobians")
"""Modules whose every public function, class and method is validated."""
PACKAGES = ("kinematics.spatial", "kinematics.dh", "kinematics.urdf", "kinematics.descriptions",
            "kinematics.closed_form", "kinematics.mobile", "kinematics.ik", "kinematics.workspace", "kinematics.viewer",
            "kinematics.cli", "kinematics.plotting", "kinematics.exercises")
"""Packages whose every module is validated as those of MODULES are."""
EXPORTS = ("kinematics.robot",)
"""Packages of which the names in ``__all__`` (and their members) are validated."""


def _is_protocol(cls):
    """Whether ``cls`` is a ``typing.Protocol``: a static type of what an algorithm reads, not called by users."""
    return bool(getattr(cls, "_is_protocol", False))


def _members(name, cls):
    """``name.member`` for the public methods and properties that ``cls`` defines itself."""
    out = []
    for member, value in vars(cls).items():
        if member.startswith("_"):
            continue
        if inspect.isfunction(value) or isinstance(value, (property, classmethod, staticmethod,
                                                           functools.cached_property)):
            out.append(f"{name}.{member}")
    return out


def _with_members(name, obj):
    if inspect.isclass(obj):
        return [] if _is_protocol(obj) else [name, *_members(name, obj)]
    return [name]


def _module_names(module_name):
    module = importlib.import_module(module_name)
    names = []
    for attribute, obj in vars(module).items():
        if attribute.startswith("_") or getattr(obj, "__module__", None) != module_name:
            continue
        if inspect.isfunction(obj) or inspect.isclass(obj):
            names += _with_members(f"{module_name}.{attribute}", obj)
    return names


def public_names():
    """Every name validated, in a stable order."""
    names = [f"kinematics.{name}" for name in kin.__all__]
    names += [f"kinematics.Robot.{member}" for member in dir(kin.Robot) if not member.startswith("_")]
    modules = list(MODULES)
    for package in PACKAGES:
        modules.append(package)
        modules += [info.name for info in pkgutil.walk_packages(importlib.import_module(package).__path__,
                                                                f"{package}.")
                    if not info.name.endswith(".__main__")]  # `python -m kinematics.cli` runs the command on import
    for module in modules:
        names += _module_names(module)
    for package in EXPORTS:
        module = importlib.import_module(package)
        for export in module.__all__:
            if getattr(kin, export, None) is not getattr(module, export):  # not validated as kinematics.NAME already
                names += _with_members(f"{package}.{export}", getattr(module, export))
    names = list(dict.fromkeys(names))
    return names


NAMES = public_names()


def test_the_names_cover_the_api():
    assert len(NAMES) > 300
    for name in ("kinematics.load", "kinematics.Robot", "kinematics.Robot.fk", "kinematics.Robot.jacobian_dot",
                 "kinematics.rot_x", "kinematics.closed_form.planar.planar_2r_ik",
                 "kinematics.mobile.models.Bicycle.omega", "kinematics.urdf.read.parse_urdf",
                 "kinematics.validation.check_array"):
        assert name in NAMES, name


SENTENCE_END = re.compile(r"\.\s")
"""Where autosummary ends a summary: at the first period followed by white space ("Eq. 3.57" included)."""


@pytest.mark.parametrize("name", NAMES)
def test_docstring_passes_numpydoc_validation(name):
    report = validate(name)
    errors = [f"{code}: {message}" for code, message in report["errors"] if code in CHECKS]
    summary = report["docstring"].split("\n")[0]
    if SENTENCE_END.search(summary.rstrip(".")):
        errors.append(f"the summary is more than one sentence (autosummary cuts it after the first): {summary!r}")
    assert not errors, "\n".join([name, *errors])


BOUND = [member for member in dir(kin.Robot) if not member.startswith("_")
         and inspect.isfunction(getattr(kin.Robot, member))
         and next(iter(inspect.signature(getattr(kin.Robot, member)).parameters)) == "robot"]
"""Methods Robot binds from the algorithm modules: functions whose first parameter is the robot."""


@pytest.mark.parametrize("member", BOUND)
def test_bound_methods_document_every_parameter_after_the_robot(member):
    """Their ``# numpydoc ignore=PR01`` spares only ``robot`` (the method's self): the rest are documented."""
    function = getattr(kin.Robot, member)
    documented = [parameter.name for parameter in FunctionDoc(function)["Parameters"]]
    assert documented == list(inspect.signature(function).parameters)[1:]


def test_every_public_name_has_a_page_in_the_api_reference():
    """docs/api.md lists every name of ``kinematics.__all__`` (the pages of the API reference are generated from
    those lists)."""
    listed = set(re.findall(r"^   (\w+)$", (_RULES_FILE.parent / "api.md").read_text(encoding="utf-8"), re.MULTILINE))
    missing = [name for name in kin.__all__ if name not in listed]
    assert not missing, missing
