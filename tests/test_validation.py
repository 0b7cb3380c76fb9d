"""Bad input to every public function of the foundation raises ``KinematicsError`` (a
``ValueError``) whose message names the offending argument (CONTRACT "Errors")."""

import inspect
import re
import warnings

import numpy as np
import pytest

import kinematics as kin
from kinematics.validation import check_rotation

FOUNDATION = {f"kinematics.spatial.{m}"
              for m in ("rotations", "euler", "axis_angle", "quaternions", "transforms", "se3")}
"""The spatial modules whose functions take fixed shapes (wrap_angle takes any shape: tests/test_angles.py)."""

R0 = kin.rot_z(0.3) @ kin.rot_x(-0.2)
Q0 = np.array([0.5, 0.5, -0.5, 0.5])
H0 = kin.make_transform(R0, [1.0, 2.0, 3.0])

# function name -> (good keyword arguments, {numeric argument: a value of the wrong shape})
CALLS = {
    "rot_x": ({"theta": 0.3}, {"theta": np.zeros((2, 2))}),
    "rot_y": ({"theta": 0.3}, {"theta": np.zeros((2, 2))}),
    "rot_z": ({"theta": 0.3}, {"theta": np.zeros((2, 2))}),
    "rot_2d": ({"theta": 0.3}, {"theta": np.zeros((2, 2))}),
    "is_rotation_matrix": ({"R": R0, "tol": 1e-9}, {"R": np.eye(4), "tol": [1e-9, 1e-9]}),
    "skew": ({"v": [1.0, 2.0, 3.0]}, {"v": [1.0, 2.0]}),
    "euler_to_matrix": ({"angles": [0.1, 0.2, 0.3], "order": "ZYX", "frame": "current"}, {"angles": [0.1, 0.2]}),
    "matrix_to_euler": (
        {"R": R0, "order": "XYZ", "frame": "fixed", "lock_tol": 1e-10},
        {"R": np.eye(3)[:2], "lock_tol": [1e-10, 1e-10]},
    ),
    "axis_angle_to_matrix": ({"axis": [0.0, 0.6, 0.8], "angle": 0.5}, {"axis": [1.0, 0.0], "angle": np.zeros((2, 2))}),
    "matrix_to_axis_angle": ({"R": R0}, {"R": np.eye(3)[None, None]}),
    "rotvec_to_matrix": ({"rotvec": [0.1, 0.2, 0.3]}, {"rotvec": np.zeros((2, 2, 3))}),
    "matrix_to_rotvec": ({"R": R0}, {"R": np.eye(2)}),
    "quat_multiply": ({"q": Q0, "n": [1.0, 2.0, 3.0, 4.0]}, {"q": Q0[:3], "n": np.zeros((2, 2, 4))}),
    "quat_conjugate": ({"q": [1.0, 2.0, 3.0, 4.0]}, {"q": np.zeros(5)}),
    "quat_inverse": ({"q": [1.0, 2.0, 3.0, 4.0]}, {"q": np.zeros((4, 1))}),
    "quat_canonical": ({"q": -Q0}, {"q": Q0[None, None]}),
    "quat_rotate": ({"q": Q0, "p": [1.0, 2.0, 3.0]}, {"q": Q0[:3], "p": [1.0, 2.0, 3.0, 1.0]}),
    "quat_to_matrix": ({"q": Q0}, {"q": np.eye(4)[:3, :3]}),
    "matrix_to_quat": ({"R": R0}, {"R": H0}),
    "axis_angle_to_quat": ({"axis": [0.0, 0.6, 0.8], "angle": 0.5}, {"axis": [[[1.0, 0.0, 0.0]]], "angle": [[0.5]]}),
    "quat_to_axis_angle": ({"q": Q0}, {"q": [1.0]}),
    "quat_slerp": ({"q0": Q0, "q1": [1.0, 0.0, 0.0, 0.0], "t": 0.5},
                   {"q0": Q0[1:], "q1": np.eye(4)[None], "t": [[0.5]]}),
    "make_transform": ({"R": R0, "p": [1.0, 2.0, 3.0]}, {"R": H0, "p": [1.0, 2.0]}),
    "invert_transform": ({"H": H0}, {"H": R0}),
    "compose": ({"H": H0, "motion": H0, "frame": "fixed"}, {"H": np.eye(5), "motion": R0}),
    "transform_points": ({"H": H0, "points": [1.0, 2.0, 3.0]}, {"H": np.eye(3), "points": np.ones((2, 2, 3))}),
    "transform_directions": ({"H": H0, "directions": [1.0, 2.0, 3.0]}, {"H": H0[:3], "directions": [1.0, 2.0]}),
    "project_to_rotation": ({"M": R0 + 1e-3}, {"M": np.eye(4)}),
    "quat_angle": ({"q0": Q0, "q1": [1.0, 0.0, 0.0, 0.0]}, {"q0": Q0[:3], "q1": np.eye(4)[None]}),
    "quat_to_xyzw": ({"q": [1.0, 2.0, 3.0, 4.0]}, {"q": np.zeros((4, 4, 1))}),
    "quat_from_xyzw": ({"q": [1.0, 2.0, 3.0, 4.0]}, {"q": [1.0, 2.0, 3.0]}),
    "se3_exp": ({"xi": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}, {"xi": np.zeros((2, 2, 6))}),
    "se3_log": ({"H": H0}, {"H": H0[:3]}),
    "adjoint": ({"H": H0}, {"H": np.eye(6)}),
    "transform_interpolate": ({"H0": H0, "H1": np.eye(4), "t": 0.5},
                              {"H0": R0, "H1": np.eye(4)[None, None], "t": [[0.5]]}),
}
CHOICES = [("euler_to_matrix", "order"), ("euler_to_matrix", "frame"), ("matrix_to_euler", "order"),
           ("matrix_to_euler", "frame"), ("compose", "frame")]  # fmt: skip
