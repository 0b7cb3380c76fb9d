"""Axis-angle pairs and rotation vectors (chapter §3.3.3, Eqs. 3.83–3.89).

References: Eq. 3.86 and Eqs. 3.88–3.89 written out, the basic rotations of Eqs. 3.83–3.85,
Pinocchio's ``exp3``/``log3`` and scipy's ``from_rotvec``/``as_rotvec``.
"""

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

import kinematics as kin


def unit_vectors(n, rng):
    k = rng.normal(size=(n, 3))
    return k / np.linalg.norm(k, axis=1, keepdims=True)


def eq_3_86(k, t):
    kx, ky, kz = k
    c, s = np.cos(t), np.sin(t)
    v = 1.0 - c
    return np.array(
        [
            [kx * kx * v + c, kx * ky * v - kz * s, kx * kz * v + ky * s],
            [ky * kx * v + kz * s, ky * ky * v + c, ky * kz * v - kx * s],
            [kz * kx * v - ky * s, kz * ky * v + kx * s, kz * kz * v + c],
        ]
    )


def eqs_3_88_3_89(R):
    theta = np.arccos((R[0, 0] + R[1, 1] + R[2, 2] - 1.0) / 2.0)
    k = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (2.0 * np.sin(theta))
    return k, theta


def half_turn(k):
    """Eq. 3.86 at θ = π, exactly: 2 k kᵀ − I."""
    k = np.asarray(k, float)
    return 2.0 * np.outer(k, k) - np.eye(3)


def first_nonzero_positive(k):
    return k[np.flatnonzero(np.abs(k) > 1e-12)[0]] > 0


def test_matches_eq_3_86():
    rng = np.random.default_rng(1)
    for k, t in zip(unit_vectors(300, rng), rng.uniform(-2 * np.pi, 2 * np.pi, 300), strict=True):
        R = kin.axis_angle_to_matrix(k, t)
        assert R.shape == (3, 3)
        np.testing.assert_allclose(R, eq_3_86(k, t), atol=1e-15)


def test_axis_is_normalised():
    rng = np.random.default_rng(2)
    axes, angles, scales = unit_vectors(50, rng), rng.uniform(-np.pi, np.pi, 50), rng.uniform(1e-3, 1e3, 50)
    for k, t, scale in zip(axes, angles, scales, strict=True):
        np.testing.assert_allclose(kin.axis_angle_to_matrix(scale * k, t), eq_3_86(k, t), atol=1e-14)


def test_principal_axes_give_the_basic_rotations_eqs_3_83_to_3_85():
    for t in (0.0, 0.4, -2.2, np.pi, 5.0):
        c, s = np.cos(t), np.sin(t)
        eq_3_83 = [[1, 0, 0], [0, c, -s], [0, s, c]]
        eq_3_84 = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
        eq_3_85 = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
        np.testing.assert_allclose(kin.axis_angle_to_matrix([1, 0, 0], t), eq_3_83, atol=1e-15)
        np.testing.assert_allclose(kin.axis_angle_to_matrix([0, 1, 0], t), eq_3_84, atol=1e-15)
        np.testing.assert_allclose(kin.axis_angle_to_matrix([0, 0, 1], t), eq_3_85, atol=1e-15)
        np.testing.assert_allclose(kin.axis_angle_to_matrix([0, 0, 1], t), kin.rot_z(t), atol=1e-15)


def test_negated_axis_and_angle_give_the_same_matrix():
    rng = np.random.default_rng(3)
    for k, t in zip(unit_vectors(100, rng), rng.uniform(-np.pi, np.pi, 100), strict=True):
        np.testing.assert_allclose(kin.axis_angle_to_matrix(-k, -t), kin.axis_angle_to_matrix(k, t), atol=1e-15)


def test_matrix_to_axis_angle_matches_eqs_3_88_3_89_away_from_0_and_pi():
    rng = np.random.default_rng(4)
    for k, t in zip(unit_vectors(500, rng), rng.uniform(0.05, np.pi - 0.05, 500), strict=True):
        R = eq_3_86(k, t)
        k_eq, t_eq = eqs_3_88_3_89(R)
        axis, angle = kin.matrix_to_axis_angle(R)
        assert axis.shape == (3,) and np.ndim(angle) == 0
        assert angle == pytest.approx(t_eq, abs=1e-12)
        np.testing.assert_allclose(axis, k_eq, atol=1e-12)
        np.testing.assert_allclose(axis, k, atol=1e-12)


def test_negative_angles_come_back_positive_about_the_opposite_axis():
    rng = np.random.default_rng(5)
    for k, t in zip(unit_vectors(100, rng), rng.uniform(0.01, np.pi - 0.01, 100), strict=True):
        axis, angle = kin.matrix_to_axis_angle(eq_3_86(k, -t))
        assert angle == pytest.approx(t, abs=1e-13)
        np.testing.assert_allclose(axis, -k, atol=1e-12)


