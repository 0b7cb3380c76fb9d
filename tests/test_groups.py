"""Rotations as groups (chapter §3.4.1, Eqs. 3.103–3.106) and the representation-properties
table of §3.4, checked where a property can be checked by computation."""

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import kinematics as kin

N = 1000


def random_rotations(rng, n):
    return Rotation.random(n, random_state=rng).as_matrix()


def random_transforms(rng, n):
    return kin.make_transform(random_rotations(rng, n), rng.normal(scale=2.0, size=(n, 3)))


def is_rotation_2d(R, tol=1e-12):
    eye = np.eye(2)
    ortho = np.abs(np.swapaxes(R, -1, -2) @ R - eye).max(axis=(-2, -1))
    return (ortho <= tol) & (np.abs(np.linalg.det(R) - 1.0) <= tol)


def transposed(R):
    return np.swapaxes(R, -1, -2)


# --- SO(3) -----------------------------------------------------------------------------------


def test_so3_closure_identity_inverse_associativity():
    rng = np.random.default_rng(0)
    A, B, C = (random_rotations(rng, N) for _ in range(3))
    eye = np.tile(np.eye(3), (N, 1, 1))
    assert kin.is_rotation_matrix(A @ B).all()
    assert kin.is_rotation_matrix(A @ B @ C @ A @ B @ C).all()
    np.testing.assert_array_equal(eye @ A, A)
    np.testing.assert_array_equal(A @ eye, A)
    np.testing.assert_allclose(A @ transposed(A), eye, atol=1e-14)
    np.testing.assert_allclose(transposed(A) @ A, eye, atol=1e-14)
    assert kin.is_rotation_matrix(transposed(A)).all()
    np.testing.assert_allclose((A @ B) @ C, A @ (B @ C), atol=1e-14)


def test_so3_is_not_abelian():
    rng = np.random.default_rng(1)
    A, B = random_rotations(rng, N), random_rotations(rng, N)
    gap = np.abs(A @ B - B @ A).max(axis=(1, 2))
    assert (gap > 1e-6).mean() > 0.99
    assert not np.allclose(kin.rot_x(0.5) @ kin.rot_y(0.5), kin.rot_y(0.5) @ kin.rot_x(0.5))


@pytest.mark.parametrize("rot", [kin.rot_x, kin.rot_y, kin.rot_z])
def test_rotations_about_one_coordinate_axis_commute(rot):
    rng = np.random.default_rng(2)
    a, b = rng.uniform(-np.pi, np.pi, size=(2, N))
    np.testing.assert_allclose(rot(a) @ rot(b), rot(b) @ rot(a), atol=1e-15)
    np.testing.assert_allclose(rot(a) @ rot(b), rot(a + b), atol=1e-14)


def test_rotations_about_any_shared_axis_commute():
    rng = np.random.default_rng(3)
    k = rng.normal(size=(N, 3))
    a, b = rng.uniform(-np.pi, np.pi, size=(2, N))
    Ra, Rb = kin.axis_angle_to_matrix(k, a), kin.axis_angle_to_matrix(k, b)
    np.testing.assert_allclose(Ra @ Rb, Rb @ Ra, atol=1e-14)
    np.testing.assert_allclose(Ra @ Rb, kin.axis_angle_to_matrix(k, a + b), atol=1e-14)


# --- SO(2) (Eqs. 3.103–3.106) ----------------------------------------------------------------


def test_so2_closure_identity_inverse_associativity():
    rng = np.random.default_rng(4)
    a, b, c = rng.uniform(-10, 10, size=(3, N))
    A, B, C = kin.rot_2d(a), kin.rot_2d(b), kin.rot_2d(c)
    assert is_rotation_2d(A @ B).all()
    np.testing.assert_array_equal(kin.rot_2d(0.0), np.eye(2))
    np.testing.assert_allclose(A @ transposed(A), np.tile(np.eye(2), (N, 1, 1)), atol=1e-15)
    np.testing.assert_allclose(transposed(A), kin.rot_2d(-a), atol=0)
    np.testing.assert_allclose((A @ B) @ C, A @ (B @ C), atol=1e-15)


def test_so2_products_are_eqs_3_104_and_3_106():
    rng = np.random.default_rng(5)
    a, b = rng.uniform(-np.pi, np.pi, size=(2, N))
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    written_out = np.stack(
        [np.stack([ca * cb - sa * sb, -ca * sb - sa * cb], -1),
         np.stack([ca * sb + sa * cb, ca * cb - sa * sb], -1)],
        -2,
    )
    np.testing.assert_allclose(kin.rot_2d(a) @ kin.rot_2d(b), written_out, atol=1e-15)  # Eq. 3.104
    np.testing.assert_allclose(kin.rot_2d(b) @ kin.rot_2d(a), written_out, atol=1e-15)  # Eq. 3.106


