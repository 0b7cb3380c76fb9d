"""Finite inputs at the ends of the float range, and empty batches: exact answers, never NaN or a non-rotation.

Norms of vectors above ~1e154 or below ~1e-154 cannot be taken as the root of a sum of squares (it overflows or
underflows); the references here are the same rotations built from unit axes and plain angles.
"""

import warnings

import numpy as np
import pytest

import kinematics as kin


@pytest.mark.parametrize("scale", [1e-11, 1e160, 1e200, 1e300])
def test_an_axis_of_any_finite_length_is_normalised(scale):
    axis = np.array([1.0, 2.0, -2.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow warning either
        R = kin.axis_angle_to_matrix(scale * axis, 1.0)
        q = kin.axis_angle_to_quat(scale * axis, 1.0)
    np.testing.assert_allclose(R, kin.axis_angle_to_matrix(axis / 3.0, 1.0), atol=1e-15)
    np.testing.assert_allclose(q, kin.axis_angle_to_quat(axis / 3.0, 1.0), atol=1e-15)
    assert kin.is_rotation_matrix(R)


@pytest.mark.parametrize("scale", [1e-13, 1e-200])
def test_an_axis_too_short_to_have_a_direction_is_refused(scale):
    with pytest.raises(kin.KinematicsError, match=r"non-zero 3-vector \(norm at least 1e-12\); got norm 3e"):
        kin.axis_angle_to_matrix(scale * np.array([1.0, 2.0, -2.0]), 1.0)


def test_huge_rotation_vectors_turn_by_their_length():
    """An angle of 1e200 rad about x is rot_x(1e200): numpy reduces the argument of cos and sin exactly."""
    np.testing.assert_allclose(kin.rotvec_to_matrix([1e200, 0.0, 0.0]), kin.rot_x(1e200), atol=1e-15)
    np.testing.assert_allclose(kin.se3_exp([0.0, 0.0, 0.0, 0.0, 1e200, 0.0])[:3, :3], kin.rot_y(1e200), atol=1e-15)
    batch = kin.rotvec_to_matrix([[1e200, 0.0, 0.0], [0.0, 0.0, 0.3], [0.0, 0.0, 0.0]])  # mixed in one batch
    np.testing.assert_allclose(batch, [kin.rot_x(1e200), kin.rot_z(0.3), np.eye(3)], atol=1e-15)


def test_a_huge_rotation_rate_moves_along_the_screw_axis():
    """V v = v + (1 − cos θ)/θ u × v + (1 − sin θ/θ) u × (u × v) for the unit axis u: as θ grows without bound only
    the component of v along u is left (seed Eq. 3.133's p of the screw motion), and no entry is NaN."""
    theta, v = 1e200, np.array([1.0, 2.0, 3.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        H = kin.se3_exp([*v, 0.0, theta, 0.0])
    u = np.array([0.0, 1.0, 0.0])
    uv = np.cross(u, v)
    expected = v + (1 - np.cos(theta)) / theta * uv + (1 - np.sin(theta) / theta) * np.cross(u, uv)
    np.testing.assert_allclose(H[:3, 3], expected, atol=1e-15)
    np.testing.assert_allclose(H[:3, 3], [0.0, 2.0, 0.0], atol=1e-15)


@pytest.mark.parametrize("scale", [1e-170, 1e200])
def test_quaternion_inverse_at_the_ends_of_the_range(scale):
    q = scale * np.array([0.5, -0.5, 0.5, 0.5])
    inverse = kin.quat_inverse(q)
    np.testing.assert_allclose(inverse * scale, [0.5, 0.5, -0.5, -0.5], rtol=1e-15)  # q* / ‖q‖²
    np.testing.assert_allclose(kin.quat_multiply(q, inverse), [1.0, 0.0, 0.0, 0.0], atol=1e-15)


@pytest.mark.parametrize("angle", [1e-160, 1e-300])
def test_quat_angle_keeps_tiny_angles(angle):
    q = kin.axis_angle_to_quat([0.0, 0.0, 1.0], angle)
    assert kin.quat_angle([1.0, 0.0, 0.0, 0.0], q) == pytest.approx(angle, rel=1e-12)


def test_empty_batches_give_empty_results():
    assert kin.wrap_angle([]).shape == (0,)
    assert kin.wrap_angle(np.zeros((2, 0))).shape == (2, 0)
    assert kin.matrix_to_euler(np.zeros((0, 3, 3))).shape == (0, 3)
    assert kin.mobile.Unicycle().step(np.zeros((0, 3)), [1.0, 1.0], 1.0).shape == (0, 3)


def test_a_nearly_unit_quaternion_is_refused_with_its_true_norm():
    with pytest.raises(kin.KinematicsError, match=r"got norm 1\.000002"):
        kin.quat_to_matrix([1.0, 0.0, 0.0, 2e-3])
