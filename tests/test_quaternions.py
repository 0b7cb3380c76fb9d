"""Quaternions ``[w, x, y, z]`` (chapter §3.3.4, Eqs. 3.90–3.102) against the chapter's
equations written out, Pinocchio and scipy.

Pinocchio's ``coeffs()`` and scipy's default ``as_quat()`` store ``[x, y, z, w]``; the
conversions to scalar-first happen here, at the boundary.
"""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

import kinematics as kin

N = 2000
ONE, I, J, K = np.eye(4)


def unit_quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def unit_vectors(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def eq_3_98(q, n):
    """The Hamilton product exactly as Eq. 3.98 prints it, one quaternion pair at a time."""
    q0, q1, q2, q3 = q
    n0, n1, n2, n3 = n
    return np.array(
        [
            q0 * n0 - q1 * n1 - q2 * n2 - q3 * n3,
            q0 * n1 + q1 * n0 + q2 * n3 - q3 * n2,
            q0 * n2 + q2 * n0 + q3 * n1 - q1 * n3,
            q0 * n3 + q3 * n0 + q1 * n2 - q2 * n1,
        ]
    )


def eq_3_97(q):
    """Rotation matrix of a unit quaternion, Eq. 3.97 entry by entry."""
    q0, q1, q2, q3 = q
    return np.array(
        [
            [2 * (q0**2 + q1**2) - 1, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q1 * q2 + q0 * q3), 2 * (q0**2 + q2**2) - 1, 2 * (q2 * q3 - q0 * q1)],
            [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 2 * (q0**2 + q3**2) - 1],
        ]
    )


def eqs_3_95_3_96(R):
    """Quaternion of R by Eqs. 3.95–3.96 (divides by 4 q0: only valid away from half turns)."""
    q0 = 0.5 * np.sqrt(1.0 + R[0, 0] + R[1, 1] + R[2, 2])
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (4.0 * q0)
    return np.concatenate([[q0], v])


def sign_free_distance(a, b):
    """Distance between quaternions up to sign (q and −q are one rotation): shape a.shape[:-1]."""
    return np.minimum(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))


def assert_canonical(q):
    q = np.atleast_2d(q)
    assert (q[:, 0] >= 0.0).all()
    lead = q[np.arange(len(q)), np.argmax(q != 0.0, axis=1)]
    assert (lead > 0.0).all()


def rotation_angle(a, b):
    """Angle [rad] of the rotation that takes unit quaternion a to b, in [0, π]."""
    rel = kin.quat_multiply(kin.quat_conjugate(a), b)
    return 2.0 * np.arctan2(np.linalg.norm(rel[..., 1:], axis=-1), np.abs(rel[..., 0]))


def from_pin(quaternion):
    x, y, z, w = quaternion.coeffs()
    return np.array([w, x, y, z])


# --- the algebra (Eqs. 3.90, 3.98) ---------------------------------------------------------


def test_multiply_is_eq_3_98_for_any_quaternions():
    rng = np.random.default_rng(0)
    q, n = rng.normal(scale=3.0, size=(2, 200, 4))
    expected = np.array([eq_3_98(a, b) for a, b in zip(q, n, strict=True)])
    np.testing.assert_allclose(kin.quat_multiply(q, n), expected, rtol=0, atol=1e-13)
    np.testing.assert_allclose(kin.quat_multiply(q[0], n[0]), expected[0], rtol=0, atol=1e-13)


def test_multiply_is_the_scalar_vector_product():
    """(q0, q⃗)(n0, n⃗) = (q0 n0 − q⃗·n⃗, q0 n⃗ + n0 q⃗ + q⃗ × n⃗), an independent form of Eq. 3.98."""
    rng = np.random.default_rng(1)
    q, n = rng.normal(size=(2, 500, 4))
    scalar = q[:, 0] * n[:, 0] - np.sum(q[:, 1:] * n[:, 1:], axis=1)
    vector = q[:, :1] * n[:, 1:] + n[:, :1] * q[:, 1:] + np.cross(q[:, 1:], n[:, 1:])
    np.testing.assert_allclose(kin.quat_multiply(q, n), np.column_stack([scalar, vector]), atol=1e-13)


