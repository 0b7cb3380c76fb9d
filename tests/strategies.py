"""Hypothesis strategies for the fuzz and property suite (tests/test_fuzz.py).

Valid input is drawn densely near the singularities where formulas break down (angles near 0 and
±π, Euler gimbal lock, quaternions just off unit norm); bad input covers the ways an argument can be
wrong (non-finite, wrong shape or type, out of range). ``mutated_urdfs`` takes real URDF files (the
shipped ``urdf/*.urdf`` and several example-robot-data robots) and breaks them element by element.
"""

from __future__ import annotations

import copy
import math
import xml.etree.ElementTree as ET
from functools import lru_cache
from pathlib import Path

import numpy as np
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parent.parent
ROBOT_DATA = ("ur5", "panda", "double_pendulum_continuous", "kinova", "so100", "solo12")
"""example-robot-data robots whose URDFs are mutated, next to the shipped ones (small and varied)."""

# -- numbers -----------------------------------------------------------------------------------------

SINGULAR_ANGLES = (0.0, math.pi, -math.pi, math.pi / 2, -math.pi / 2, 2 * math.pi)


def finite(limit: float = 10.0) -> st.SearchStrategy[float]:
    return st.floats(-limit, limit, allow_nan=False, allow_infinity=False)


def near_singular_angles() -> st.SearchStrategy[float]:
    """Angles at or within 1e-3 of 0, ±π/2, ±π, 2π, with offsets down to the subnormal range."""
    offsets = st.one_of(
        st.just(0.0),
        st.floats(-1e-3, 1e-3, allow_nan=False),
        st.integers(8, 320).flatmap(lambda k: st.sampled_from([10.0**-k, -(10.0**-k)])),
    )
    return st.tuples(st.sampled_from(SINGULAR_ANGLES), offsets).map(lambda t: t[0] + t[1])


def angles() -> st.SearchStrategy[float]:
    return st.one_of(finite(math.pi), near_singular_angles())


NON_FINITE = (math.nan, math.inf, -math.inf)


def bad_numbers() -> st.SearchStrategy:
    """Things that are not a finite real number: NaN, ±inf, strings, None, booleans, complex, objects, overflow."""
    return st.one_of(
        st.sampled_from(NON_FINITE),
        st.sampled_from(["abc", "", "1.0", True, 1j, object(), 10**400, [1.0, 2.0], {"a": 1.0}]),
    )


# -- vectors and rotations -----------------------------------------------------------------------


def vectors(n: int = 3, limit: float = 10.0) -> st.SearchStrategy[np.ndarray]:
    return st.lists(finite(limit), min_size=n, max_size=n).map(np.array)


def unit_vectors() -> st.SearchStrategy[np.ndarray]:
    """Unit 3-vectors: random directions and the coordinate axes perturbed by tiny amounts."""
    random = vectors(3, 1.0).filter(lambda v: np.linalg.norm(v) > 1e-3)
    axes = st.tuples(st.sampled_from(tuple(np.eye(3))), vectors(3, 1e-9)).map(lambda t: t[0] + t[1])
    return st.one_of(random, axes).map(lambda v: v / np.linalg.norm(v))


def unit_quaternions() -> st.SearchStrategy[np.ndarray]:
    """Unit quaternions [w, x, y, z] of either sign, near the identity and near half turns included."""
    return st.tuples(unit_vectors(), angles(), st.sampled_from([1.0, -1.0])).map(
        lambda t: t[2] * np.concatenate([[math.cos(t[1] / 2)], math.sin(t[1] / 2) * t[0]])
    )


def scaled_quaternions(low: float, high: float) -> st.SearchStrategy[tuple[np.ndarray, float]]:
    """``(q · s, s)`` for a unit quaternion q and a norm error ``|s − 1|`` in ``[low, high]``."""
    error = st.floats(low, high, allow_nan=False).flatmap(lambda e: st.sampled_from([1.0 + e, 1.0 - e]))
    return st.tuples(unit_quaternions(), error).map(lambda t: (t[0] * t[1], t[1]))


def rotations() -> st.SearchStrategy[np.ndarray]:
    """3×3 rotations from unit quaternions (Eq. 3.97 written out here), near 0 and π included."""

    def matrix(q):
        w, x, y, z = q
        return np.array([
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ])

    return unit_quaternions().map(matrix)


ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")