def test_so2_composition_is_angle_addition_modulo_2pi():
    rng = np.random.default_rng(6)
    a, b = rng.uniform(-np.pi, np.pi, size=(2, N))
    wrapped = np.mod(a + b, 2 * np.pi)
    np.testing.assert_allclose(kin.rot_2d(a) @ kin.rot_2d(b), kin.rot_2d(wrapped), atol=1e-14)
    turns = rng.integers(-3, 4, size=N)
    np.testing.assert_allclose(kin.rot_2d(a + 2 * np.pi * turns), kin.rot_2d(a), atol=1e-14)


# --- SE(3) -----------------------------------------------------------------------------------


def test_se3_closure_identity_inverse_associativity():
    rng = np.random.default_rng(7)
    A, B, C = (random_transforms(rng, N) for _ in range(3))
    eye = np.tile(np.eye(4), (N, 1, 1))
    AB = kin.compose(A, B)
    np.testing.assert_array_equal(AB[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (N, 1)))
    assert kin.is_rotation_matrix(AB[:, :3, :3]).all()
    np.testing.assert_array_equal(kin.compose(eye, A), A)
    np.testing.assert_allclose(kin.compose(A, kin.invert_transform(A)), eye, atol=1e-13)
    np.testing.assert_allclose(kin.compose(kin.invert_transform(A), A), eye, atol=1e-13)
    np.testing.assert_allclose(kin.compose(AB, C), kin.compose(A, kin.compose(B, C)), atol=1e-12)
    inv_B_inv_A = kin.compose(kin.invert_transform(B), kin.invert_transform(A))
    np.testing.assert_allclose(kin.invert_transform(AB), inv_B_inv_A, atol=1e-12)


def test_se3_is_not_abelian_even_for_pure_translations_and_rotations():
    """A translation and a rotation do not commute; two translations do."""
    T = kin.make_transform(p=[1.0, 0.0, 0.0])
    R = kin.make_transform(kin.rot_z(np.pi / 2))
    assert not np.allclose(kin.compose(T, R), kin.compose(R, T))
    T2 = kin.make_transform(p=[0.0, 2.0, -1.0])
    np.testing.assert_array_equal(kin.compose(T, T2), kin.compose(T2, T))


# --- the §3.4 properties table ---------------------------------------------------------------


def test_rotation_matrix_is_unique():
    """One matrix per rotation: a round trip through another representation returns it."""
    rng = np.random.default_rng(8)
    R = random_rotations(rng, N)
    np.testing.assert_allclose(kin.quat_to_matrix(kin.matrix_to_quat(R)), R, atol=1e-14)
    np.testing.assert_allclose(kin.rotvec_to_matrix(kin.matrix_to_rotvec(R)), R, atol=1e-13)


def test_quaternion_is_not_unique_double_cover():
    rng = np.random.default_rng(9)
    q = kin.matrix_to_quat(random_rotations(rng, N))
    assert (np.abs(q - (-q)).max(axis=1) > 0.5).all()  # two different quaternions ...
    np.testing.assert_array_equal(kin.quat_to_matrix(q), kin.quat_to_matrix(-q))  # ... one rotation
    np.testing.assert_allclose(kin.matrix_to_quat(kin.quat_to_matrix(-q)), q, atol=1e-14)  # w >= 0 picks one


def test_axis_angle_is_not_unique():
    rng = np.random.default_rng(10)
    k = rng.normal(size=(N, 3))
    theta = rng.uniform(-np.pi, np.pi, N)
    R = kin.axis_angle_to_matrix(k, theta)
    np.testing.assert_allclose(kin.axis_angle_to_matrix(-k, -theta), R, atol=1e-14)
    for turns in (-2, 1, 3):
        np.testing.assert_allclose(kin.axis_angle_to_matrix(k, theta + 2 * np.pi * turns), R, atol=1e-13)
    # and the conversion back picks the angle in [0, π]
    _, angle = kin.matrix_to_axis_angle(R)
    np.testing.assert_allclose(angle, np.abs(theta), atol=1e-12)


def test_half_turn_axis_sign_is_ambiguous():
    k = np.array([2.0, -3.0, 6.0]) / 7.0
    np.testing.assert_allclose(kin.axis_angle_to_matrix(k, np.pi), kin.axis_angle_to_matrix(-k, np.pi), atol=1e-15)


def test_euler_angles_lose_uniqueness_at_gimbal_lock():
    """ZYX at β = π/2: R_z(α) R_y(π/2) R_x(γ) = R_z(α − γ) R_y(π/2), so only α − γ is defined."""
    rng = np.random.default_rng(11)
    for alpha, gamma, shift in rng.uniform(-1, 1, size=(20, 3)):
        first = kin.euler_to_matrix([alpha, np.pi / 2, gamma], "ZYX")
        second = kin.euler_to_matrix([alpha + shift, np.pi / 2, gamma + shift], "ZYX")
        np.testing.assert_allclose(first, second, atol=1e-15)
        np.testing.assert_allclose(first, kin.rot_z(alpha - gamma) @ kin.rot_y(np.pi / 2), atol=1e-15)
        # away from lock the same shift gives a different rotation
        unlocked = kin.euler_to_matrix([[alpha, 0.3, gamma], [alpha + shift, 0.3, gamma + shift]], "ZYX")
        assert not np.allclose(unlocked[0], unlocked[1])
    with pytest.warns(kin.GimbalLockWarning):
        kin.matrix_to_euler(first, "ZYX")