NON_NUMERIC = {"text": "abc", "none": None, "object": object(), "ragged": [[1.0, 2.0], [3.0]], "dict": {"a": 1.0}}


def call(name, **changes):
    kwargs, _ = CALLS[name]
    return getattr(kin, name)(**{**kwargs, **changes})


def assert_rejected(name, arg, value):
    with pytest.raises(kin.KinematicsError) as error:
        call(name, **{arg: value})
    assert isinstance(error.value, ValueError)
    assert re.search(rf"\b{arg}\b", str(error.value)), f"message does not name {arg!r}: {error.value}"


def with_entry(value, entry):
    array = np.array(value, dtype=float)
    array.flat[array.size // 2] = entry
    return array


def numeric_cases():
    """Every (function, numeric argument) pair of CALLS."""
    return [(name, arg) for name, (_, wrong_shapes) in CALLS.items() for arg in wrong_shapes]


def test_every_public_foundation_function_is_covered():
    public = {n for n in kin.__all__ if callable(getattr(kin, n)) and getattr(kin, n).__module__ in FOUNDATION}
    public -= {n for n in public if isinstance(getattr(kin, n), type)}
    assert public == set(CALLS)


@pytest.mark.parametrize("name", CALLS)
def test_the_good_calls_succeed_and_name_real_parameters(name):
    kwargs, wrong_shapes = CALLS[name]
    parameters = inspect.signature(getattr(kin, name)).parameters
    assert set(kwargs) <= set(parameters) and set(wrong_shapes) <= set(kwargs)
    result = call(name)
    results = result if isinstance(result, tuple) else (result,)
    assert np.isfinite(np.concatenate([np.ravel(r) for r in results])).all()


@pytest.mark.parametrize("name, arg", numeric_cases())
@pytest.mark.parametrize("entry", [np.nan, np.inf, -np.inf])
def test_non_finite_numbers_are_rejected(name, arg, entry):
    assert_rejected(name, arg, with_entry(CALLS[name][0][arg], entry))


@pytest.mark.parametrize("name, arg", numeric_cases())
def test_wrong_shapes_are_rejected(name, arg):
    assert_rejected(name, arg, CALLS[name][1][arg])


@pytest.mark.parametrize(
    "name, arg, kind",
    # None is make_transform's default (identity rotation, zero translation), not bad input
    [(n, a, k) for n, a in numeric_cases() for k in NON_NUMERIC if not (n == "make_transform" and k == "none")],
)
def test_non_numeric_input_is_rejected(name, arg, kind):
    assert_rejected(name, arg, NON_NUMERIC[kind])


def test_complex_input_is_rejected():
    """A complex number is not a real coordinate: dropping its imaginary part gives a wrong answer."""
    accepted = []
    for name, arg in numeric_cases():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", np.exceptions.ComplexWarning)
                call(name, **{arg: np.asarray(CALLS[name][0][arg], dtype=float) + 1j})
        except kin.KinematicsError:
            continue
        accepted.append(f"{name}({arg})")
    assert not accepted, f"complex input accepted by {len(accepted)} arguments: {', '.join(accepted)}"


@pytest.mark.parametrize("name, arg", CHOICES)
@pytest.mark.parametrize("value", ["zyx", "XYZW", "world", "", None, 3])
def test_bad_choices_are_rejected_and_listed(name, arg, value):
    assert_rejected(name, arg, value)
    with pytest.raises(kin.KinematicsError, match="current, fixed" if arg == "frame" else "XYZ, XZY"):
        call(name, **{arg: value})


@pytest.mark.parametrize("name, arg", [("is_rotation_matrix", "tol"), ("matrix_to_euler", "lock_tol")])
@pytest.mark.parametrize("value", [0.0, -1e-9])
def test_tolerances_must_be_positive(name, arg, value):
    assert_rejected(name, arg, value)


# --- mismatched batch sizes ------------------------------------------------------------------

R2, R3 = np.tile(R0, (2, 1, 1)), np.tile(R0, (3, 1, 1))
H2, H3 = np.tile(H0, (2, 1, 1)), np.tile(H0, (3, 1, 1))
Q2, Q3 = np.tile(Q0, (2, 1)), np.tile(Q0, (3, 1))
MISMATCHED = {
    "quat_multiply": {"q": Q2, "n": Q3},
    "quat_rotate": {"q": Q2, "p": np.ones((3, 3))},
    "quat_slerp q0 q1": {"q0": Q2, "q1": Q3},
    "quat_slerp t": {"q0": Q2, "q1": Q2, "t": [0.1, 0.2, 0.3]},
    "axis_angle_to_matrix": {"axis": np.ones((2, 3)), "angle": np.ones(3)},
    "axis_angle_to_quat": {"axis": np.ones((2, 3)), "angle": np.ones(3)},
    "make_transform": {"R": R2, "p": np.ones((3, 3))},
    "compose transforms": {"H": H2, "motion": H3},
    "compose rotations": {"H": R2, "motion": R3},
    "transform_points": {"H": H2, "points": np.ones((3, 3))},
    "transform_directions": {"H": H2, "directions": np.ones((3, 3))},
    "quat_angle": {"q0": Q2, "q1": Q3},
    "transform_interpolate H0 H1": {"H0": H2, "H1": H3},
    "transform_interpolate t": {"H0": H2, "H1": H2, "t": [0.1, 0.2, 0.3]},
}


@pytest.mark.parametrize("case", MISMATCHED)
def test_mismatched_batch_sizes_are_rejected(case):
    name = case.split()[0]
    with pytest.raises(kin.KinematicsError):
        call(name, **MISMATCHED[case])


# --- rotations: orthonormal with det +1 within 1e-6 ------------------------------------------


def embed(R):
    """H0 with its rotation block replaced by R, ``(3, 3)`` or ``(N, 3, 3)``."""
    R = np.asarray(R)
    H = np.broadcast_to(H0, (*R.shape[:-2], 4, 4)).copy()
    H[..., :3, :3] = R
    return H


TAKES_A_ROTATION = {
    "matrix_to_quat": lambda R: kin.matrix_to_quat(R),
    "matrix_to_axis_angle": lambda R: np.concatenate([np.ravel(x) for x in kin.matrix_to_axis_angle(R)]),
    "matrix_to_rotvec": lambda R: kin.matrix_to_rotvec(R),
    "matrix_to_euler": lambda R: kin.matrix_to_euler(R, "ZYX"),
    "make_transform": lambda R: kin.make_transform(R, [1.0, 2.0, 3.0]),
    "compose R": lambda R: kin.compose(R, R0),
    "compose motion": lambda R: kin.compose(R0, R, "fixed"),
    "invert_transform": lambda R: kin.invert_transform(embed(R)),
    "transform_points": lambda R: kin.transform_points(embed(R), [1.0, 2.0, 3.0]),
    "transform_directions": lambda R: kin.transform_directions(embed(R), [1.0, 2.0, 3.0]),
    "compose H": lambda R: kin.compose(embed(R), H0),
    "se3_log": lambda R: kin.se3_log(embed(R)),
    "adjoint": lambda R: kin.adjoint(embed(R)),
    "transform_interpolate H0": lambda R: kin.transform_interpolate(embed(R), H0, 0.5),
    "transform_interpolate H1": lambda R: kin.transform_interpolate(H0, embed(R), 0.5),
}
SHEAR = np.zeros((3, 3))
SHEAR[0, 1] = 1.0


def perturbed(size):
    return {"scaled": R0 * (1.0 + size), "sheared": R0 + size * SHEAR,
            "sheared batch": np.stack([R0, R0 + size * SHEAR])}


NOT_ROTATIONS = {
    "reflection": -R0,
    "flipped column": R0 * [1.0, 1.0, -1.0],
    "mirror": np.diag([1.0, 1.0, -1.0]),
    "doubled": 2.0 * R0,
    "zeros": np.zeros((3, 3)),
    "ones": np.ones((3, 3)),
    "off by 1e-5": R0 + 1e-5 * SHEAR,
    "scaled by 1 + 1e-5": R0 * (1 + 1e-5),
    "reflection in a batch": np.stack([R0, -R0]),
}


@pytest.mark.parametrize("function", TAKES_A_ROTATION)
@pytest.mark.parametrize("case", NOT_ROTATIONS)
def test_non_rotations_are_rejected(function, case):
    with pytest.raises(kin.KinematicsError, match=r"\bR\b|\bH[01]?\b|motion"):
        TAKES_A_ROTATION[function](NOT_ROTATIONS[case])


@pytest.mark.parametrize("function", TAKES_A_ROTATION)
@pytest.mark.parametrize("case", perturbed(1e-7))
def test_rotations_off_by_1e_7_are_accepted(function, case):
    R = perturbed(1e-7)[case]
    exact = np.broadcast_to(R0, R.shape)
    f = TAKES_A_ROTATION[function]
    np.testing.assert_allclose(f(R), f(exact), atol=1e-6)


def last(result):
    """The answer for the perturbed matrix: a batch starts with the exact R0."""
    return np.atleast_1d(result)[-1]


@pytest.mark.parametrize("case", perturbed(1e-7))
def test_is_rotation_matrix_tolerance(case):
    R = perturbed(1e-7)[case]
    assert not last(kin.is_rotation_matrix(R))  # default tol = 1e-9
    assert np.all(kin.is_rotation_matrix(R, tol=1e-6))
    assert not last(kin.is_rotation_matrix(perturbed(1e-5)[case], tol=1e-6))


@pytest.mark.parametrize("case", NOT_ROTATIONS)
def test_is_rotation_matrix_says_no_without_raising(case):
    assert not np.all(kin.is_rotation_matrix(NOT_ROTATIONS[case], tol=1e-6))


# --- zero axes and non-unit quaternions ------------------------------------------------------


@pytest.mark.parametrize("function", [kin.axis_angle_to_matrix, kin.axis_angle_to_quat])
@pytest.mark.parametrize("axis", [[0.0, 0.0, 0.0], [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]], [1e-300, 0.0, 0.0]])
def test_zero_axes_are_rejected(function, axis):
    with pytest.raises(kin.KinematicsError, match=r"\baxis\b"):
        function(axis, 0.5)