@pytest.mark.parametrize(
    "a, b, product",
    [
        (I, I, -ONE), (J, J, -ONE), (K, K, -ONE),
        (I, J, K), (J, K, I), (K, I, J),
        (J, I, -K), (K, J, -I), (I, K, -J),
        (ONE, I, I), (J, ONE, J),
    ],
)
def test_multiplication_table_of_i_j_k(a, b, product):
    np.testing.assert_array_equal(kin.quat_multiply(a, b), product)


def test_ijk_is_minus_one():
    np.testing.assert_array_equal(kin.quat_multiply(kin.quat_multiply(I, J), K), -ONE)


def test_multiply_is_associative_and_distributive():
    rng = np.random.default_rng(2)
    a, b, c = rng.normal(size=(3, 500, 4))
    mul = kin.quat_multiply
    np.testing.assert_allclose(mul(mul(a, b), c), mul(a, mul(b, c)), atol=1e-12)
    np.testing.assert_allclose(mul(a, b + c), mul(a, b) + mul(a, c), atol=1e-12)
    np.testing.assert_allclose(mul(a + b, c), mul(a, c) + mul(b, c), atol=1e-12)


def test_multiply_is_not_commutative():
    """q n − n q = (0, 2 q⃗ × n⃗): non-zero unless the vector parts are parallel."""
    rng = np.random.default_rng(3)
    q, n = rng.normal(size=(2, 500, 4))
    commutator = kin.quat_multiply(q, n) - kin.quat_multiply(n, q)
    np.testing.assert_allclose(commutator[:, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(commutator[:, 1:], 2.0 * np.cross(q[:, 1:], n[:, 1:]), atol=1e-12)
    assert (np.linalg.norm(commutator, axis=1) > 1e-6).all()


def test_composition_eq_3_99_matches_matrix_products():
    rng = np.random.default_rng(4)
    q1, q2 = unit_quats(rng, N), unit_quats(rng, N)
    R12 = kin.quat_to_matrix(kin.quat_multiply(q1, q2))
    np.testing.assert_allclose(R12, kin.quat_to_matrix(q1) @ kin.quat_to_matrix(q2), atol=1e-13)


def test_conjugate_and_norm_eq_3_100():
    rng = np.random.default_rng(5)
    q = rng.normal(scale=2.0, size=(300, 4))
    conj = kin.quat_conjugate(q)
    np.testing.assert_array_equal(conj, np.column_stack([q[:, 0], -q[:, 1:]]))
    norm2 = np.sum(q**2, axis=1)
    for product in (kin.quat_multiply(q, conj), kin.quat_multiply(conj, q)):
        np.testing.assert_allclose(product[:, 0], norm2, rtol=1e-13)
        np.testing.assert_allclose(product[:, 1:], 0.0, atol=1e-12)


def test_inverse_eq_3_101_also_for_non_unit_quaternions():
    rng = np.random.default_rng(6)
    q = rng.normal(scale=5.0, size=(300, 4))
    inv = kin.quat_inverse(q)
    np.testing.assert_allclose(inv, kin.quat_conjugate(q) / np.sum(q**2, axis=1, keepdims=True), rtol=1e-14)
    for product in (kin.quat_multiply(q, inv), kin.quat_multiply(inv, q)):
        np.testing.assert_allclose(product, np.tile(ONE, (300, 1)), atol=1e-13)


@pytest.mark.parametrize("q", [np.zeros(4), [[1.0, 0, 0, 0], [0, 0, 0, 0]]])
def test_zero_quaternion_has_no_inverse(q):
    with pytest.raises(kin.KinematicsError, match="q"):
        kin.quat_inverse(q)


# --- rotating points (Eq. 3.102) -------------------------------------------------------------


def test_rotate_is_q_times_pure_p_times_q_inverse():
    rng = np.random.default_rng(7)
    q, p = unit_quats(rng, N), rng.normal(size=(N, 3))
    pure = np.column_stack([np.zeros(N), p])
    sandwich = kin.quat_multiply(kin.quat_multiply(q, pure), kin.quat_inverse(q))
    np.testing.assert_allclose(sandwich[:, 0], 0.0, atol=1e-13)
    np.testing.assert_allclose(kin.quat_rotate(q, p), sandwich[:, 1:], atol=1e-13)
    np.testing.assert_allclose(kin.quat_rotate(q, p), np.einsum("nij,nj->ni", kin.quat_to_matrix(q), p), atol=1e-13)


@pytest.mark.parametrize("q_shape, p_shape", [((4,), (3,)), ((4,), (5, 3)), ((5, 4), (3,)), ((5, 4), (5, 3))])
def test_rotate_batches(q_shape, p_shape):
    rng = np.random.default_rng(8)
    q = unit_quats(rng, 5)
    q = q if q_shape == (5, 4) else q[0]
    p = rng.normal(size=p_shape)
    expected = np.einsum("...ij,...j->...i", kin.quat_to_matrix(q), p)
    result = kin.quat_rotate(q, p)
    assert result.shape == expected.shape == (*np.broadcast_shapes(q_shape[:-1], p_shape[:-1]), 3)
    np.testing.assert_allclose(result, expected, atol=1e-13)


def test_eq_3_102_as_printed_is_not_a_rotation():
    """Misprint: Eq. 3.102 stacks p with a trailing 1, i.e. [x, y, z, 1] in the order of Eq. 3.92.

    That quaternion has scalar part x and vector part (y, z, 1); conjugating it by Q keeps x
    and rotates (y, z, 1), so the first three entries are not R p and their length changes.
    The pure quaternion (0, p) is what gives the rotation.
    """
    rng = np.random.default_rng(9)
    q, p = unit_quats(rng, 200), rng.normal(size=(200, 3))
    printed = np.column_stack([p, np.ones(200)])
    out = kin.quat_multiply(kin.quat_multiply(q, printed), kin.quat_inverse(q))[:, :3]
    Rp = np.einsum("nij,nj->ni", kin.quat_to_matrix(q), p)
    assert (np.linalg.norm(out - Rp, axis=1) > 1e-3).all()
    np.testing.assert_allclose(out[:, 0], p[:, 0], atol=1e-13)  # the "x'" read off is just x
    assert not np.allclose(np.linalg.norm(out, axis=1), np.linalg.norm(p, axis=1))


def test_a_real_part_passes_through_the_sandwich_unchanged():
    """Q (s, p) Q⁻¹ = (s, R p) for any real s: only the vector part is rotated, so reading the
    appended 1 as a scalar part, (1, p), is harmless, while its place in the printed vector is not."""
    rng = np.random.default_rng(10)
    q, p, s = unit_quats(rng, 200), rng.normal(size=(200, 3)), rng.normal(size=200)
    out = kin.quat_multiply(kin.quat_multiply(q, np.column_stack([s, p])), kin.quat_inverse(q))
    np.testing.assert_allclose(out[:, 0], s, atol=1e-13)
    np.testing.assert_allclose(out[:, 1:], kin.quat_rotate(q, p), atol=1e-13)


# --- quaternions and matrices (Eqs. 3.95–3.97) -----------------------------------------------


def test_to_matrix_is_eq_3_97():
    rng = np.random.default_rng(11)
    q = unit_quats(rng, 300)
    np.testing.assert_allclose(kin.quat_to_matrix(q), np.array([eq_3_97(a) for a in q]), atol=1e-15)
    np.testing.assert_allclose(kin.quat_to_matrix(q[0]), eq_3_97(q[0]), atol=1e-15)


def test_double_cover_q_and_minus_q_give_the_same_matrix():
    rng = np.random.default_rng(12)
    q = unit_quats(rng, N)
    np.testing.assert_array_equal(kin.quat_to_matrix(q), kin.quat_to_matrix(-q))
    np.testing.assert_allclose(kin.matrix_to_quat(kin.quat_to_matrix(-q)), kin.quat_canonical(q), atol=1e-14)


def test_from_matrix_is_eqs_3_95_3_96_away_from_half_turns():
    rng = np.random.default_rng(13)
    R = Rotation.random(N, random_state=rng).as_matrix()
    keep = 0.5 * np.sqrt(1.0 + np.trace(R, axis1=1, axis2=2)) > 0.1
    expected = np.array([eqs_3_95_3_96(m) for m in R[keep]])
    np.testing.assert_allclose(kin.matrix_to_quat(R[keep]), expected, atol=1e-13)


def half_turn_matrix(k):
    """R = 2 k kᵀ − I: Rodrigues' formula (Eq. 3.86) at θ = π."""
    return 2.0 * np.einsum("...i,...j->...ij", k, k) - np.eye(3)


def test_from_matrix_is_exact_for_half_turns_about_random_axes():
    rng = np.random.default_rng(14)
    k = unit_vectors(rng, N)
    q = kin.matrix_to_quat(half_turn_matrix(k))
    expected = np.column_stack([np.zeros(N), k])
    assert sign_free_distance(q, expected).max() < 1e-14
    assert_canonical(q)


@pytest.mark.parametrize("rot, axis", [(kin.rot_x, 0), (kin.rot_y, 1), (kin.rot_z, 2)])
def test_from_matrix_half_turn_about_coordinate_axes(rot, axis):
    expected = np.zeros(4)
    expected[1 + axis] = 1.0
    for angle in (np.pi, -np.pi):
        q = kin.matrix_to_quat(rot(angle))
        # rot(±π) carries sin(±π) = ±1.2e-16, so q0 is a tiny ±6e-17 and fixes the sign
        assert sign_free_distance(q, expected) < 1e-15
        assert_canonical(q)


def test_from_matrix_within_1e_9_of_a_half_turn():
    """1 + trace R ≈ 4 cos²(θ/2) ≈ 1e-18 there: Eq. 3.95 drowns in rounding, the result must not."""
    rng = np.random.default_rng(15)
    k = unit_vectors(rng, 500)
    theta = np.pi + rng.uniform(-1e-9, 1e-9, size=500)
    R = Rotation.from_rotvec(k * theta[:, None]).as_matrix()
    expected = np.column_stack([np.cos(theta / 2), np.sin(theta / 2)[:, None] * k])
    q = kin.matrix_to_quat(R)
    assert sign_free_distance(q, expected).max() < 1e-13
    assert_canonical(q)


def test_conversions_return_canonical_quaternions():
    rng = np.random.default_rng(16)
    q = unit_quats(rng, N)
    R = kin.quat_to_matrix(q)
    assert_canonical(kin.matrix_to_quat(R))
    assert_canonical(kin.axis_angle_to_quat(unit_vectors(rng, N), rng.uniform(-10, 10, N)))
    assert_canonical(kin.quat_slerp(q, q[::-1], rng.uniform(0, 1, N)))
    assert_canonical(kin.quat_canonical(q))
    np.testing.assert_allclose(kin.quat_to_matrix(kin.matrix_to_quat(R)), R, atol=1e-14)


def test_canonical_with_zero_scalar_part_makes_first_non_zero_positive():
    q = np.array([[0.0, -0.6, 0.8, 0.0], [0.0, 0.0, -1.0, 0.0], [-0.0, 0.0, 0.0, -1.0]])
    np.testing.assert_array_equal(kin.quat_canonical(q), -q)


# --- axis-angle (Eqs. 3.93–3.94) -------------------------------------------------------------


def test_axis_angle_to_quat_is_eq_3_93():
    rng = np.random.default_rng(17)
    k, theta = unit_vectors(rng, N), rng.uniform(0, np.pi, N)
    expected = np.column_stack([np.cos(theta / 2), np.sin(theta / 2)[:, None] * k])
    np.testing.assert_allclose(kin.axis_angle_to_quat(k, theta), expected, atol=1e-15)
    # an unnormalised axis is normalised first
    np.testing.assert_allclose(kin.axis_angle_to_quat(3.0 * k, theta), expected, atol=1e-15)


def test_axis_angle_to_quat_matches_rodrigues():
    rng = np.random.default_rng(18)
    k, theta = unit_vectors(rng, N), rng.uniform(-2 * np.pi, 2 * np.pi, N)
    R = kin.quat_to_matrix(kin.axis_angle_to_quat(k, theta))
    np.testing.assert_allclose(R, kin.axis_angle_to_matrix(k, theta), atol=1e-14)


def test_quat_to_axis_angle_is_eq_3_94():
    rng = np.random.default_rng(19)
    q = kin.quat_canonical(unit_quats(rng, N))
    q = q[q[:, 0] < 0.99]  # Eq. 3.94's axis divides by sqrt(1 − q0²)
    axis, angle = kin.quat_to_axis_angle(q)
    np.testing.assert_allclose(angle, 2.0 * np.arccos(q[:, 0]), atol=1e-13)
    np.testing.assert_allclose(axis, q[:, 1:] / np.sqrt(1.0 - q[:, :1] ** 2), atol=1e-13)


def test_quat_to_axis_angle_range_and_identity():
    rng = np.random.default_rng(20)
    q = unit_quats(rng, N)
    axis, angle = kin.quat_to_axis_angle(q)
    assert ((angle >= 0) & (angle <= np.pi)).all()
    np.testing.assert_allclose(np.linalg.norm(axis, axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(kin.axis_angle_to_quat(axis, angle), kin.quat_canonical(q), atol=1e-14)
    for identity in (ONE, -ONE):
        axis, angle = kin.quat_to_axis_angle(identity)
        np.testing.assert_array_equal(axis, [0.0, 0.0, 1.0])
        assert angle == 0.0


def test_quat_to_axis_angle_near_zero_and_half_turn():
    """The arccosine of Eq. 3.94 loses half the digits near θ = 0 and π; the result must not."""
    rng = np.random.default_rng(21)
    k = unit_vectors(rng, 200)
    for theta in (1e-9, 1e-5, np.pi - 1e-9, np.pi):
        q = np.column_stack([np.full(200, np.cos(theta / 2)), np.sin(theta / 2) * k])
        axis, angle = kin.quat_to_axis_angle(q)
        np.testing.assert_allclose(angle, theta, rtol=1e-12)
        assert sign_free_distance(axis, k).max() < 1e-12


# --- cross-checks against Pinocchio and scipy ------------------------------------------------


def random_rotations(rng, n):
    """Random rotations with half turns and the identity mixed in."""
    R = Rotation.random(n, random_state=rng).as_matrix()
    R[: n // 10] = half_turn_matrix(unit_vectors(rng, n // 10))
    R[n // 10] = np.eye(3)
    return R


def test_matrix_to_quat_matches_pinocchio():
    rng = np.random.default_rng(22)
    R = random_rotations(rng, N)
    expected = np.array([from_pin(pin.Quaternion(m)) for m in R])
    assert sign_free_distance(kin.matrix_to_quat(R), expected).max() < 1e-14


def test_quat_to_matrix_and_product_match_pinocchio():
    rng = np.random.default_rng(23)
    q, n = unit_quats(rng, N), unit_quats(rng, N)
    pin_q = [pin.Quaternion(*a) for a in q]  # this constructor takes (w, x, y, z)
    pin_n = [pin.Quaternion(*a) for a in n]
    np.testing.assert_allclose(kin.quat_to_matrix(q), np.array([a.toRotationMatrix() for a in pin_q]), atol=1e-14)
    pin_products = np.array([from_pin(a * b) for a, b in zip(pin_q, pin_n, strict=True)])
    np.testing.assert_allclose(kin.quat_multiply(q, n), pin_products, atol=1e-14)


def test_conversions_match_scipy():
    rng = np.random.default_rng(24)
    R = random_rotations(rng, N)
    expected = Rotation.from_matrix(R).as_quat(scalar_first=True)
    assert sign_free_distance(kin.matrix_to_quat(R), expected).max() < 1e-14
    q = unit_quats(rng, N)
    np.testing.assert_allclose(kin.quat_to_matrix(q), Rotation.from_quat(q, scalar_first=True).as_matrix(), atol=1e-14)
    p = rng.normal(size=(N, 3))
    np.testing.assert_allclose(kin.quat_rotate(q, p), Rotation.from_quat(q, scalar_first=True).apply(p), atol=1e-13)


# --- slerp -----------------------------------------------------------------------------------


def test_slerp_endpoints():
    rng = np.random.default_rng(25)
    q0, q1 = unit_quats(rng, 500), unit_quats(rng, 500)
    np.testing.assert_allclose(kin.quat_slerp(q0, q1, 0.0), kin.quat_canonical(q0), atol=1e-14)
    np.testing.assert_allclose(kin.quat_slerp(q0, q1, 1.0), kin.quat_canonical(q1), atol=1e-14)


def test_slerp_takes_the_shortest_arc():
    rng = np.random.default_rng(26)
    q0, q1 = unit_quats(rng, 500), unit_quats(rng, 500)
    t = rng.uniform(0, 1, 500)
    np.testing.assert_allclose(kin.quat_slerp(q0, q1, t), kin.quat_slerp(q0, -q1, t), atol=1e-14)
    np.testing.assert_allclose(kin.quat_slerp(q0, q1, t), kin.quat_slerp(-q0, q1, t), atol=1e-14)
    # the rotation travelled is t times the full angle between the ends, which is at most π
    total = rotation_angle(q0, q1)
    assert (total <= np.pi + 1e-12).all()
    np.testing.assert_allclose(rotation_angle(q0, kin.quat_slerp(q0, q1, t)), t * total, atol=1e-12)


def test_slerp_has_constant_angular_speed_about_a_fixed_axis():
    rng = np.random.default_rng(27)
    q0, q1 = unit_quats(rng, 2)
    path = kin.quat_slerp(q0, q1, np.linspace(0.0, 1.0, 41))
    steps = rotation_angle(path[:-1], path[1:])
    np.testing.assert_allclose(steps, rotation_angle(q0, q1) / 40, rtol=1e-9)
    # each step is the same rotation, taken in the current frame
    step_q = kin.quat_multiply(kin.quat_conjugate(path[:-1]), path[1:])
    assert sign_free_distance(step_q, step_q[0]).max() < 1e-12


def test_slerp_matches_scipy():
    rng = np.random.default_rng(28)
    t = np.linspace(0.0, 1.0, 11)
    for q0, q1 in zip(unit_quats(rng, 100), unit_quats(rng, 100), strict=True):
        expected = Slerp([0.0, 1.0], Rotation.from_quat([q0, q1], scalar_first=True))(t).as_matrix()
        np.testing.assert_allclose(kin.quat_to_matrix(kin.quat_slerp(q0, q1, t)), expected, atol=1e-12)


@pytest.mark.parametrize("gap", [0.0, 1e-15, 1e-12, 1e-8])
def test_slerp_of_nearly_equal_quaternions(gap):
    rng = np.random.default_rng(29)
    q0 = unit_quats(rng, 50)
    q1 = q0 + gap * rng.normal(size=(50, 4))
    q1 /= np.linalg.norm(q1, axis=1, keepdims=True)
    for t in (0.0, 0.3, 1.0):
        q = kin.quat_slerp(q0, q1, t)
        assert np.isfinite(q).all()
        assert (sign_free_distance(q, q0) <= sign_free_distance(q1, q0) + 1e-15).all()


def test_slerp_between_a_quaternion_and_its_negative_stays_put():
    q0 = unit_quats(np.random.default_rng(30), 1)[0]
    path = kin.quat_slerp(q0, -q0, np.linspace(0, 1, 5))
    np.testing.assert_allclose(path, np.tile(kin.quat_canonical(q0), (5, 1)), atol=1e-15)


def test_slerp_broadcasting():
    rng = np.random.default_rng(31)
    q0, q1 = unit_quats(rng, 2)
    t = np.linspace(0.0, 1.0, 7)
    path = kin.quat_slerp(q0, q1, t)
    assert path.shape == (7, 4)
    np.testing.assert_allclose(path[3], kin.quat_slerp(q0, q1, t[3]), atol=1e-15)
    assert kin.quat_slerp(q0, q1, 0.5).shape == (4,)
    Q0, Q1 = unit_quats(rng, 7), unit_quats(rng, 7)
    batch = kin.quat_slerp(Q0, Q1, t)
    assert batch.shape == (7, 4)
    np.testing.assert_allclose(batch[2], kin.quat_slerp(Q0[2], Q1[2], t[2]), atol=1e-15)
    assert kin.quat_slerp(Q0, Q1, 0.25).shape == (7, 4)


@pytest.mark.parametrize("t", [-0.1, 1.1, -1e-12, [0.0, 0.5, 2.0], np.nan, np.inf])
def test_slerp_rejects_t_outside_0_1(t):
    with pytest.raises(kin.KinematicsError, match=r"\bt\b"):
        kin.quat_slerp(ONE, I, t)


# --- unit-norm tolerance ---------------------------------------------------------------------

CONVERSIONS = {
    "quat_to_matrix": lambda q: kin.quat_to_matrix(q),
    "quat_rotate": lambda q: kin.quat_rotate(q, [1.0, 2.0, 3.0]),
    "quat_to_axis_angle": lambda q: kin.quat_to_axis_angle(q)[0],
    "quat_canonical": lambda q: kin.quat_canonical(q),
    "quat_slerp q0": lambda q: kin.quat_slerp(q, ONE, 0.5),
    "quat_slerp q1": lambda q: kin.quat_slerp(ONE, q, 0.5),
}


@pytest.mark.parametrize("name", CONVERSIONS)
@pytest.mark.parametrize("scale", [1 + 2e-6, 1 - 2e-6, 1.1, 0.0])
def test_conversions_reject_non_unit_quaternions(name, scale):
    q = np.array([0.5, 0.5, -0.5, 0.5]) * scale
    with pytest.raises(kin.KinematicsError, match="unit quaternion"):
        CONVERSIONS[name](q)


@pytest.mark.parametrize("name", CONVERSIONS)
@pytest.mark.parametrize("scale", [1 + 5e-7, 1 - 5e-7])
def test_conversions_normalise_quaternions_within_1e_6(name, scale):
    q = np.array([0.5, 0.5, -0.5, 0.5])
    np.testing.assert_allclose(CONVERSIONS[name](q * scale), CONVERSIONS[name](q), atol=1e-14)


def test_nearly_unit_quaternion_gives_an_exact_rotation():
    q = np.array([0.5, 0.5, -0.5, 0.5]) * (1 + 9e-7)
    assert kin.is_rotation_matrix(kin.quat_to_matrix(q), tol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(kin.quat_canonical(q)), 1.0, rtol=1e-15)


# --- properties ------------------------------------------------------------------------------

component = st.floats(-1.0, 1.0, allow_nan=False)
raw_quaternions = st.tuples(component, component, component, component).map(np.array)
quaternions = raw_quaternions.filter(lambda q: np.linalg.norm(q) > 1e-3).map(lambda q: q / np.linalg.norm(q))
points = st.tuples(*[st.floats(-10.0, 10.0, allow_nan=False)] * 3).map(np.array)


@settings(max_examples=200, deadline=None)
@given(quaternions)
def test_property_matrix_round_trip(q):
    back = kin.matrix_to_quat(kin.quat_to_matrix(q))
    assert sign_free_distance(back, q) < 1e-12
    assert_canonical(back)


@settings(max_examples=200, deadline=None)
@given(quaternions, quaternions, points)
def test_property_composition_and_rotation(q, n, p):
    np.testing.assert_allclose(
        kin.quat_rotate(kin.quat_multiply(q, n), p), kin.quat_rotate(q, kin.quat_rotate(n, p)), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.norm(kin.quat_rotate(q, p)), np.linalg.norm(p), atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(raw_quaternions.filter(lambda q: np.linalg.norm(q) > 1e-3))
def test_property_inverse(q):
    np.testing.assert_allclose(kin.quat_multiply(q, kin.quat_inverse(q)), ONE, atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(quaternions, quaternions, st.floats(0.0, 1.0))
def test_property_slerp_is_unit_and_splits_the_angle(q0, q1, t):
    q = kin.quat_slerp(q0, q1, t)
    np.testing.assert_allclose(np.linalg.norm(q), 1.0, rtol=1e-14)
    total = rotation_angle(q0, q1)
    np.testing.assert_allclose(rotation_angle(q0, q), t * total, atol=1e-9)
    np.testing.assert_allclose(rotation_angle(q, q1), (1 - t) * total, atol=1e-9)


@pytest.mark.parametrize("rot, axis", [(kin.rot_x, 0), (kin.rot_y, 1), (kin.rot_z, 2)])
def test_half_turns_are_canonical_under_rounding(rot, axis):
    """rot(π) and rot(−π) differ only by the sign of sin(±π) ≈ ±1.2e-16: one half turn, one answer."""
    expected = np.zeros(4)
    expected[1 + axis] = 1.0
    for angle in (np.pi, -np.pi):
        q = kin.matrix_to_quat(rot(angle))
        assert q[0] == 0.0
        np.testing.assert_allclose(q, expected, atol=1e-16)
    np.testing.assert_array_equal(kin.matrix_to_quat(rot(np.pi)), kin.matrix_to_quat(rot(-np.pi)))
    # the same through the other canonicalising conversions
    for q in (kin.axis_angle_to_quat(np.eye(3)[axis], -np.pi), kin.quat_canonical([6e-17, *-np.eye(3)[axis]])):
        assert q[0] == 0.0
        np.testing.assert_allclose(q, expected, atol=1e-16)


# -- quat_angle and scalar-last storage --------------------------------------------------------------


def test_quat_angle_is_scipys_magnitude_of_the_relative_rotation():
    rng = np.random.default_rng(40)
    q0, q1 = unit_quats(rng, N), unit_quats(rng, N)
    relative = Rotation.from_quat(q1[:, [1, 2, 3, 0]]) * Rotation.from_quat(q0[:, [1, 2, 3, 0]]).inv()
    angle = kin.quat_angle(q0, q1)
    assert angle.shape == (N,)
    np.testing.assert_allclose(angle, relative.magnitude(), rtol=0, atol=1e-13)
    np.testing.assert_allclose(kin.quat_angle(q1, q0), angle, rtol=0, atol=1e-15)  # symmetric
    np.testing.assert_allclose(kin.quat_angle(q0, -q1), angle, rtol=0, atol=1e-15)  # q and −q: one rotation
    assert ((angle >= 0.0) & (angle <= np.pi)).all()


@pytest.mark.parametrize("theta", [1e-15, 1e-12, 1e-9, 1e-8, 1e-6, 1e-3])
def test_quat_angle_keeps_full_relative_accuracy_for_tiny_angles(theta):
    """Against the identity the exact answer is known; 2 arccos(q0 · q1) returns 0 below ~1e-8 rad."""
    rng = np.random.default_rng(41)
    for axis in unit_vectors(rng, 50):
        q = kin.axis_angle_to_quat(axis, theta)
        assert kin.quat_angle(ONE, q) == pytest.approx(theta, rel=1e-14)
        assert kin.quat_angle(q, ONE) == pytest.approx(theta, rel=1e-14)
    if theta < 1e-8:
        assert 2 * np.arccos(min(1.0, float(ONE @ q))) == 0.0  # the formula this replaces
    # between two general orientations the answer is as good as the inputs' rounding (~1e-16 rad)
    for q0, axis in zip(unit_quats(rng, 50), unit_vectors(rng, 50), strict=True):
        q1 = kin.quat_multiply(q0, kin.axis_angle_to_quat(axis, theta))
        assert abs(kin.quat_angle(q0, q1) - theta) < 1e-15


def test_quat_angle_of_half_turns_and_of_equal_rotations():
    assert kin.quat_angle(ONE, I) == pytest.approx(np.pi, abs=1e-15)
    assert kin.quat_angle(J, K) == pytest.approx(np.pi, abs=1e-15)
    assert kin.quat_angle(I, -I) == 0.0 and kin.quat_angle(ONE, ONE) == 0.0
    assert isinstance(kin.quat_angle(ONE, I), float)


def test_scalar_last_storage_is_scipys_and_pinocchios():
    rng = np.random.default_rng(42)
    q = unit_quats(rng, 200)
    xyzw = kin.quat_to_xyzw(q)
    np.testing.assert_allclose(Rotation.from_quat(xyzw).as_matrix(), kin.quat_to_matrix(q), atol=1e-14)
    for one, stored in zip(q[:50], xyzw[:50], strict=True):
        np.testing.assert_allclose(pin.Quaternion(stored).toRotationMatrix(), kin.quat_to_matrix(one), atol=1e-14)
        np.testing.assert_array_equal(pin.Quaternion(stored).coeffs(), stored)  # coeffs() is [x, y, z, w]
    R = Rotation.random(50, random_state=43)
    np.testing.assert_allclose(kin.quat_canonical(kin.quat_from_xyzw(R.as_quat())), kin.matrix_to_quat(R.as_matrix()),
                               atol=1e-14)
    np.testing.assert_array_equal(kin.quat_from_xyzw(xyzw), q)
    np.testing.assert_array_equal(kin.quat_to_xyzw([1.0, 2.0, 3.0, 4.0]), [2.0, 3.0, 4.0, 1.0])  # no normalising
    np.testing.assert_array_equal(kin.quat_from_xyzw([2.0, 3.0, 4.0, 1.0]), [1.0, 2.0, 3.0, 4.0])


@pytest.mark.parametrize("q", [[-1.0, 0.0, 0.0, 0.0], [-1.0, -0.0, 0.0, -0.0], [0.0, -1.0, 0.0, 0.0]])
def test_canonical_quaternions_have_no_negative_zeros(q):
    canonical = kin.quat_canonical(q)
    assert not np.signbit(canonical[canonical == 0.0]).any()  # [1, 0, 0, 0] prints as such, not [1, -0, -0, -0]
    np.testing.assert_array_equal(np.abs(canonical), np.abs(q))