def euler_near_lock() -> st.SearchStrategy[tuple[str, str, np.ndarray]]:
    """``(order, frame, angles)`` with the middle angle at or near gimbal lock (±π/2 or 0, π)."""

    def lock_angles(order):
        locks = (math.pi / 2, -math.pi / 2) if order[0] != order[2] else (0.0, math.pi)
        offset = st.one_of(st.just(0.0), st.integers(4, 300).map(lambda k: 10.0**-k), st.floats(-1e-6, 1e-6))
        beta = st.tuples(st.sampled_from(locks), offset).map(lambda t: t[0] + t[1])
        return st.tuples(st.just(order), st.sampled_from(["current", "fixed"]),
                         st.tuples(finite(math.pi), beta, finite(math.pi)).map(np.array))

    return st.sampled_from(ORDERS).flatmap(lock_angles)


# -- shapes and types that are wrong -----------------------------------------------------------------


def wrong_shapes(shape: tuple, accepts=None) -> st.SearchStrategy[np.ndarray]:
    """Arrays of a shape that ``accepts(shape)`` refuses (default: neither ``shape`` nor ``(N, *shape)``)."""
    shape = tuple(shape)
    accepts = accepts or (lambda s: s == shape or s[1:] == shape)
    candidates = [(), (0,), (1,), (2,), (5,), (2, 2), (3, 4), (4, 3), (2, 2, 2, 2), (1, 1, *shape)]
    wrong = [s for s in candidates if not accepts(s)]
    return st.sampled_from(wrong).map(lambda s: np.full(s, 0.5)) if wrong else st.nothing()


def with_bad_entry(value) -> st.SearchStrategy[np.ndarray]:
    """``value`` with one entry replaced by NaN or ±inf."""
    array = np.array(value, dtype=float)
    return st.tuples(st.integers(0, max(array.size - 1, 0)), st.sampled_from(NON_FINITE)).map(
        lambda t: _replaced(array, *t)
    )


def _replaced(array: np.ndarray, index: int, entry: float) -> np.ndarray:
    out = array.copy()
    out.flat[index] = entry
    return out


def bad_arrays(value, accepts=None) -> st.SearchStrategy:
    """Wrong versions of the array ``value``: a non-finite entry, a wrong shape (see ``wrong_shapes``), a wrong type."""
    shape = np.shape(value)
    return st.one_of(
        with_bad_entry(value) if np.size(value) else st.nothing(),
        wrong_shapes(shape, accepts),
        st.sampled_from(["abc", object(), {"a": 1}, [[1.0, 2.0], [3.0]], True]),
        st.just(np.asarray(value, dtype=complex) + 1j),
        st.just(np.full(shape, "x")),
    )


def non_rotations() -> st.SearchStrategy[np.ndarray]:
    """3×3 matrices that are not rotations: reflections, scalings, shears, and rotations off by > 1e-5."""
    return st.one_of(
        rotations().map(lambda R: R @ np.diag([1.0, 1.0, -1.0])),
        st.tuples(rotations(), st.floats(1e-5, 10.0)).map(lambda t: t[0] * (1.0 + t[1])),
        st.tuples(rotations(), st.floats(1e-5, 1.0), st.integers(0, 8)).map(
            lambda t: _replaced(t[0], t[2], t[0].flat[t[2]] + t[1])
        ),
        st.just(np.zeros((3, 3))),
    )


def non_transforms() -> st.SearchStrategy[np.ndarray]:
    """4×4 matrices that are not homogeneous transforms: a bad last row or a rotation part that is not one."""

    def transform(R, row=(0.0, 0.0, 0.0, 1.0)):
        H = np.eye(4)
        H[:3, :3], H[3] = R, row
        return H

    bad_row = st.lists(finite(2.0), min_size=4, max_size=4).filter(
        lambda r: max(abs(a - b) for a, b in zip(r, (0, 0, 0, 1), strict=True)) > 1e-5
    )
    return st.one_of(st.tuples(rotations(), bad_row).map(lambda t: transform(*t)), non_rotations().map(transform))


