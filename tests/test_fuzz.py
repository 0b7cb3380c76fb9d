"""Fuzz and property suite (issue 7): random bad input is refused with a ``KinematicsError`` that names
the argument; random valid input, dense near the singularities, gives finite results; mutated URDFs
either load and compute, or raise ``URDFError``; the command line always ends with status 0, 1 or 2.

CI runs a small, derandomised slice. The ``fuzz`` profile runs the same properties on over 10,000
generated cases::

    KINEMATICS_FUZZ=1 /work/venv/bin/python -m pytest -q -p no:cacheprovider tests/test_fuzz.py

and prints the number of cases per category at the end. Every case runs under a time limit, so a
hang fails the test; any exception outside the package's own types fails it too.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import math
import os
import re
import resource
import sys
import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).parent))
import strategies as S
from timing import time_limit

import kinematics as kin
from kinematics import closed_form, mobile
from kinematics.velocity import is_singular, manipulability, task_rows

FUZZ = os.environ.get("KINEMATICS_FUZZ", "") not in ("", "0")
_COMMON = {"deadline": None, "suppress_health_check": list(HealthCheck), "print_blob": True}
settings.register_profile("kinematics-ci", derandomize=True, database=None, **_COMMON)
settings.register_profile("fuzz", **_COMMON)
if FUZZ:
    settings.load_profile("fuzz")
PROFILE = settings.get_profile("fuzz" if FUZZ else "kinematics-ci")
CASE_SECONDS = 10.0
"""Wall-clock limit of one generated case: a case that takes longer counts as a hang."""
CASES: Counter = Counter()
"""Generated cases run, per category of the issue's table."""
PROBLEMS: dict[str, Counter] = {}
"""Per category: "crashes" (a process the case ran died of a signal), "hangs" (a case beyond CASE_SECONDS) and
"foreign" (an exception outside the package's own types and the test's assertions)."""
PEAKS: dict[str, float] = {}
"""Per category, the largest growth of this process's peak resident memory during one case [MiB]."""


def examples(ci: int, fuzz: int):
    """Hypothesis settings: ``ci`` examples in CI, ``fuzz`` under the fuzz profile."""
    return settings(PROFILE, max_examples=fuzz if FUZZ else ci)


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


@contextlib.contextmanager
def case(category: str):
    """Count one case of ``category``, fail it if it runs longer than CASE_SECONDS, and file what went wrong."""
    CASES[category] += 1
    problems = PROBLEMS.setdefault(category, Counter())
    before = _peak_mb()
    try:
        with time_limit(CASE_SECONDS, f"{category} case"):
            yield
    except TimeoutError:
        problems["hangs"] += 1
        raise
    except BaseException as error:
        if not isinstance(error, (AssertionError, kin.KinematicsError, pytest.fail.Exception, pytest.skip.Exception,
                                  KeyboardInterrupt)) and not type(error).__module__.startswith("hypothesis"):
            problems["foreign"] += 1
        raise
    finally:
        PEAKS[category] = max(PEAKS.get(category, 0.0), _peak_mb() - before)


def crashed(category: str, status: int | None) -> bool:
    """File a process of ``category`` that died of a signal (negative status); True if it did."""
    if status is not None and status < 0:
        PROBLEMS.setdefault(category, Counter())["crashes"] += 1
        return True
    return False


@atexit.register
def _report():
    if FUZZ and CASES:
        head = f"{'category':<24}{'cases':>8}{'crashes':>9}{'hangs':>7}{'foreign':>9}{'peak +MiB':>11}"
        lines = [head] + [
            f"{c:<24}{n:>8}{PROBLEMS.get(c, Counter())['crashes']:>9}{PROBLEMS.get(c, Counter())['hangs']:>7}"
            f"{PROBLEMS.get(c, Counter())['foreign']:>9}{PEAKS.get(c, 0.0):>11.1f}" for c, n in sorted(CASES.items())
        ]
        total = sum((PROBLEMS.get(c, Counter()) for c in CASES), Counter())
        lines.append(f"{'total':<24}{sum(CASES.values()):>8}{total['crashes']:>9}{total['hangs']:>7}"
                     f"{total['foreign']:>9}")
        worst = max(PEAKS, key=PEAKS.__getitem__) if PEAKS else "-"
        children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
        memory = (f"peak resident memory: this process {_peak_mb():.0f} MiB (the worst case, in {worst}, grew it by "
                  f"{PEAKS.get(worst, 0.0):.1f} MiB); the largest child process {children:.0f} MiB")
        sys.__stdout__.write("\ngenerated cases\n" + "\n".join(lines) + f"\n{memory}\n")