def test_angle_is_in_zero_to_pi_and_reproduces_the_matrix():
    R = Rotation.random(3000, random_state=np.random.default_rng(6)).as_matrix()
    axis, angle = kin.matrix_to_axis_angle(R)
    assert axis.shape == (3000, 3) and angle.shape == (3000,)
    assert np.all(angle >= 0.0) and np.all(angle <= np.pi)
    np.testing.assert_allclose(np.linalg.norm(axis, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(kin.axis_angle_to_matrix(axis, angle), R, atol=1e-14)


def test_identity_gives_angle_zero_about_z():
    axis, angle = kin.matrix_to_axis_angle(np.eye(3))
    assert angle == 0.0
    np.testing.assert_array_equal(axis, [0.0, 0.0, 1.0])


HALF_TURN_AXES = [
    [1, 0, 0],
    [0, 1, 0],
    [0, 0, 1],
    [1, 1, 0],
    [1, -1, 0],
    [0, 1, -1],
    [0, -1, 1],
    [1, 1, 1],
    [-1, 1, 1],
    [1, -2, 3],
    [-3, 0, 4],
    [0, 0, -1],
]


@pytest.mark.parametrize("k", HALF_TURN_AXES)
def test_half_turn_is_exact_with_a_sign_convention(k):
    k = np.asarray(k, float) / np.linalg.norm(k)
    R = half_turn(k)
    axis, angle = kin.matrix_to_axis_angle(R)
    assert angle == pytest.approx(np.pi, abs=1e-15)
    assert first_nonzero_positive(axis)
    np.testing.assert_allclose(np.abs(axis @ k), 1.0, atol=1e-15)  # ±k
    np.testing.assert_allclose(kin.axis_angle_to_matrix(axis, angle), R, atol=1e-15)


def test_random_half_turns():
    rng = np.random.default_rng(7)
    for k in unit_vectors(300, rng):
        # 2kkᵀ − I is exactly symmetric, hence an exact half turn: the sign convention decides
        R = half_turn(k)
        axis, angle = kin.matrix_to_axis_angle(R)
        assert angle == np.pi
        assert first_nonzero_positive(axis)
        np.testing.assert_allclose(axis, k if first_nonzero_positive(k) else -k, atol=1e-14)
        np.testing.assert_allclose(kin.axis_angle_to_matrix(axis, angle), R, atol=1e-14)
        # Eq. 3.86 at θ = π in floating point (sin π ≈ 1.2e-16): ±k, reproduced
        R = kin.axis_angle_to_matrix(k, np.pi)
        axis, angle = kin.matrix_to_axis_angle(R)
        assert angle == pytest.approx(np.pi, abs=1e-15)
        assert abs(axis @ k) == pytest.approx(1.0, abs=1e-14)
        np.testing.assert_allclose(kin.axis_angle_to_matrix(axis, angle), R, atol=1e-14)


@pytest.mark.parametrize("offset", [1e-9, 1e-12, -1e-9, -1e-12])
def test_angles_within_a_hair_of_pi(offset):
    # θ = π − ε about k is θ' = π − |ε| about k; θ = π + ε is π − ε about −k
    rng = np.random.default_rng(8)
    for k in unit_vectors(200, rng):
        R = eq_3_86(k, np.pi - offset)
        axis, angle = kin.matrix_to_axis_angle(R)
        assert angle == pytest.approx(np.pi - abs(offset), abs=1e-14)
        np.testing.assert_allclose(axis, k if offset > 0 else -k, atol=1e-14)
        np.testing.assert_allclose(kin.axis_angle_to_matrix(axis, angle), R, atol=1e-14)


@pytest.mark.parametrize("t", [1e-9, 1e-12, 1e-15])
def test_angles_within_a_hair_of_zero(t):
    rng = np.random.default_rng(9)
    for k in unit_vectors(200, rng):
        R = eq_3_86(k, t)
        axis, angle = kin.matrix_to_axis_angle(R)
        assert 0.0 <= angle <= 1e-8
        assert angle == pytest.approx(t, abs=1e-15)
        np.testing.assert_allclose(kin.axis_angle_to_matrix(axis, angle), R, atol=1e-15)
    # the axis of a small rotation is still found, to the accuracy the matrix entries allow (~eps/θ)
    k = unit_vectors(1, rng)[0]
    axis, _ = kin.matrix_to_axis_angle(eq_3_86(k, 1e-9))
    np.testing.assert_allclose(axis, k, atol=1e-6)


def test_rotation_vector_round_trips():
    rng = np.random.default_rng(10)
    k = unit_vectors(2000, rng)
    t = rng.uniform(0.0, np.pi * (1 - 1e-9), 2000)
    v = k * t[:, None]
    R = kin.rotvec_to_matrix(v)
    np.testing.assert_allclose(R, kin.axis_angle_to_matrix(k, t), atol=1e-15)
    np.testing.assert_allclose(kin.matrix_to_rotvec(R), v, atol=1e-14)
    np.testing.assert_allclose(kin.rotvec_to_matrix(kin.matrix_to_rotvec(R)), R, atol=1e-14)
    np.testing.assert_allclose(kin.rotvec_to_matrix([0.0, 0.0, 0.0]), np.eye(3), atol=0)
    np.testing.assert_allclose(kin.matrix_to_rotvec(np.eye(3)), [0.0, 0.0, 0.0], atol=0)
    # lengths above π come back as the equivalent shorter vector
    w = np.array([0.0, 0.0, 1.5 * np.pi])
    np.testing.assert_allclose(kin.matrix_to_rotvec(kin.rotvec_to_matrix(w)), [0.0, 0.0, -0.5 * np.pi], atol=1e-14)


def sample_rotvecs(rng):
    """Thousands of rotation vectors: uniform angles plus some within 1e-6 … 1e-12 of π and of 0."""
    k = unit_vectors(4000, rng)
    t = rng.uniform(0.0, np.pi, 4000)
    t[:1000] = np.pi - 10.0 ** rng.uniform(-12, -6, 1000)
    t[1000:1500] = 10.0 ** rng.uniform(-12, -6, 500)
    return k * t[:, None]


def test_against_pinocchio_exp3_log3():
    v = sample_rotvecs(np.random.default_rng(11))
    R = kin.rotvec_to_matrix(v)
    mine = kin.matrix_to_rotvec(R)
    np.testing.assert_allclose(mine, v, atol=1e-14)
    for vi, Ri, mi in zip(v, R, mine, strict=True):
        np.testing.assert_allclose(Ri, pin.exp3(vi), atol=1e-14)
        # pin.log3 switches to a series a few mrad below π, good there to ~3e-11 only
        np.testing.assert_allclose(mi, pin.log3(Ri), atol=1e-10)


def test_against_scipy_rotvec():
    v = sample_rotvecs(np.random.default_rng(12))
    R = kin.rotvec_to_matrix(v)
    np.testing.assert_allclose(R, Rotation.from_rotvec(v).as_matrix(), atol=1e-14)
    scipy_v = Rotation.from_matrix(R).as_rotvec()
    mine = kin.matrix_to_rotvec(R)
    np.testing.assert_allclose(mine, scipy_v, atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(mine, axis=1), np.linalg.norm(scipy_v, axis=1), atol=1e-14)
    np.testing.assert_allclose(Rotation.from_rotvec(mine).as_matrix(), R, atol=1e-14)


def test_batches():
    rng = np.random.default_rng(13)
    k, t = unit_vectors(7, rng), rng.uniform(-np.pi, np.pi, 7)
    R = kin.axis_angle_to_matrix(k, t)
    assert R.shape == (7, 3, 3)
    for Ri, ki, ti in zip(R, k, t, strict=True):
        np.testing.assert_allclose(Ri, eq_3_86(ki, ti), atol=1e-15)
    # one axis, many angles
    R_z = kin.axis_angle_to_matrix([0, 0, 2], t)
    np.testing.assert_allclose(R_z, kin.rot_z(t), atol=1e-15)
    axis, angle = kin.matrix_to_axis_angle(R)
    assert axis.shape == (7, 3) and angle.shape == (7,)
    for Ri, ai, gi in zip(R, axis, angle, strict=True):
        a1, g1 = kin.matrix_to_axis_angle(Ri)
        np.testing.assert_allclose(ai, a1, atol=0)
        assert gi == g1
    assert kin.rotvec_to_matrix(k * t[:, None]).shape == (7, 3, 3)
    assert kin.matrix_to_rotvec(R).shape == (7, 3)


@pytest.mark.parametrize("axis", [[0.0, 0.0, 0.0], [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]])
def test_zero_axis_raises(axis):
    with pytest.raises(kin.KinematicsError, match="axis"):
        kin.axis_angle_to_matrix(axis, 0.3)


@pytest.mark.parametrize(
    "axis, angle",
    [([1.0, 0.0], 0.1), ([1.0, np.nan, 0.0], 0.1), ([1.0, 0.0, 0.0], np.inf), (np.ones((2, 3)), np.ones(3))],
)
def test_bad_axis_angle_raises(axis, angle):
    with pytest.raises(kin.KinematicsError):
        kin.axis_angle_to_matrix(axis, angle)


@pytest.mark.parametrize("bad", [np.diag([1.0, -1.0, 1.0]), 2.0 * np.eye(3), np.eye(2)])
def test_non_rotations_raise(bad):
    with pytest.raises(kin.KinematicsError):
        kin.matrix_to_axis_angle(bad)
    with pytest.raises(kin.KinematicsError):
        kin.matrix_to_rotvec(bad)


@pytest.mark.parametrize("rot, axis", [(kin.rot_x, 0), (kin.rot_y, 1), (kin.rot_z, 2)])
def test_half_turns_about_coordinate_axes_are_canonical_under_rounding(rot, axis):
    """rot(−π) carries sin(−π) = −1.2e-16: still angle π and the axis whose first non-zero entry is positive."""
    for angle in (np.pi, -np.pi):
        k, theta = kin.matrix_to_axis_angle(rot(angle))
        assert theta == np.pi
        np.testing.assert_array_equal(k, np.eye(3)[axis])
    k, theta = kin.quat_to_axis_angle([6e-17, *-np.eye(3)[axis]])
    assert theta == np.pi
    np.testing.assert_array_equal(k, np.eye(3)[axis])