# -- DH tables ---------------------------------------------------------------------------------------


@st.composite
def dh_links(draw, joint=None):
    """Keyword arguments of a valid ``DHLink``: lengths in ±2 m, angles near singular values included."""
    kind = draw(st.sampled_from(["revolute", "prismatic", "fixed"])) if joint is None else joint
    link = {"a": draw(finite(2.0)), "alpha": draw(angles()), "d": draw(finite(2.0)), "theta": draw(angles()),
            "joint": kind}
    if kind != "fixed":
        link["offset"] = draw(finite(1.0))
        if draw(st.booleans()):
            lower = draw(finite(3.0))
            link["lower"], link["upper"] = lower, lower + draw(st.floats(0.0, 3.0))
    return link


def dh_tables() -> st.SearchStrategy[dict]:
    """Keyword arguments of a valid ``DHTable`` (1–7 links, at least one movable): ``links`` as kwargs dicts."""
    links = st.lists(dh_links(), min_size=1, max_size=7).filter(lambda ls: any(l["joint"] != "fixed" for l in ls))
    return st.fixed_dictionaries({"links": links, "convention": st.sampled_from(["standard", "modified"])})


# -- mutated URDFs -----------------------------------------------------------------------------------


@lru_cache(maxsize=1)
def urdf_sources() -> dict[str, ET.Element]:
    """Parsed source URDFs: the shipped ``urdf/*.urdf`` and ``ROBOT_DATA`` from example-robot-data."""
    from kinematics.robot.example_robot_data import urdf_path

    paths = sorted((ROOT / "urdf").glob("*.urdf")) + [urdf_path(name) for name in ROBOT_DATA]
    return {path.stem: ET.fromstring(path.read_bytes()) for path in paths}


NUMERIC = {"xyz", "rpy", "lower", "upper", "effort", "velocity", "value", "radius", "length", "size", "scale",
           "ixx", "ixy", "ixz", "iyy", "iyz", "izz", "multiplier", "offset", "damping", "friction"}
REPLACEMENTS = ("nan", "NaN", "inf", "-inf", "1e999", "1e300", "-1e300", "1e-320", "-1", "-1e9", "0", "abc", "",
                "1 2", "0 0 0", "0 0 0 0", "0x10", "1,2,3", " 1  2  3 ")
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical", "helical",
               "", "REVOLUTE")


def _mutate(root: ET.Element, draw) -> str:
    """Apply one random mutation to ``root`` in place; return its description."""
    elements = list(root.iter())
    kind = draw(st.sampled_from(
        ["delete", "duplicate", "rename", "number", "swap", "joint_type", "drop_attribute", "retarget", "axis", "limit"]
    ))
    if kind in ("delete", "duplicate"):
        parent = draw(st.sampled_from([e for e in elements if len(e)] or [root]))
        if not len(parent):
            return "nothing"
        child = draw(st.sampled_from(list(parent)))
        if kind == "delete":
            parent.remove(child)
        else:
            parent.insert(draw(st.integers(0, len(parent))), copy.deepcopy(child))
        return f"{kind} <{child.tag}>"
    if kind == "rename":
        named = [e for e in elements if "name" in e.attrib] or [root]
        element = draw(st.sampled_from(named))
        names = ["", "world", "universe", "x" * 300, "a b", "<>&", "é", "base_link", "dup"]
        element.set("name", draw(st.sampled_from(names)))
        return f"rename <{element.tag}>"
    if kind == "number":
        numeric = [(e, a) for e in elements for a in e.attrib if a in NUMERIC] or [(root, "name")]
        element, attribute = draw(st.sampled_from(numeric))
        element.set(attribute, draw(st.sampled_from(REPLACEMENTS)))
        return f"number <{element.tag} {attribute}>"
    joints = root.findall("joint")
    if not joints:
        return "no joints"
    joint = draw(st.sampled_from(joints))
    if kind == "swap":
        parent, child = joint.find("parent"), joint.find("child")
        if parent is not None and child is not None:
            a, b = parent.get("link"), child.get("link")
            parent.set("link", b or ""), child.set("link", a or "")
    elif kind == "joint_type":
        joint.set("type", draw(st.sampled_from(JOINT_TYPES)))
    elif kind == "drop_attribute" and joint.attrib:
        del joint.attrib[draw(st.sampled_from(sorted(joint.attrib)))]
    elif kind == "retarget":
        links = [l.get("name", "") for l in root.findall("link")] + ["ghost"]
        end = joint.find(draw(st.sampled_from(["parent", "child"])))
        if end is not None:
            end.set("link", draw(st.sampled_from(links)))
    elif kind == "axis":
        axis = joint.find("axis") if joint.find("axis") is not None else ET.SubElement(joint, "axis")
        axes = ["0 0 0", "1e-13 0 0", "1e-300 0 0", "1 1 1", "0 0 -1", "1e8 0 0", "nan 0 1"]
        axis.set("xyz", draw(st.sampled_from(axes)))
    elif kind == "limit":
        limit = joint.find("limit")
        if limit is not None:
            lower = draw(st.floats(-10, 10))
            limit.set("lower", repr(lower)), limit.set("upper", repr(lower + draw(st.floats(-1, 10))))
    return f"{kind} joint {joint.get('name')!r}"


