"""Elementary rotations, the rotation-matrix test and ``skew`` (chapter §3.3.1).

References are the chapter's matrices written out entry by entry (Eqs. 3.55–3.57, 3.103),
vector algebra with ``np.cross`` and random rotations drawn by scipy.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import kinematics as kin

ANGLES = np.array([0.0, 0.3, -1.1, np.pi / 2, np.pi, -np.pi, 2.5, 7.0, -12.3])


def eq_3_55_rz(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def eq_3_56_ry(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def eq_3_57_rx(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotate_about(k, t, v):
    """Vector ``v`` turned by ``t`` [rad] about unit axis ``k``, right-hand rule (vector form)."""
    k, v = np.asarray(k, float), np.asarray(v, float)
    return v * np.cos(t) + np.cross(k, v) * np.sin(t) + k * np.dot(k, v) * (1.0 - np.cos(t))


def random_rotations(n, seed):
    return Rotation.random(n, random_state=np.random.default_rng(seed)).as_matrix()


ELEMENTARY = [(kin.rot_x, eq_3_57_rx, 0), (kin.rot_y, eq_3_56_ry, 1), (kin.rot_z, eq_3_55_rz, 2)]


@pytest.mark.parametrize("rot, written_out, axis", ELEMENTARY)
def test_elementary_rotation_matches_the_printed_matrix(rot, written_out, axis):
    for t in ANGLES:
        R = rot(t)
        assert R.shape == (3, 3) and R.dtype == np.float64
        np.testing.assert_allclose(R, written_out(t), rtol=0, atol=1e-15)


@pytest.mark.parametrize("rot, written_out, axis", ELEMENTARY)
def test_elementary_rotation_turns_vectors_by_the_right_hand_rule(rot, written_out, axis):
    e = np.eye(3)[axis]
    v = np.random.default_rng(1).normal(size=(20, 3))
    for t in ANGLES:
        for vi in v:
            np.testing.assert_allclose(rot(t) @ vi, rotate_about(e, t, vi), atol=1e-14)


def test_quarter_turns_send_axes_where_the_right_hand_rule_says():
    x, y, z = np.eye(3)
    q = np.pi / 2
    np.testing.assert_allclose(kin.rot_z(q) @ x, y, atol=1e-16)
    np.testing.assert_allclose(kin.rot_x(q) @ y, z, atol=1e-16)
    np.testing.assert_allclose(kin.rot_y(q) @ z, x, atol=1e-16)


def test_rot_2d_matches_eq_3_103():
    for t in ANGLES:
        c, s = np.cos(t), np.sin(t)
        np.testing.assert_allclose(kin.rot_2d(t), [[c, -s], [s, c]], rtol=0, atol=1e-15)
        # it is the upper-left block of the rotation about z (planar rotation, Eq. 3.55)
        np.testing.assert_allclose(kin.rot_2d(t), eq_3_55_rz(t)[:2, :2], atol=1e-15)


def test_rot_2d_commutes_and_adds_angles_eqs_3_104_3_106():
    rng = np.random.default_rng(2)
    for a, b in rng.uniform(-4, 4, (50, 2)):
        ab = kin.rot_2d(a) @ kin.rot_2d(b)
        ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
        eq_3_104 = [[ca * cb - sa * sb, -ca * sb - sa * cb], [ca * sb + sa * cb, ca * cb - sa * sb]]
        np.testing.assert_allclose(ab, eq_3_104, atol=1e-15)
        np.testing.assert_allclose(kin.rot_2d(b) @ kin.rot_2d(a), ab, atol=1e-15)
        np.testing.assert_allclose(kin.rot_2d(a + b), ab, atol=1e-14)


@pytest.mark.parametrize("rot, written_out, axis", ELEMENTARY)
def test_batches_of_angles_give_stacks_of_matrices(rot, written_out, axis):
    R = rot(ANGLES)
    assert R.shape == (len(ANGLES), 3, 3)
    for Ri, t in zip(R, ANGLES, strict=True):
        np.testing.assert_allclose(Ri, written_out(t), atol=1e-15)
    assert rot(list(ANGLES[:4])).shape == (4, 3, 3)
    assert rot(np.array(0.5)).shape == (3, 3)
    assert rot(np.empty(0)).shape == (0, 3, 3)


def test_rot_2d_batch_shape():
    R = kin.rot_2d(ANGLES)
    assert R.shape == (len(ANGLES), 2, 2)
    for Ri, t in zip(R, ANGLES, strict=True):
        np.testing.assert_allclose(Ri, kin.rot_2d(t), atol=0)


@pytest.mark.parametrize("rot", [kin.rot_x, kin.rot_y, kin.rot_z, kin.rot_2d])
@pytest.mark.parametrize("bad", [np.nan, np.inf, "a", [[0.1, 0.2]], None])
def test_bad_angles_raise(rot, bad):
    with pytest.raises(kin.KinematicsError):
        rot(bad)


def test_is_rotation_matrix_accepts_rotations():
    Rs = random_rotations(500, 3)
    for R in Rs:
        assert kin.is_rotation_matrix(R) is True
    assert kin.is_rotation_matrix(np.eye(3)) is True
    assert kin.is_rotation_matrix(kin.rot_z(ANGLES)).all()
    batch = kin.is_rotation_matrix(Rs)
    assert batch.shape == (500,) and batch.dtype == bool and batch.all()


def test_is_rotation_matrix_rejects_reflections_scalings_and_shears():
    R = random_rotations(1, 4)[0]
    reflections = [np.diag([1.0, 1.0, -1.0]), -np.eye(3), R[:, [1, 0, 2]], -R, R @ np.diag([-1.0, 1.0, 1.0])]
    for M in reflections:
        assert np.isclose(np.linalg.det(M), -1.0)  # orthonormal, det −1
        assert kin.is_rotation_matrix(M) is False
    shear = np.eye(3)
    shear[0, 1] = 1e-3
    for M in [1.001 * R, 0.5 * np.eye(3), R @ shear, shear, np.zeros((3, 3)), np.ones((3, 3))]:
        assert kin.is_rotation_matrix(M) is False


def test_is_rotation_matrix_batch_flags_each_matrix():
    Rs = random_rotations(4, 5)
    Rs[1] = Rs[1] @ np.diag([1.0, -1.0, 1.0])
    Rs[3] = 1.01 * Rs[3]
    np.testing.assert_array_equal(kin.is_rotation_matrix(Rs), [True, False, True, False])


def test_is_rotation_matrix_tol_keyword():
    R = random_rotations(1, 6)[0]
    off = R + 1e-7 * np.random.default_rng(6).normal(size=(3, 3))
    assert kin.is_rotation_matrix(off) is False  # default tol 1e-9
    assert kin.is_rotation_matrix(off, tol=1e-5) is True
    assert kin.is_rotation_matrix(kin.rot_z(0.3) @ kin.rot_x(1.2), tol=1e-14) is True
    scaled = (1.0 + 1e-8) * R
    assert kin.is_rotation_matrix(scaled) is False
    assert kin.is_rotation_matrix(scaled, tol=1e-7) is True
    # a reflection is never a rotation, however loose the tolerance short of 2
    assert kin.is_rotation_matrix(np.diag([1.0, 1.0, -1.0]), tol=1.0) is False


@pytest.mark.parametrize("tol", [0.0, -1e-9, np.nan, "loose"])
def test_is_rotation_matrix_bad_tol_raises(tol):
    with pytest.raises(kin.KinematicsError):
        kin.is_rotation_matrix(np.eye(3), tol=tol)


@pytest.mark.parametrize("bad", [np.eye(2), np.eye(4), np.zeros(9), [[np.nan, 0, 0], [0, 1, 0], [0, 0, 1]]])
def test_is_rotation_matrix_bad_shape_raises(bad):
    with pytest.raises(kin.KinematicsError):
        kin.is_rotation_matrix(bad)


def test_skew_is_the_cross_product_matrix():
    rng = np.random.default_rng(7)
    v, w = rng.normal(size=(2, 200, 3))
    S = kin.skew(v)
    assert S.shape == (200, 3, 3)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", S, w), np.cross(v, w), atol=1e-14)
    np.testing.assert_allclose(S, -np.swapaxes(S, 1, 2), atol=0)  # skew-symmetric
    for vi, wi in zip(v[:10], w[:10], strict=True):
        np.testing.assert_allclose(kin.skew(vi) @ wi, np.cross(vi, wi), atol=1e-14)
    np.testing.assert_allclose(kin.skew([1.0, 2.0, 3.0]), [[0, -3, 2], [3, 0, -1], [-2, 1, 0]], atol=0)


def test_skew_rejects_bad_input():
    for bad in [[1.0, 2.0], [1.0, np.inf, 0.0], "abc"]:
        with pytest.raises(kin.KinematicsError):
            kin.skew(bad)


def test_transpose_is_inverse_and_det_is_one_eqs_3_51_to_3_54():
    rng = np.random.default_rng(8)
    a, b, c = rng.uniform(-np.pi, np.pi, (3, 100))
    for R in kin.rot_z(a) @ kin.rot_y(b) @ kin.rot_x(c):
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-15)  # Eq. 3.52
        np.testing.assert_allclose(R.T, np.linalg.inv(R), atol=1e-14)  # Eq. 3.53
        assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)  # Eq. 3.54
    for t in ANGLES:
        np.testing.assert_allclose(kin.rot_x(t).T, kin.rot_x(-t), atol=1e-15)
        np.testing.assert_allclose(kin.rot_y(t).T, kin.rot_y(-t), atol=1e-15)
        np.testing.assert_allclose(kin.rot_z(t).T, kin.rot_z(-t), atol=1e-15)


def direction_cosines(axes_B, axes_G):
    """Eq. 3.50: entry (i, j) is (axis j of {B}) · (axis i of {G}); axes are rows in a common frame."""
    return np.array([[axes_B[j] @ axes_G[i] for j in range(3)] for i in range(3)])


def test_direction_cosines_of_rotated_frame_eqs_3_49_to_3_51():
    # {G} and {B} written in a third, arbitrary frame {W}: the matrix of dot products is R_B^G,
    # and swapping the roles of the frames gives its transpose R_G^B (Eq. 3.51).
    W_G = random_rotations(1, 9)[0]
    for t in ANGLES:
        G = W_G.T  # rows: axes of {G} in {W}
        B = np.array([rotate_about(G[2], t, g) for g in G])  # {B}: {G} turned by t about z_G
        R_BG = direction_cosines(B, G)
        np.testing.assert_allclose(R_BG, kin.rot_z(t), atol=1e-14)
        np.testing.assert_allclose(direction_cosines(G, B), kin.rot_z(t).T, atol=1e-14)
        # Eq. 3.49: the (0, 0) entry is the cosine of the angle between x_B and x_G
        angle = np.arccos(np.clip(B[0] @ G[0], -1, 1))
        assert np.cos(angle) == pytest.approx(kin.rot_z(t)[0, 0], abs=1e-12)


@pytest.mark.parametrize("rot, written_out, axis", ELEMENTARY)
def test_columns_are_the_axes_of_the_rotated_frame_eq_3_48(rot, written_out, axis):
    for t in ANGLES:
        R = rot(t)
        for j, e in enumerate(np.eye(3)):
            np.testing.assert_allclose(R[:, j], rotate_about(np.eye(3)[axis], t, e), atol=1e-15)


def test_mapping_coordinates_between_frames_eq_3_61():
    # frame {2} relative to frame {1}: R_2^1 holds {2}'s axes in {1} coordinates.
    rng = np.random.default_rng(10)
    for R_21 in random_rotations(50, 10):
        u, v, w = rng.normal(size=3)
        x2, y2, z2 = R_21.T  # the axes of {2} in {1}
        P1 = u * x2 + v * y2 + w * z2  # Eq. 3.58 read in frame {1}
        np.testing.assert_allclose(R_21 @ [u, v, w], P1, atol=1e-14)  # Eq. 3.61
        np.testing.assert_allclose(R_21.T @ P1, [u, v, w], atol=1e-14)  # back with (R_2^1)^T = R_1^2


def test_rotating_a_vector_within_one_frame_eq_3_64():
    rng = np.random.default_rng(11)
    axes = rng.normal(size=(30, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    for k, t, p in zip(axes, rng.uniform(-np.pi, np.pi, 30), rng.normal(size=(30, 3)), strict=True):
        R = kin.axis_angle_to_matrix(k, t)
        moved = R @ p
        np.testing.assert_allclose(moved, rotate_about(k, t, p), atol=1e-14)
        assert np.linalg.norm(moved) == pytest.approx(np.linalg.norm(p), rel=1e-14)  # lengths kept
        assert moved @ k == pytest.approx(p @ k, abs=1e-14)  # component along the axis kept


# -- project_to_rotation: the nearest rotation (Frobenius) -------------------------------------------


def homogeneous_eq_3_97(q):
    """Eq. 3.97 with the 1 written as |q|², a quadratic form in q (the rotation of q/|q|, times |q|²)."""
    w, x, y, z = q
    n = q @ q
    return np.array([[2 * (w * w + x * x) - n, 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 2 * (w * w + y * y) - n, 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 2 * (w * w + z * z) - n]])


def davenport(M):
    """Nearest rotation by Davenport's q-method: |R − M|² = 3 + |M|² − 2 tr(Mᵀ R), and tr(Mᵀ R(q)) is the
    quadratic form qᵀ K q, so the best unit q is K's top eigenvector (K found by polarisation)."""
    f = lambda q: np.sum(M * homogeneous_eq_3_97(q))  # noqa: E731
    E = np.eye(4)
    K = np.array([[f(E[a]) if a == b else (f(E[a] + E[b]) - f(E[a]) - f(E[b])) / 2 for b in range(4)]
                  for a in range(4)])
    return kin.quat_to_matrix(np.linalg.eigh(K)[1][:, -1])