def assert_rejected(call, *names: str):
    """``call()`` raises a KinematicsError whose message names one of ``names`` as a word."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(kin.KinematicsError) as error:
            call()
    message = str(error.value)
    assert any(re.search(rf"(?<![\w.]){re.escape(n)}(?![\w])", message) for n in names), (
        f"message does not name {' or '.join(names)}: {message}"
    )
    return message


def assert_finite(*arrays):
    for array in arrays:
        assert np.isfinite(np.asarray(array, dtype=float)).all(), array


ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def robots():
    """A planar 2R arm (shipped URDF), a one-joint arm, the UR5 and a mobile manipulator (planar base)."""
    one_joint = (
        '<robot name="one"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
        '<child link="b"/><origin xyz="0.3 0.1 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
        "</joint></robot>"
    )
    return {
        "planar_2r": kin.load(str(ROOT / "urdf" / "planar_2r.urdf")),
        "one_joint": kin.load(one_joint),
        "ur5": kin.load("ur5"),
        "mobile": kin.load(str(ROOT / "robots" / "diff_drive_manipulator.toml")),
    }


# -- mutated URDFs ------------------------------------------------------------------------------------


@examples(30, 4000)
@given(mutated=S.mutated_urdfs(), seed=st.integers(0, 2**32 - 1), reference=st.sampled_from(["world", "local"]),
       method=st.sampled_from(["dls", "pinv", "transpose"]))
def test_a_mutated_urdf_loads_and_computes_finite_results_or_raises_urdf_error(mutated, seed, reference, method):
    """Loading succeeds — and then FK, batch FK, the Jacobian and a short IK solve give finite results of the
    right shapes — or raises URDFError; nothing else."""
    name, mutations, text = mutated
    with case("mutated URDFs"):
        try:
            robot = kin.Robot.from_urdf(text)
        except kin.URDFError:
            return
        rng = np.random.default_rng(seed)
        q = robot.random_q(rng)
        assert q.shape == (robot.dof,) and np.all(q >= robot.lower) and np.all(q <= robot.upper)
        for frame in (None, robot.frame_names[rng.integers(len(robot.frame_names))]):
            H, J = robot.fk(q, frame), robot.jacobian(q, frame, reference)
            assert H.shape == (4, 4) and J.shape == (6, robot.dof), (name, mutations, H.shape, J.shape)
            assert_finite(H, J)
            assert kin.is_rotation_matrix(H[:3, :3], tol=1e-9)
            np.testing.assert_allclose(robot.fk_batch(np.stack([q, q]), frame), [H, H], atol=1e-9)
            np.testing.assert_allclose(robot.jacobian_batch(np.stack([q, q]), frame, reference), [J, J], atol=1e-9)
        result = robot.ik(H, frame, q0=robot.random_q(rng), method=method, max_iter=20, restarts=0)
        assert result.q.shape == (robot.dof,)
        assert_finite(result.q, result.position_error, result.orientation_error)


# -- rotations and quaternions ------------------------------------------------------------------------


def _elementary(axis: str, angle: float) -> np.ndarray:
    """R_x, R_y, R_z written out (Eqs. 3.55–3.57), independent of the package."""
    c, s = math.cos(angle), math.sin(angle)
    return {"X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]


@examples(30, 1500)
@given(lock=S.euler_near_lock())
def test_euler_angles_near_gimbal_lock_are_finite_and_reproduce_the_rotation(lock):
    order, frame, angles = lock
    with case("rotations/quaternions"):
        Ra, Rb, Rc = (_elementary(axis, a) for axis, a in zip(order, angles, strict=True))
        R = Ra @ Rb @ Rc if frame == "current" else Rc @ Rb @ Ra  # Eqs. 3.72 / 3.73
        np.testing.assert_allclose(kin.euler_to_matrix(angles, order, frame), R, atol=1e-12)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            found = kin.matrix_to_euler(R, order, frame)
        assert_finite(found)
        np.testing.assert_allclose(kin.euler_to_matrix(found, order, frame), R, atol=1e-9)
        if any(issubclass(w.category, kin.GimbalLockWarning) for w in caught):
            assert found[2] == 0.0


@examples(30, 1500)
@given(axis=S.unit_vectors(), angle=S.angles())
def test_axis_angle_near_zero_and_pi_is_finite_and_reproduces_the_rotation(axis, angle):
    with case("rotations/quaternions"):
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        R = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K  # Rodrigues, Eq. 3.86
        np.testing.assert_allclose(kin.axis_angle_to_matrix(axis, angle), R, atol=1e-12)
        k, theta = kin.matrix_to_axis_angle(R)
        assert_finite(k, theta)
        assert 0.0 <= theta <= math.pi and abs(np.linalg.norm(k) - 1.0) < 1e-12
        np.testing.assert_allclose(kin.axis_angle_to_matrix(k, theta), R, atol=1e-9)
        np.testing.assert_allclose(kin.rotvec_to_matrix(kin.matrix_to_rotvec(R)), R, atol=1e-9)
        q = kin.matrix_to_quat(R)
        assert abs(np.linalg.norm(q) - 1.0) < 1e-12 and q[0] >= 0.0
        np.testing.assert_allclose(kin.quat_to_matrix(q), R, atol=1e-9)


@examples(20, 1000)
@given(scaled=S.scaled_quaternions(0.0, 9e-7), p=S.vectors())
def test_quaternions_within_1e_6_of_unit_norm_are_normalised(scaled, p):
    q, scale = scaled
    with case("rotations/quaternions"):
        unit = q / scale
        R = kin.quat_to_matrix(q)
        np.testing.assert_allclose(R, kin.quat_to_matrix(unit), atol=1e-12)
        assert kin.is_rotation_matrix(R, tol=1e-12)
        # Q·(0, p)·Q* of Eq. 3.102 multiplied out by the Hamilton product of Eq. 3.98
        rotated = kin.quat_multiply(kin.quat_multiply(unit, np.concatenate([[0.0], p])), kin.quat_conjugate(unit))
        np.testing.assert_allclose(kin.quat_rotate(q, p), rotated[1:], atol=1e-9 * (1 + np.linalg.norm(p)))


@examples(20, 1000)
@given(scaled=S.scaled_quaternions(2e-6, 0.9), function=st.sampled_from(
    ["quat_to_matrix", "quat_canonical", "quat_to_axis_angle", "quat_rotate", "quat_slerp"]))
def test_quaternions_off_unit_norm_are_rejected(scaled, function):
    q, _ = scaled
    with case("rotations/quaternions"):
        call = {
            "quat_rotate": lambda: kin.quat_rotate(q, [1.0, 2.0, 3.0]),
            "quat_slerp": lambda: kin.quat_slerp([1.0, 0.0, 0.0, 0.0], q, 0.5),
        }.get(function, lambda: getattr(kin, function)(q))
        message = assert_rejected(call, "q", "q1")
        assert "unit quaternion" in message


@examples(20, 1000)
@given(q0=S.unit_quaternions(), q1=S.unit_quaternions(), t=st.floats(0.0, 1.0), near=st.booleans())
def test_slerp_is_a_finite_unit_quaternion_also_between_equal_and_opposite_ends(q0, q1, t, near):
    with case("rotations/quaternions"):
        if near:  # q1 a hair from ±q0
            q1 = q0 * np.sign(q1[0] or 1.0) + 1e-9 * q1
            q1 /= np.linalg.norm(q1)
        q = kin.quat_slerp(q0, q1, t)
        assert_finite(q)
        assert abs(np.linalg.norm(q) - 1.0) < 1e-12 and q[0] >= 0.0


@examples(20, 1000)
@given(R=S.rotations(), p=S.vectors(limit=1e3), points=st.lists(S.vectors(), min_size=1, max_size=4))
def test_transforms_invert_and_move_points_as_eq_3_135_says(R, p, points):
    with case("rotations/quaternions"):
        H = kin.make_transform(R, p)
        np.testing.assert_allclose(kin.invert_transform(H) @ H, np.eye(4), atol=1e-9)
        P = np.array(points)
        np.testing.assert_allclose(kin.transform_points(H, P), P @ R.T + p, atol=1e-9)


# -- DH tables ------------------------------------------------------------------------------------------


@examples(15, 600)
@given(table=S.dh_tables(), seed=st.integers(0, 2**32 - 1))
def test_a_random_dh_table_gives_the_same_pose_through_pinocchio(table, seed):
    with case("DH tables"):
        dh = kin.DHTable([kin.DHLink(**link) for link in table["links"]], convention=table["convention"])
        robot = kin.Robot.from_dh(dh)
        q = np.random.default_rng(seed).uniform(-math.pi, math.pi, dh.dof)
        np.testing.assert_allclose(robot.fk(q), dh.fk(q), atol=1e-9)  # Eq. 3.159 by numpy vs Pinocchio
        J = robot.jacobian(q)
        assert J.shape == (6, dh.dof)
        np.testing.assert_allclose(J, closed_form.dh_geometric_jacobian(dh, q), atol=1e-9)  # Eqs. 3.213–3.217


@examples(10, 400)
@given(table=S.dh_tables(), data=st.data())
def test_dh_table_fk_names_a_bad_q(table, data):
    dh = kin.DHTable([kin.DHLink(**link) for link in table["links"]], convention=table["convention"])
    bad = data.draw(S.bad_arrays(np.zeros(dh.dof)))
    with case("DH tables"):
        assert_rejected(lambda: dh.fk(bad), "q")


DH_FIELDS = ("a", "alpha", "d", "theta", "offset", "lower", "upper")


@examples(20, 800)
@given(link=S.dh_links(joint="revolute"), field=st.sampled_from(DH_FIELDS), bad=S.bad_numbers(), none=st.booleans())
def test_a_dh_link_with_a_bad_number_names_the_field(link, field, bad, none):
    if none and field not in ("lower", "upper"):  # None is "no limit" for lower and upper, nothing for the others
        bad = None
    with case("DH tables"):
        assert_rejected(lambda: kin.DHLink(**{**link, field: bad}), field)


@examples(10, 400)
@given(link=S.dh_links(joint="prismatic"), gap=st.floats(1e-9, 10.0),
       joint=st.sampled_from(["rotary", "", "Revolute", None, 1]))
def test_inverted_limits_and_unknown_joint_types_are_rejected(link, gap, joint):
    with case("DH tables"):
        message = assert_rejected(lambda: kin.DHLink(**{**link, "lower": 1.0, "upper": 1.0 - gap}), "lower")
        assert "upper" in message
        message = assert_rejected(lambda: kin.DHLink(**{**link, "joint": joint}), "joint")
        assert "revolute, prismatic, fixed" in message


@examples(10, 400)
@given(bad=st.one_of(S.non_transforms(), S.bad_arrays(np.eye(4))), which=st.sampled_from(["base", "tool"]),
       convention=st.sampled_from(["craig", "Standard", "", None]))
def test_dh_tables_reject_bad_base_tool_and_convention(bad, which, convention):
    links = [kin.DHLink(0.5, 0.0, 0.0, 0.0)]
    with case("DH tables"):
        assert_rejected(lambda: kin.DHTable(links, **{which: bad}), which, f"rotation part of {which}")
        message = assert_rejected(lambda: kin.DHTable(links, convention=convention), "convention")
        assert "standard, modified" in message
        assert_rejected(lambda: kin.dh_transform(0.1, 0.2, 0.3, 0.4, convention=convention), "convention")


# -- every public function: bad input names the argument -------------------------------------------------

R0 = kin.rot_z(0.3) @ kin.rot_x(-0.2)
Q0 = kin.matrix_to_quat(R0)
H0 = kin.make_transform(R0, [0.1, 0.2, 0.3])
J0 = np.arange(12.0).reshape(2, 6) / 7.0 + np.eye(2, 6)
UR_TARGET = closed_form.ur_fk([0.1, -1.0, 1.2, 0.3, 0.4, 0.5])
BAD_CHOICES = st.sampled_from(["", "nope", "XYZW", "xyz", "Current", None, 3, ["ZYX"]])


def _positive():
    return st.one_of(st.sampled_from([0.0, -1.0, -1e-300, -math.inf]), S.bad_numbers())


def _nonnegative():
    return st.one_of(st.sampled_from([-1.0, -1e-300, -math.inf]), S.bad_numbers())


def _rotation(value=R0):
    return st.one_of(S.non_rotations(), S.bad_arrays(value))


def _unit_quaternion():
    return st.one_of(S.scaled_quaternions(1e-5, 0.9).map(lambda t: t[0]), st.just(np.zeros(4)), S.bad_arrays(Q0))


def _transform():
    return st.one_of(S.non_transforms(), S.bad_arrays(H0))


def _matrix(value=J0, batch=True):
    """Bad Jacobians: any non-empty (m, n) (or (N, m, n) with ``batch``) array is one: only entries, dimensions,
    types are wrong."""
    dims = (2, 3) if batch else (2,)
    return st.one_of(S.bad_arrays(value, accepts=lambda s: len(s) in dims and 0 not in s), st.just(np.ones((2, 0))))


# function -> (call with keyword arguments, valid keyword arguments, {argument: strategy of bad values})
FUNCTIONS = {
    "rot_x": (kin.rot_x, {"theta": 0.3}, {"theta": S.bad_arrays(0.3)}),
    "rot_y": (kin.rot_y, {"theta": [0.3, 0.4]}, {"theta": S.bad_arrays([0.3, 0.4], accepts=lambda s: len(s) <= 1)}),
    "rot_z": (kin.rot_z, {"theta": 0.3}, {"theta": S.bad_arrays(0.3)}),
    "rot_2d": (kin.rot_2d, {"theta": 0.3}, {"theta": S.bad_arrays(0.3)}),
    "is_rotation_matrix": (kin.is_rotation_matrix, {"R": R0, "tol": 1e-9}, {"R": S.bad_arrays(R0), "tol": _positive()}),
    "skew": (kin.skew, {"v": [1.0, 2.0, 3.0]}, {"v": S.bad_arrays([1.0, 2.0, 3.0])}),
    "euler_to_matrix": (kin.euler_to_matrix, {"angles": [0.1, 0.2, 0.3], "order": "ZYX", "frame": "current"},
                        {"angles": S.bad_arrays([0.1, 0.2, 0.3]), "order": BAD_CHOICES, "frame": BAD_CHOICES}),
    "matrix_to_euler": (kin.matrix_to_euler, {"R": R0, "order": "XYZ", "frame": "fixed", "lock_tol": 1e-10},
                        {"R": _rotation(), "order": BAD_CHOICES, "frame": BAD_CHOICES, "lock_tol": _positive()}),
    "axis_angle_to_matrix": (kin.axis_angle_to_matrix, {"axis": [0.0, 0.6, 0.8], "angle": 0.5},
                             {"axis": st.one_of(S.bad_arrays([0.0, 0.6, 0.8]), st.just([0.0, 0.0, 0.0])),
                              "angle": S.bad_arrays(0.5)}),
    "matrix_to_axis_angle": (kin.matrix_to_axis_angle, {"R": R0}, {"R": _rotation()}),
    "rotvec_to_matrix": (kin.rotvec_to_matrix, {"rotvec": [0.1, 0.2, 0.3]}, {"rotvec": S.bad_arrays([0.1, 0.2, 0.3])}),
    "matrix_to_rotvec": (kin.matrix_to_rotvec, {"R": R0}, {"R": _rotation()}),
    "quat_multiply": (kin.quat_multiply, {"q": Q0, "n": [1.0, 2.0, 3.0, 4.0]},
                      {"q": S.bad_arrays(Q0), "n": S.bad_arrays(Q0)}),
    "quat_conjugate": (kin.quat_conjugate, {"q": [1.0, 2.0, 3.0, 4.0]}, {"q": S.bad_arrays(Q0)}),
    "quat_inverse": (kin.quat_inverse, {"q": [1.0, 2.0, 3.0, 4.0]},
                     {"q": st.one_of(S.bad_arrays(Q0), st.just(np.zeros(4)))}),
    "quat_canonical": (kin.quat_canonical, {"q": -Q0}, {"q": _unit_quaternion()}),
    "quat_rotate": (kin.quat_rotate, {"q": Q0, "p": [1.0, 2.0, 3.0]},
                    {"q": _unit_quaternion(), "p": S.bad_arrays([1.0, 2.0, 3.0])}),
    "quat_to_matrix": (kin.quat_to_matrix, {"q": Q0}, {"q": _unit_quaternion()}),
    "matrix_to_quat": (kin.matrix_to_quat, {"R": R0}, {"R": _rotation()}),
    "axis_angle_to_quat": (kin.axis_angle_to_quat, {"axis": [0.0, 0.6, 0.8], "angle": 0.5},
                           {"axis": st.one_of(S.bad_arrays([0.0, 0.6, 0.8]), st.just([0.0, 0.0, 0.0])),
                            "angle": S.bad_arrays(0.5)}),
    "quat_to_axis_angle": (kin.quat_to_axis_angle, {"q": Q0}, {"q": _unit_quaternion()}),
    "quat_slerp": (kin.quat_slerp, {"q0": Q0, "q1": [1.0, 0.0, 0.0, 0.0], "t": 0.5},
                   {"q0": _unit_quaternion(), "q1": _unit_quaternion(),
                    "t": st.one_of(S.bad_arrays(0.5), st.sampled_from([-1e-9, 1.0 + 1e-9, 2.0, [0.5, 1.5]]))}),
    "make_transform": (kin.make_transform, {"R": R0, "p": [1.0, 2.0, 3.0]},
                       {"R": _rotation(), "p": S.bad_arrays([1.0, 2.0, 3.0])}),
    "invert_transform": (kin.invert_transform, {"H": H0}, {"H": _transform()}),
    "compose": (kin.compose, {"H": H0, "motion": H0, "frame": "fixed"},
                {"H": _transform(), "motion": _transform(), "frame": BAD_CHOICES}),
    "transform_points": (kin.transform_points, {"H": H0, "points": [1.0, 2.0, 3.0]},
                         {"H": _transform(), "points": S.bad_arrays([1.0, 2.0, 3.0])}),
    "transform_directions": (kin.transform_directions, {"H": H0, "directions": [1.0, 2.0, 3.0]},
                             {"H": _transform(), "directions": S.bad_arrays([1.0, 2.0, 3.0])}),
    "dh_transform": (kin.dh_transform, {"a": 0.1, "alpha": 0.2, "d": 0.3, "theta": 0.4, "convention": "standard"},
                     {"a": S.bad_arrays(0.1), "alpha": S.bad_arrays(0.2), "d": S.bad_arrays(0.3),
                      "theta": S.bad_arrays(0.4), "convention": BAD_CHOICES}),
    "point_velocity": (kin.point_velocity,
                       {"v_B": [1.0, 0, 0], "R_B": R0, "omega_B": [0, 0, 1.0],
                        "p_A_B": [1.0, 2, 3], "v_A_B": [0, 1.0, 0]},
                       {"v_B": S.bad_arrays([1.0, 0, 0]), "R_B": _rotation(), "omega_B": S.bad_arrays([0, 0, 1.0]),
                        "p_A_B": S.bad_arrays([1.0, 2, 3]), "v_A_B": S.bad_arrays([0, 1.0, 0])}),
    "inverse_velocity": (kin.inverse_velocity, {"J": J0, "xdot": [1.0, 2.0], "method": "dls", "damping": 0.1},
                         {"J": _matrix(), "xdot": S.bad_arrays([1.0, 2.0]), "method": BAD_CHOICES,
                          "damping": _positive()}),
    "null_space": (kin.null_space, {"J": J0, "tol": 1e-10}, {"J": _matrix(batch=False), "tol": _nonnegative()}),
    "manipulability": (manipulability, {"J": J0}, {"J": _matrix()}),
    "is_singular": (is_singular, {"J": J0, "tol": 1e-6}, {"J": _matrix(), "tol": _nonnegative()}),
    "task_rows": (task_rows, {"J": np.ones((6, 2)), "rows": (0, 1)},
                  {"rows": st.sampled_from([(), (0, 0), (6,), (-1,), (0.5,), ("a",), 3, "01", (True,)])}),
    "planar_2r_fk": (closed_form.planar_2r_fk, {"l1": 1.0, "l2": 0.5, "theta1": 0.1, "theta2": 0.2},
                     {"l1": _positive(), "l2": _positive(), "theta1": S.bad_arrays(0.1), "theta2": S.bad_arrays(0.2)}),
    "planar_2r_jacobian": (closed_form.planar_2r_jacobian, {"l1": 1.0, "l2": 0.5, "theta1": 0.1, "theta2": 0.2},
                           {"l1": _positive(), "l2": _positive(),
                            "theta1": S.bad_arrays(0.1), "theta2": S.bad_arrays(0.2)}),
    "planar_2r_ik": (closed_form.planar_2r_ik, {"l1": 1.0, "l2": 0.5, "x": 1.2, "y": 0.3, "tol": 1e-9},
                     {"l1": _positive(), "l2": _positive(),
                      "x": S.bad_numbers(), "y": S.bad_numbers(), "tol": _nonnegative()}),
    "planar_2r_ik_geometric": (closed_form.planar_2r_ik_geometric,
                               {"l1": 1.0, "l2": 0.5, "x": 1.2, "y": 0.3, "tol": 1e-9},
                               {"l1": _positive(), "l2": _positive(),
                                "x": S.bad_numbers(), "y": S.bad_numbers(), "tol": _nonnegative()}),
    "planar_2r_singular": (closed_form.planar_2r_singular, {"theta2": 0.1, "tol": 1e-9},
                           {"theta2": S.bad_arrays(0.1), "tol": _nonnegative()}),
    "planar_3r_ik": (closed_form.planar_3r_ik,
                     {"l1": 1.0, "l2": 0.8, "l3": 0.2, "x": 1.2, "y": 0.3, "phi": 0.1, "tol": 1e-9},
                     {"l1": _positive(), "l2": _positive(), "l3": _positive(), "x": S.bad_numbers(),
                      "y": S.bad_numbers(), "phi": S.bad_numbers(), "tol": _nonnegative()}),
    "geometric_jacobian": (closed_form.geometric_jacobian,
                           {"axes": [[0, 0, 1.0], [0, 0, 1.0]], "origins": [[0, 0, 0.0], [1.0, 0, 0]],
                            "kinds": ["revolute", "prismatic"], "p_end": [2.0, 0, 0]},
                           {"axes": S.bad_arrays([[0, 0, 1.0], [0, 0, 1.0]]),
                            "origins": S.bad_arrays([[0, 0, 0.0], [1.0, 0, 0]]),
                            "kinds": st.sampled_from([["revolute"], ["revolute", "helical"], "rr", [1, 2]]),
                            "p_end": S.bad_arrays([2.0, 0, 0])}),
    "ur_fk": (closed_form.ur_fk, {"q": [0.1] * 6, "arm": "ur5"},
              {"q": S.bad_arrays([0.1] * 6),
               "arm": st.one_of(BAD_CHOICES, S.bad_arrays([0.1] * 6), st.just([0.1, 0, 0.3, 0.1, 0.1, 0.1]))}),
    "ur_ik": (closed_form.ur_ik,
              {"target": UR_TARGET, "arm": "ur5", "lower": [-6.0] * 6, "upper": [6.0] * 6, "tol": 1e-9},
              {"target": _transform(), "arm": BAD_CHOICES,
               "lower": st.one_of(S.bad_arrays([-6.0] * 6).filter(lambda v: not _infinite(v)), st.just([7.0] * 6)),
               "upper": st.one_of(S.bad_arrays([6.0] * 6).filter(lambda v: not _infinite(v)), st.just([-7.0] * 6)),
               "tol": _positive()}),
    "ur_ik_batch": (closed_form.ur_ik_batch, {"targets": UR_TARGET[None], "arm": "ur5", "tol": 1e-9},
                    {"targets": _transform(), "arm": BAD_CHOICES, "tol": _positive()}),
}


def _infinite(value) -> bool:
    """Whether an array holds ±inf (a valid "no limit" for ur_ik's lower and upper) and nothing worse."""
    try:
        array = np.asarray(value)
    except (TypeError, ValueError):
        return False
    if array.dtype.kind not in "iuf":
        return False
    return bool(np.isinf(array).any() and not np.isnan(array).any() and array.shape == (6,))


_VELOCITY = {n for n in FUNCTIONS
             if n.startswith(("planar", "ur_", "geometric", "inverse", "null", "manip", "is_sing", "task", "point"))}
_ALIASES = {  # a bad shape of one argument may be reported as a mismatch with another
    ("compose", "motion"): ("rotation part of motion",), ("compose", "H"): ("rotation part of H",),
    ("inverse_velocity", "J"): ("xdot",), ("geometric_jacobian", "axes"): ("origins",),
}


@st.composite
def bad_calls(draw, table):
    name = draw(st.sampled_from(sorted(table)))
    function, valid, bad = table[name]
    argument = draw(st.sampled_from(sorted(bad)))
    return name, function, {**valid, argument: draw(bad[argument])}, argument


@examples(200, 2000)
@given(call=bad_calls(FUNCTIONS))
def test_every_public_function_names_the_bad_argument(call):
    name, function, kwargs, argument = call
    category = "velocity/closed forms" if name in _VELOCITY else "rotations/quaternions"
    with case(category):
        assert_rejected(lambda: function(**kwargs), argument, *_ALIASES.get((name, argument), ()))




@examples(15, 600)
@given(J=st.lists(S.finite(1.0), min_size=12, max_size=12).map(lambda v: np.array(v).reshape(2, 6)),
       rank_one=st.booleans(), scale=st.floats(1e-12, 1.0), xdot=S.vectors(2), damping=st.floats(1e-6, 1.0))
def test_damped_least_squares_stays_bounded_at_and_near_singular_jacobians(J, rank_one, scale, xdot, damping):
    with case("velocity/closed forms"):
        if rank_one:  # the second row a hair from a multiple of the first: nearly singular
            J[1] = 2.0 * J[0] + scale * J[1]
        qdot = kin.inverse_velocity(J, xdot, "dls", damping)
        assert_finite(qdot)
        # |Jᵀ(JJᵀ + λ²I)⁻¹| = max σ/(σ² + λ²) <= 1/(2λ): the DLS step is bounded whatever J is
        assert np.linalg.norm(qdot) <= np.linalg.norm(xdot) / (2 * damping) * (1 + 1e-9) + 1e-300


# -- the Robot API ------------------------------------------------------------------------------------------


def _robot_calls(robot):
    q = robot.neutral()
    return {
        "fk": (lambda **k: robot.fk(**k), {"q": q, "frame": None}),
        "jacobian": (lambda **k: robot.jacobian(**k), {"q": q, "frame": None, "reference": "world"}),
        "fk_frames": (lambda **k: robot.fk_frames(**k), {"q": q}),
        "fk_batch": (lambda **k: robot.fk_batch(**k), {"Q": np.stack([q, q]), "frame": None}),
        "jacobian_batch": (lambda **k: robot.jacobian_batch(**k),
                           {"Q": np.stack([q, q]), "frame": None, "reference": "world"}),
        "pinocchio_q": (lambda **k: robot.pinocchio_q(**k), {"q": q}),
        "manipulability": (lambda **k: robot.manipulability(**k), {"q": q, "frame": None, "rows": None}),
        "is_singular": (lambda **k: robot.is_singular(**k), {"q": q, "frame": None, "tol": 1e-6, "rows": None}),
        "random_q": (lambda **k: robot.random_q(**k), {"rng": 0}),
        "difference": (lambda **k: robot.configuration_space().difference(**k), {"q1": q, "q0": q}),
    }


BAD_FRAMES = st.sampled_from(["", "no_such_frame", "TOOL0", 0, 1.5, ["tool0"], {"tool0"}, b"tool0"])


@st.composite
def bad_robot_calls(draw):
    robot_name = draw(st.sampled_from(["planar_2r", "one_joint", "ur5", "mobile"]))
    method = draw(st.sampled_from(["fk", "jacobian", "fk_frames", "fk_batch", "jacobian_batch", "pinocchio_q",
                                   "manipulability", "is_singular", "random_q", "difference"]))
    argument = draw(st.sampled_from({
        "fk": ["q", "frame"], "jacobian": ["q", "frame", "reference"], "fk_frames": ["q"], "fk_batch": ["Q", "frame"],
        "jacobian_batch": ["Q", "frame", "reference"], "pinocchio_q": ["q"], "manipulability": ["q", "frame", "rows"],
        "is_singular": ["q", "frame", "tol", "rows"], "random_q": ["rng"], "difference": ["q1", "q0"],
    }[method]))
    return robot_name, method, argument, draw(st.data())


def _bad_value(robot, method, argument, data):
    q = robot.neutral()
    if argument in ("q", "q1", "q0"):
        return data.draw(S.bad_arrays(q))
    if argument == "Q":
        return data.draw(st.one_of(S.bad_arrays(np.stack([q, q])), st.just(q)))
    if argument == "frame":
        return data.draw(BAD_FRAMES)
    if argument == "reference":
        return data.draw(BAD_CHOICES)
    if argument == "rows":
        return data.draw(st.sampled_from([(), (0, 0), (6,), (-1,), (0.5,), ("a",), 3]))
    if argument == "tol":
        return data.draw(_nonnegative())
    return data.draw(st.sampled_from([-1, "seed", 1.5, object(), [1.5]]))  # rng


@examples(30, 1500)
@given(call=bad_robot_calls())
def test_robot_methods_name_the_bad_argument_and_list_the_valid_choices(robots, call):
    robot_name, method, argument, data = call
    robot = robots[robot_name]
    function, valid = _robot_calls(robot)[method]
    bad = _bad_value(robot, method, argument, data)
    with case("Robot API"):
        message = assert_rejected(lambda: function(**{**valid, argument: bad}), argument)
        if argument == "frame":
            assert robot.ee_frame in message  # the valid frames are listed
        if argument == "reference":
            assert "world, local" in message


@examples(20, 1000)
@given(robot_name=st.sampled_from(["planar_2r", "one_joint", "ur5", "mobile"]), seed=st.integers(0, 2**32 - 1),
       offsets=st.lists(S.near_singular_angles(), min_size=9, max_size=9),
       reference=st.sampled_from(["world", "local"]))
def test_robot_results_near_singular_configurations_are_finite_and_shaped(robots, robot_name, seed, offsets, reference):
    robot = robots[robot_name]
    with case("Robot API"):
        q = robot.random_q(seed)
        q = np.where(np.random.default_rng(seed).random(robot.dof) < 0.5, np.array(offsets[: robot.dof]), q)
        H, J = robot.fk(q), robot.jacobian(q, reference=reference)
        assert H.shape == (4, 4) and J.shape == (6, robot.dof)
        assert robot.fk_batch(q[None]).shape == (1, 4, 4)
        assert_finite(H, J, robot.manipulability(q), robot.fk_batch(q[None]))
        np.testing.assert_allclose(robot.fk_batch(q[None])[0], H, atol=1e-9)
        np.testing.assert_allclose(robot.jacobian_batch(q[None], reference=reference)[0], J, atol=1e-9)


@examples(15, 500)
@given(source=st.one_of(
    st.sampled_from(["", "no_such_robot", "PANDA", "/nonexistent.urdf", "x" * 5000, "a\x00b", "<robot", str(ROOT),
                     "\ufeff<robot name='r'><link name='a'/>", str(ROOT / "robots" / "missing.toml")]),
    st.sampled_from([None, 3, 2.5, [], {}, b"\xff<robot/>", object()])))
def test_load_refuses_what_is_not_a_robot_with_a_urdf_error(source):
    with case("Robot API"):
        with pytest.raises(kin.KinematicsError) as error:
            kin.load(source)
        assert len(str(error.value)) < 2000


@pytest.mark.parametrize("argument, bad", [("package_dirs", 5), ("package_dirs", [None]), ("ee_frame", "nowhere"),
                                            ("ee_frame", ["b"]), ("ee_frame", 3)])
def test_from_urdf_names_a_bad_package_dirs_or_ee_frame(argument, bad):
    text = (ROOT / "urdf" / "planar_2r.urdf").read_text()
    with case("Robot API"):
        assert_rejected(lambda: kin.Robot.from_urdf(text, **{argument: bad}), argument)


@pytest.mark.parametrize("samples", [0, -3, 2.5, "10", True, None])
def test_check_robot_names_a_bad_sample_count(robots, samples):
    from kinematics.crosscheck import check_robot

    with case("Robot API"):
        assert_rejected(lambda: check_robot(robots["planar_2r"], samples=samples), "samples")


# -- numerical IK ---------------------------------------------------------------------------------------------


IK_ROBOTS = ("planar_2r", "one_joint", "ur5")


@examples(15, 800)
@given(robot_name=st.sampled_from(IK_ROBOTS), seed=st.integers(0, 2**32 - 1),
       kind=st.sampled_from(["pose", "position", "far"]), method=st.sampled_from(["dls", "pinv", "transpose"]),
       seed_outside=st.booleans(), singular=st.booleans())
def test_ik_returns_a_finite_result_for_reachable_unreachable_and_singular_targets(robots, robot_name, seed, kind,
                                                                                   method, seed_outside, singular):
    robot = robots[robot_name]
    rng = np.random.default_rng(seed)
    q_goal = np.zeros(robot.dof) if singular else robot.random_q(rng)  # q = 0 stretches the 2R arm out
    H = robot.fk(q_goal)
    target = {"pose": H, "position": H[:3, 3], "far": H[:3, 3] + 100.0}[kind]
    q0 = robot.random_q(rng) + (10.0 if seed_outside else 0.0)
    with case("IK"):
        result = robot.ik(target, q0=q0, method=method, max_iter=30, restarts=1, rng=seed)
        assert result.q.shape == (robot.dof,)
        assert_finite(result.q, result.position_error, result.orientation_error)
        assert result.position_error >= 0.0 and result.orientation_error >= 0.0
        assert isinstance(result.iterations, int) and result.iterations >= 0
        assert np.all(result.q >= robot.lower) and np.all(result.q <= robot.upper)
        assert result.success == (result.position_error <= 1e-6 and result.orientation_error <= 1e-6)
        H_found = robot.fk(result.q)
        np.testing.assert_allclose(np.linalg.norm(H_found[:3, 3] - H[:3, 3] - (100.0 if kind == "far" else 0.0)),
                                   result.position_error, atol=1e-9)
        if kind == "far":
            assert not result.success


@st.composite
def bad_ik_calls(draw):
    argument = draw(st.sampled_from(["target", "frame", "q0", "method", "tol", "max_iter", "restarts", "rng",
                                     "respect_limits"]))
    bad = {
        "target": st.one_of(S.non_transforms(), S.bad_arrays(np.eye(4)), S.bad_arrays([0.1, 0.2, 0.3])),
        "frame": BAD_FRAMES, "q0": S.bad_arrays(np.zeros(6)), "method": BAD_CHOICES, "tol": _positive(),
        "max_iter": st.sampled_from([0, -1, 1.5, "10", True]),
        "restarts": st.sampled_from([-1, 0.5, "3", True]), "rng": st.sampled_from([-1, "seed", 1.5, object()]),
        "respect_limits": st.sampled_from(["yes", 2, None, [True]]),
    }[argument]
    return argument, draw(bad)


@examples(20, 800)
@given(call=bad_ik_calls())
def test_ik_names_the_bad_argument(robots, call):
    argument, bad = call
    robot = robots["ur5"]
    valid = {"target": robot.fk(np.full(6, 0.3)), "frame": None, "q0": np.zeros(6), "method": "dls", "tol": 1e-6,
             "max_iter": 5, "restarts": 0, "rng": 0, "respect_limits": True}
    with case("IK"):
        assert_rejected(lambda: robot.ik(**{**valid, argument: bad}), argument)


# -- the command line ------------------------------------------------------------------------------------------


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    from kinematics.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main(argv)
        except SystemExit as exit:
            status = exit.code
    return status, out.getvalue(), err.getvalue()


@examples(20, 800)
@given(argv=S.cli_arguments())
def test_the_command_line_ends_with_status_0_1_or_2_and_one_error_line(argv):
    with case("CLI arguments"):
        status, _out, err = run_cli(argv)
        assert status in (0, 1, 2), (argv, status, err[-500:])
        assert "Traceback" not in err, (argv, err[-2000:])
        if status == 2:
            assert err.count("\n") == 1 and err.startswith("kinematics"), (argv, err[-2000:])
            assert len(err) < 2000, (argv, len(err))


# -- mobile robots ---------------------------------------------------------------------------------------------

MODELS = {"unicycle": mobile.Unicycle(), "cart": mobile.UnsteeredCart(), "diff": mobile.DifferentialDrive(0.4),
          "bicycle": mobile.Bicycle(1.2), "omni": mobile.Omnidirectional()}


@examples(20, 1000)
@given(name=st.sampled_from(sorted(MODELS)), q=S.vectors(3),
       u=st.lists(st.one_of(S.finite(5.0), S.near_singular_angles()), min_size=3, max_size=3),
       dt=st.one_of(st.floats(-10, 10), st.sampled_from([1e-300, 0.0, 1e6])))
def test_wheeled_models_give_finite_motion_that_honours_their_constraints(name, q, u, dt):
    model = MODELS[name]
    u = np.array(u[: model.m])
    with case("mobile"):
        G, W, qdot = model.G(q), model.W(q), model.qdot(q, u)
        assert G.shape == (3, model.m) and W.shape[1] == 3
        assert_finite(G, W, qdot, model.step(q, u, dt))
        np.testing.assert_allclose(W @ G, 0.0, atol=1e-12)  # Eq. 3.6: the freedoms obey the constraints
        assert model.satisfies_constraints(q, qdot)


@st.composite
def bad_mobile_calls(draw):
    name = draw(st.sampled_from(sorted(MODELS)))
    model = MODELS[name]
    method = draw(st.sampled_from(["G", "W", "qdot", "step", "satisfies_constraints"]))
    valid = {"G": {"q": [0.0, 0.0, 0.1]}, "W": {"q": [0.0, 0.0, 0.1]},
             "qdot": {"q": [0.0, 0.0, 0.1], "u": [0.5] * model.m},
             "step": {"q": [0.0, 0.0, 0.1], "u": [0.5] * model.m, "dt": 0.1},
             "satisfies_constraints": {"q": [0.0, 0.0, 0.1], "qdot": [0.0, 0.0, 0.0], "tol": 1e-9}}[method]
    argument = draw(st.sampled_from(sorted(valid)))
    bad = draw({"q": S.bad_arrays([0.0, 0.0, 0.1]), "u": S.bad_arrays([0.5] * model.m), "dt": S.bad_numbers(),
                "qdot": S.bad_arrays([0.0, 0.0, 0.0]), "tol": _positive()}[argument])
    return getattr(model, method), {**valid, argument: bad}, argument


@examples(60, 800)
@given(call=bad_mobile_calls())
def test_wheeled_models_name_the_bad_argument(call):
    function, kwargs, argument = call
    with case("mobile"):
        assert_rejected(lambda: function(**kwargs), argument)


MOBILE_FUNCTIONS = {
    "DifferentialDrive": (mobile.DifferentialDrive, {"b": 0.4}, {"b": _positive()}),
    "Bicycle": (mobile.Bicycle, {"b": 1.2}, {"b": _positive()}),
    "forward": (MODELS["diff"].forward, {"v_l": 0.5, "v_r": 0.7}, {"v_l": S.bad_arrays(0.5), "v_r": S.bad_arrays(0.7)}),
    "inverse": (MODELS["diff"].inverse, {"v": 0.5, "omega": 0.7}, {"v": S.bad_arrays(0.5), "omega": S.bad_arrays(0.7)}),
    "omega": (MODELS["bicycle"].omega, {"v": 0.5, "alpha": 0.3}, {"v": S.bad_arrays(0.5), "alpha": S.bad_arrays(0.3)}),
    "steering_angle": (MODELS["bicycle"].steering_angle, {"v": 0.5, "omega": 0.3},
                       {"v": S.bad_arrays(0.5), "omega": S.bad_arrays(0.3)}),
    "instantaneous_center": (mobile.instantaneous_center,
                             {"positions": [[0, 0.0], [1.0, 0]], "y_axes": [[0, 1.0], [0, 1.0]], "tol": 1e-9},
                             {"positions": S.bad_arrays([[0, 0.0], [1.0, 0]]),
                              "y_axes": st.one_of(S.bad_arrays([[0, 1.0], [0, 1.0]]), st.just([[0, 0.0], [0, 1.0]])),
                              "tol": _nonnegative()}),
    "simulate": (lambda **k: mobile.simulate(MODELS["unicycle"], **k),
                 {"q0": [0, 0, 0.0], "controls": [[1.0, 0.5]] * 3, "dt": 0.1},
                 {"q0": S.bad_arrays([0, 0, 0.0]),
                  "controls": S.bad_arrays([[1.0, 0.5]] * 3, accepts=lambda s: len(s) == 2 and s[1] == 2),
                  "dt": S.bad_arrays(0.1, accepts=lambda s: s in ((), (3,)))}),
    "integrate_body_velocity": (mobile.integrate_body_velocity, {"q": [0, 0, 0.0], "xi": [1.0, 0, 0.5], "dt": 0.1},
                                {"q": S.bad_arrays([0, 0, 0.0]), "xi": S.bad_arrays([1.0, 0, 0.5]),
                                 "dt": S.bad_numbers()}),
    "wrap_angle": (mobile.wrap_angle, {"theta": 4.0}, {"theta": S.bad_arrays(4.0, accepts=lambda s: True)}),
}


@examples(20, 800)
@given(call=bad_calls(MOBILE_FUNCTIONS))
def test_mobile_functions_name_the_bad_argument(call):
    _name, function, kwargs, argument = call
    with case("mobile"):
        aliases = ("b (track width)", "b (wheelbase)") if argument == "b" else ()
        assert_rejected(lambda: function(**kwargs), argument, *aliases)


def _numbers(result):
    """Every number in a result: arrays, tuples, lists and dataclasses are opened up."""
    if hasattr(result, "__dataclass_fields__"):
        return [x for field in result.__dataclass_fields__ for x in _numbers(getattr(result, field))]
    if isinstance(result, (tuple, list)):
        return [x for item in result for x in _numbers(item)]
    if isinstance(result, mobile.WheeledRobot):
        return [result.b]
    if result is None or isinstance(result, (bool, np.bool_, str)):
        return []
    return list(np.ravel(np.asarray(result, dtype=float)))


@pytest.mark.parametrize("name", sorted(FUNCTIONS) + sorted(MOBILE_FUNCTIONS))
def test_the_valid_calls_of_the_tables_succeed_with_finite_results(name):
    """The control of the bad-argument tests: with every argument valid, each call succeeds."""
    function, valid, _ = FUNCTIONS.get(name) or MOBILE_FUNCTIONS[name]
    category = ("mobile" if name in MOBILE_FUNCTIONS else "velocity/closed forms" if name in _VELOCITY
                else "rotations/quaternions")
    with case(category):
        result = function(**valid)
        assert_finite(_numbers(result))


# -- issue 18: description files, meshes, threads, server headers ------------------------------------------------

import base64  # noqa: E402  (the imports of the issue-18 categories, kept with them)
import socket  # noqa: E402
import threading  # noqa: E402

import strategies_io as SIO  # noqa: E402

CORPUS_TOML = ROOT / "tests" / "data" / "hostile" / "toml"


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """A folder for the generated files (hypothesis runs many examples in one test function)."""
    folder = tmp_path_factory.mktemp("fuzz18")
    for name in SIO.DESCRIPTIONS:  # the files a mobile manipulator names, next to the mutated ones
        (folder / name).write_bytes((ROOT / "robots" / name).read_bytes())
    return folder


@examples(25, 1500)
@given(mutated=SIO.mutated_descriptions(), n=st.integers(0, 10**6))
def test_a_mutated_description_file_loads_or_raises_a_kinematics_error(scratch, mutated, n):
    """Shipped robots/*.toml files with hostile values, paths, lines and bytes: ``load`` gives a robot that
    computes, or a KinematicsError with a short message; the command line exits 0 or 2 with one line."""
    name, mutations, data = mutated
    path = scratch / f"m{n}_{name}"
    path.write_bytes(data)
    with case("TOML descriptions"):
        try:
            robot = kin.load(str(path))
        except kin.KinematicsError as error:
            assert len(str(error)) < 2000, (name, mutations, len(str(error)))
        else:
            q = robot.random_q(0)
            assert_finite(robot.fk(q), robot.jacobian(q))
        if n % 5 == 0:
            status, _, err = run_cli(["info", str(path)])
            assert status in (0, 2) and "Traceback" not in err, (name, mutations, err[-500:])
            assert status == 0 or err.count("\n") == 1, err[-500:]
    path.unlink()


@pytest.mark.parametrize("name", sorted(p.name for p in CORPUS_TOML.glob("*.toml") if p.name != "EXPECTED.toml"))
def test_the_hostile_description_corpus_through_the_command_line(name):
    with case("TOML descriptions"):
        status, _, err = run_cli(["info", str(CORPUS_TOML / name)])
        assert status in (0, 2) and "Traceback" not in err and err.count("\n") <= 1, (name, err[-500:])


@examples(30, 1500)
@given(mesh=SIO.mesh_files(), choice=st.sampled_from(["raise", "warn"]), n=st.integers(0, 10**6))
def test_a_mesh_file_of_any_content_is_drawn_refused_with_urdf_error_or_replaced_by_a_box(scratch, mesh, choice, n):
    from kinematics.viewer import MeshWarning, Viewer

    suffix, data = mesh
    folder = scratch / f"mesh{n}"
    folder.mkdir(exist_ok=True)
    (folder / f"m{suffix}").write_bytes(data)
    urdf = folder / "r.urdf"
    urdf.write_text(f'<robot name="r"><link name="a"><visual><geometry><mesh filename="m{suffix}"/></geometry>'
                    "</visual></link></robot>")
    with case("meshes"):
        robot = kin.load(str(urdf))
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                viewer = Viewer(robot, serve=False, bad_mesh=choice)
            except kin.URDFError as error:
                assert choice == "raise" and "m" + suffix in str(error) and len(str(error)) < 1000, str(error)
                return
        assert all(issubclass(w.category, MeshWarning) for w in caught), [str(w.message) for w in caught]
        geometry = viewer.window.node("/meshcat/robot/a/visual_0")
        assert geometry is not None and geometry.object is not None
        if caught:  # the stand-in
            assert choice == "warn"
        assert "<title>kinematics viewer: r</title>" in viewer.static_html()  # the scene exports


@examples(6, 200)
@given(robot_name=st.sampled_from(["planar_2r", "ur5", "mobile"]), seed=st.integers(0, 2**32 - 1),
       threads=st.integers(2, 6))
def test_one_robot_shared_by_threads_answers_each_call_as_alone(robots, robot_name, seed, threads):
    robot = robots[robot_name]
    Q = robot.random_q_batch(40, seed)
    frames = [None, *robot.frame_names[:: max(len(robot.frame_names) // 3, 1)]]
    alone = [(robot.fk(q, frames[k % len(frames)]), robot.jacobian(q, frames[k % len(frames)]),
              robot.fk_frames(q)) for k, q in enumerate(Q)]
    wrong, start = [], threading.Barrier(threads)

    def work(offset: int) -> None:
        start.wait()
        for step in range(len(Q)):
            k = (offset * 7 + step) % len(Q)
            frame = frames[k % len(frames)]
            H, J, all_frames = robot.fk(Q[k], frame), robot.jacobian(Q[k], frame), robot.fk_frames(Q[k])
            if not (np.array_equal(H, alone[k][0]) and np.array_equal(J, alone[k][1])
                    and all(np.array_equal(all_frames[f], alone[k][2][f]) for f in all_frames)):
                wrong.append(k)

    with case("threads"):
        workers = [threading.Thread(target=work, args=(i,)) for i in range(threads)]
        for worker in workers:
            worker.start()
        for worker in workers:
            worker.join()
        assert wrong == [], f"{len(wrong)} answers were another thread's"


@examples(3, 60)
@given(threads=st.integers(2, 8), loads=st.integers(1, 6))
def test_loading_from_threads_keeps_stderr_and_urdfdoms_messages(threads, loads):
    good = (ROOT / "urdf" / "planar_2r.urdf").read_text()
    bad = (ROOT / "tests" / "data" / "hostile" / "robot_without_name.urdf").read_text()
    messages, start = [], threading.Barrier(threads)

    def work() -> None:
        start.wait()
        for _ in range(loads):
            kin.Robot.from_urdf(good)
            try:
                kin.Robot.from_urdf(bad)
            except kin.URDFError as error:
                messages.append(str(error))

    with case("threads"):
        before = os.fstat(2)
        workers = [threading.Thread(target=work) for _ in range(threads)]
        for worker in workers:
            worker.start()
        for worker in workers:
            worker.join()
        after = os.fstat(2)
        assert (before.st_dev, before.st_ino) == (after.st_dev, after.st_ino), "fd 2 moved"
        assert len(messages) == threads * loads and all("No name given" in m for m in messages)


@examples(40, 3000)
@given(data=st.data())
def test_the_server_rule_accepts_exactly_loopback_hosts_and_same_origin_requests(data):
    from kinematics.viewer.security import refusal

    host, host_ok, parts = data.draw(SIO.host_headers())
    origin, origin_ok = data.draw(SIO.origin_headers(parts))
    with case("server headers"):
        reason = refusal(host, origin)
        assert (reason is None) == (host_ok and origin_ok), (host, origin, reason)
        assert reason is None or len(reason) < 400


@pytest.fixture(scope="module")
def live_server():
    from kinematics.viewer.server import Server

    server = Server()
    yield server, int(server.url.rsplit(":", 1)[1].split("/")[0])
    server.close()


def _raw_status(port: int, lines: list[str]) -> int:
    with socket.create_connection(("127.0.0.1", port), timeout=10) as connection:
        connection.sendall(("\r\n".join(lines) + "\r\n\r\n").encode("latin-1"))
        reply = b""
        while b"\r\n" not in reply:
            part = connection.recv(4096)
            if not part:
                break
            reply += part
    return int(reply.split(b" ", 2)[1]) if reply.startswith(b"HTTP/1.") else 0


@examples(12, 600)
@given(data=st.data(), websocket=st.booleans(),
       path=st.sampled_from(["/static/", "/", "/static/main.min.js", "/x"]))
def test_the_live_server_answers_only_loopback_same_origin_requests(live_server, data, websocket, path):
    """Raw requests with drawn Host and Origin headers: 200 or 101 exactly when the rule allows, else 403 (or
    tornado's own 400 for a Host it cannot parse); the server never dies."""
    server, port = live_server
    host, host_ok, parts = data.draw(SIO.host_headers())
    origin, origin_ok = data.draw(SIO.origin_headers(parts))
    if websocket:
        path = "/"
    lines = [f"GET {path} HTTP/1.1"] + ([f"Host: {host}"] if host is not None else [])
    lines += [f"Origin: {origin}"] if origin is not None else []
    if websocket:
        key = base64.b64encode(os.urandom(16)).decode()
        lines += ["Upgrade: websocket", "Connection: Upgrade", "Sec-WebSocket-Version: 13", f"Sec-WebSocket-Key: {key}",
                  "Sec-Fetch-Site: same-origin"]
    else:
        lines.append("Connection: close")
    with case("server headers"):
        status = _raw_status(port, lines)
        if crashed("server headers", server.process.poll()):
            pytest.fail("the server died")
        if host_ok and origin_ok:
            expected = 101 if websocket else {"/": 400, "/x": 404}.get(path, 200)  # "/" is the websocket's only
            assert status == expected, (host, origin, status)
        else:
            assert status in (400, 403), (host, origin, status)


CORPUS_MESHES = ROOT / "tests" / "data" / "hostile" / "meshes"


@pytest.mark.parametrize("name", sorted(p.name for p in CORPUS_MESHES.iterdir() if p.name != "EXPECTED.toml"))
def test_the_hostile_mesh_corpus_raises_urdf_error_or_draws_a_box(scratch, name):
    from kinematics.viewer import MeshWarning, Viewer

    folder = scratch / f"corpus_{name}"
    folder.mkdir(exist_ok=True)
    (folder / name).write_bytes((CORPUS_MESHES / name).read_bytes())
    (folder / "r.urdf").write_text(f'<robot name="r"><link name="a"><visual><geometry><mesh filename="{name}"/>'
                                   "</geometry></visual></link></robot>")
    with case("meshes"):
        robot = kin.load(str(folder / "r.urdf"))
        with pytest.raises(kin.URDFError, match=re.escape(name)):
            Viewer(robot, serve=False)
        with pytest.warns(MeshWarning):
            Viewer(robot, serve=False, bad_mesh="warn")