@st.composite
def mutated_urdfs(draw):
    """``(source name, mutation descriptions, URDF text)`` with 1–3 random mutations of a real URDF."""
    name = draw(st.sampled_from(sorted(urdf_sources())))
    root = copy.deepcopy(urdf_sources()[name])
    mutations = [_mutate(root, draw) for _ in range(draw(st.integers(1, 3)))]
    return name, mutations, ET.tostring(root, encoding="unicode")


# -- command-line arguments ----------------------------------------------------------------------


def cli_numbers() -> st.SearchStrategy[str]:
    return st.one_of(
        finite(4.0).map(repr),
        st.sampled_from(["-1e-05", "1e999", "-inf", "nan", "NaN", "abc", "", "--", "1,2", "0x1p3", "١", "½", " 1"]),
    )


def cli_robots() -> st.SearchStrategy[str]:
    """ROBOT arguments: names, shipped files, description files, hostile files and nonsense."""
    hostile = ROOT / "tests" / "data" / "hostile"
    return st.sampled_from([
        "ur5", str(ROOT / "urdf" / "planar_2r.urdf"), str(ROOT / "robots" / "planar_2r.toml"),
        str(hostile / "cycle.urdf"), str(hostile / "external_entity.urdf"), str(hostile / "non_utf8.urdf"),
        "no_such_robot", "/nonexistent/robot.urdf", "", "<robot name='x'>", "-q", "x" * 5000, str(ROOT),
    ])


@st.composite
def cli_arguments(draw):
    """argv lists for the ``kinematics`` command (never ``view`` or ``demo``, which start a viewer)."""
    command = draw(st.sampled_from(["info", "fk", "jacobian", "ik", "check", "urdf", "help", "", "--help"]))
    argv = [command] if command else []
    if command in ("info", "fk", "jacobian", "ik", "check"):
        argv.append(draw(cli_robots()))
    if command == "urdf":
        sources = [str(ROOT / "robots" / "planar_2r.toml"), str(ROOT / "urdf" / "ur5_dh.urdf"), "missing.toml", ""]
        argv.append(draw(st.sampled_from(sources)))
    options = {
        "fk": ["--q", "--frame", "--json"], "jacobian": ["--q", "--frame", "--reference", "--json"],
        "ik": ["--position", "--rpy", "--quat", "--frame", "--q0", "--json"],
        "check": ["--samples", "--seed", "--frame"],
    }.get(command, [])
    for option in draw(st.lists(st.sampled_from([*options, "--bogus"]), max_size=3, unique=True)) if options else []:
        argv.append(option)
        if option in ("--q", "--position", "--rpy", "--quat", "--q0"):
            argv += draw(st.lists(cli_numbers(), min_size=0, max_size=8))
        elif option == "--frame":
            argv.append(draw(st.sampled_from(["tool0", "no_such_frame", "", "frame_2"])))
        elif option == "--reference":
            argv.append(draw(st.sampled_from(["world", "local", "global", ""])))
        elif option in ("--samples", "--seed"):
            argv.append(draw(st.sampled_from(["1", "3", "0", "-1", "abc", "1e3", "2.5", ""])))
    return argv