def test_euler_angles_are_unique_away_from_lock():
    rng = np.random.default_rng(12)
    angles = np.column_stack([rng.uniform(-3, 3, N), rng.uniform(-1.4, 1.4, N), rng.uniform(-3, 3, N)])
    with warnings.catch_warnings():
        warnings.simplefilter("error", kin.GimbalLockWarning)
        back = kin.matrix_to_euler(kin.euler_to_matrix(angles, "ZYX"), "ZYX")
    np.testing.assert_allclose(back, angles, atol=1e-12)


def numerical_rank(J, tol=1e-6):
    return int((np.linalg.svd(J, compute_uv=False) > tol).sum())


def jacobian(f, x, h=1e-6):
    """Central differences of f (output flattened) at x."""
    columns = [(f(x + h * e).ravel() - f(x - h * e).ravel()) / (2 * h) for e in np.eye(len(x))]
    return np.column_stack(columns)


def test_compactness_nine_numbers_carry_three_degrees_of_freedom():
    """9 matrix entries under 6 constraints (Eqs. 3.75–3.76), 4 quaternion numbers under one (unit
    norm), 3 Euler angles or rotation-vector components: every map onto SO(3) has rank 3."""
    rng = np.random.default_rng(13)
    R = random_rotations(rng, 1)[0]
    assert R.size == 9 and kin.matrix_to_quat(R).size == 4
    assert kin.matrix_to_euler(R).size == 3 and kin.matrix_to_rotvec(R).size == 3
    gram = R.T @ R
    constraints = np.concatenate([np.diag(gram) - 1, gram[np.triu_indices(3, 1)]])
    assert constraints.size == 6 and np.abs(constraints).max() < 1e-14
    v = kin.matrix_to_rotvec(R)
    angles = kin.matrix_to_euler(R)
    assert numerical_rank(jacobian(kin.rotvec_to_matrix, v)) == 3
    assert numerical_rank(jacobian(kin.euler_to_matrix, angles)) == 3
    # quaternion: perturb on the unit sphere (its tangent space at q is 3-dimensional)
    q = kin.matrix_to_quat(R)
    tangent = np.linalg.svd(q[None])[2][1:].T  # (4, 3): an orthonormal basis of q's complement

    def on_sphere(x):
        moved = q + tangent @ x
        return kin.quat_to_matrix(moved / np.linalg.norm(moved))

    assert numerical_rank(jacobian(on_sphere, np.zeros(3))) == 3


def test_euler_angles_lose_a_degree_of_freedom_at_lock():
    """The table's "fails at a finite number of parameter values": rank 2 at β = π/2."""
    assert numerical_rank(jacobian(kin.euler_to_matrix, np.array([0.4, np.pi / 2, -0.2]))) == 2


def test_linear_interpolation_of_matrices_leaves_so3_slerp_does_not():
    rng = np.random.default_rng(14)
    R0, R1 = random_rotations(rng, N), random_rotations(rng, N)
    t = np.linspace(0, 1, 11)[1:-1]
    lerped = (1 - t[:, None, None, None]) * R0 + t[:, None, None, None] * R1
    assert not kin.is_rotation_matrix(lerped.reshape(-1, 3, 3), tol=1e-6).any()
    # the chapter's "counterintuitive" case: halfway from I to a half turn is singular
    np.testing.assert_allclose(0.5 * np.eye(3) + 0.5 * kin.rot_z(np.pi), np.diag([0.0, 0.0, 1.0]), atol=1e-15)
    q0, q1 = kin.matrix_to_quat(R0), kin.matrix_to_quat(R1)
    slerped = np.stack([kin.quat_to_matrix(kin.quat_slerp(q0, q1, ti)) for ti in t])
    assert kin.is_rotation_matrix(slerped.reshape(-1, 3, 3), tol=1e-12).all()


def test_interpolating_2d_angles_moves_at_constant_speed():
    """In 2D the angle interpolates linearly: the pose at t is R(a) followed by R(t (b − a))."""
    rng = np.random.default_rng(15)
    a, b = rng.uniform(-np.pi, np.pi, size=(2, N))
    t = rng.uniform(0, 1, N)
    np.testing.assert_allclose(kin.rot_2d((1 - t) * a + t * b), kin.rot_2d(a) @ kin.rot_2d(t * (b - a)), atol=1e-14)