def test_project_to_rotation_is_davenports_nearest_rotation():
    rng = np.random.default_rng(30)
    M = rng.normal(size=(300, 3, 3))  # general matrices, about half with det < 0
    R = kin.project_to_rotation(M)
    assert R.shape == (300, 3, 3) and kin.is_rotation_matrix(R).all()
    assert (np.linalg.det(M) < 0).sum() > 100
    for m, r in zip(M, R, strict=True):
        np.testing.assert_allclose(r, davenport(m), atol=1e-12)
        np.testing.assert_array_equal(r, kin.project_to_rotation(m))


def test_project_to_rotation_is_the_polar_factor_when_det_is_positive():
    import scipy.linalg

    rng = np.random.default_rng(31)
    for _ in range(200):
        M = Rotation.random(random_state=rng).as_matrix() + 0.3 * rng.normal(size=(3, 3))
        if np.linalg.det(M) <= 0:
            continue
        np.testing.assert_allclose(kin.project_to_rotation(M), scipy.linalg.polar(M)[0], atol=1e-13)


def test_project_to_rotation_repairs_drift_and_keeps_rotations():
    R = Rotation.random(100, random_state=32).as_matrix()
    np.testing.assert_allclose(kin.project_to_rotation(R), R, atol=1e-15)
    drifted = R + 1e-4 * np.random.default_rng(33).normal(size=R.shape)
    assert not kin.is_rotation_matrix(drifted, tol=1e-6).any()
    fixed = kin.project_to_rotation(drifted)
    assert kin.is_rotation_matrix(fixed, tol=1e-14).all()
    assert np.abs(fixed - R).max() < 1e-3
    np.testing.assert_allclose(kin.project_to_rotation(np.diag([1.0, 1.0, 0.0])), np.eye(3), atol=1e-15)  # rank 2


def test_project_to_rotation_of_a_reflection_flips_the_weakest_direction():
    R = kin.project_to_rotation(np.diag([3.0, 2.0, -1.0]))  # det < 0: the smallest singular direction is flipped
    np.testing.assert_allclose(R, np.eye(3), atol=1e-15)
    R = kin.project_to_rotation(np.diag([-3.0, 2.0, 1.0]))
    np.testing.assert_allclose(R, np.diag([-1.0, 1.0, -1.0]), atol=1e-15)


@pytest.mark.parametrize("M", [np.zeros((3, 3)), np.outer([1.0, 2.0, 3.0], [0.5, -1.0, 2.0]), -np.eye(3),
                               np.stack([np.eye(3), np.zeros((3, 3))])], ids=["zero", "rank 1", "-I", "in a batch"])
def test_project_to_rotation_refuses_matrices_without_a_unique_answer(M):
    with pytest.raises(kin.KinematicsError, match=r"\bM\b"):
        kin.project_to_rotation(M)