def test_zero_rotation_vector_is_the_identity_not_an_error():
    np.testing.assert_array_equal(kin.rotvec_to_matrix([0.0, 0.0, 0.0]), np.eye(3))


QUATERNION_ARGS = [("quat_to_matrix", "q"), ("quat_rotate", "q"), ("quat_to_axis_angle", "q"), ("quat_canonical", "q"),
                   ("quat_slerp", "q0"), ("quat_slerp", "q1"), ("quat_angle", "q0"), ("quat_angle", "q1")]  # fmt: skip


@pytest.mark.parametrize("name, arg", QUATERNION_ARGS)
@pytest.mark.parametrize("scale", [0.0, 0.5, 1 + 2e-6, [1.0, 1.1]])
def test_non_unit_quaternions_are_rejected(name, arg, scale):
    value = np.multiply.outer(scale, Q0) if np.ndim(scale) else scale * Q0
    assert_rejected(name, arg, value)


def test_the_algebra_takes_non_unit_quaternions():
    q, n = 7.0 * Q0, np.array([1.0, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(kin.quat_multiply(q, n), 7.0 * kin.quat_multiply(Q0, n), atol=1e-13)
    np.testing.assert_allclose(kin.quat_conjugate(q), 7.0 * kin.quat_conjugate(Q0), atol=1e-13)
    np.testing.assert_allclose(kin.quat_inverse(q), kin.quat_inverse(Q0) / 7.0, atol=1e-15)


def test_a_rotation_printed_to_six_digits_is_refused_with_the_projection_to_use():
    R = kin.euler_to_matrix([0.3, -1.1, 2.4], "ZYX")
    printed = np.round(R, 6)
    printed[0, 0] += 2e-6  # one printed digit off: max|RᵀR − I| ≈ 2e-6, beyond the tolerance
    with pytest.raises(kin.KinematicsError, match=r"kin\.project_to_rotation\(R\)"):
        check_rotation(printed)
    np.testing.assert_allclose(kin.project_to_rotation(printed), R, atol=1e-5)  # the hint's fix works
    with pytest.raises(kin.KinematicsError) as info:  # a reflection is no rounded rotation: no hint
        check_rotation(np.diag([1.0, 1.0, -1.0]))
    assert "project_to_rotation" not in str(info.value)
