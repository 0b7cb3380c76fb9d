"""Homogeneous transforms (chapter §3.5, Eqs. 3.125–3.138, Example 3.5) against the
equations written out, numpy's general inverse and Pinocchio's ``SE3``."""

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

import kinematics as kin

N = 500


def random_rotations(rng, n):
    return Rotation.random(n, random_state=rng).as_matrix()


def random_transforms(rng, n):
    """Batch of ``(R, p, H)`` with H built by hand as Eq. 3.133."""
    R, p = random_rotations(rng, n), rng.normal(scale=2.0, size=(n, 3))
    H = np.zeros((n, 4, 4))
    H[:, :3, :3], H[:, :3, 3], H[:, 3, 3] = R, p, 1.0
    return R, p, H


def homogeneous(v, w):
    """``[v; w]`` for vectors ``(..., 3)``: w = 1 for points, 0 for directions."""
    return np.concatenate([v, np.full((*v.shape[:-1], 1), float(w))], axis=-1)


# --- Eq. 3.133 and composition (Eqs. 3.125–3.134) --------------------------------------------


def test_make_transform_is_eq_3_133():
    rng = np.random.default_rng(0)
    R, p, H = random_transforms(rng, N)
    np.testing.assert_array_equal(kin.make_transform(R, p), H)
    np.testing.assert_array_equal(kin.make_transform(R[0], p[0]), H[0])


def test_make_transform_defaults():
    R, p = random_rotations(np.random.default_rng(1), 1)[0], np.array([1.0, -2.0, 3.0])
    np.testing.assert_array_equal(kin.make_transform(), np.eye(4))
    np.testing.assert_array_equal(kin.make_transform(R)[:3, :3], R)
    np.testing.assert_array_equal(kin.make_transform(R)[:3, 3], 0.0)
    np.testing.assert_array_equal(kin.make_transform(p=p)[:3, :3], np.eye(3))
    np.testing.assert_array_equal(kin.make_transform(p=p)[:3, 3], p)


def test_make_transform_broadcasts_rotation_and_translation():
    rng = np.random.default_rng(2)
    R, p, _ = random_transforms(rng, 6)
    H = kin.make_transform(R, p[0])
    assert H.shape == (6, 4, 4)
    np.testing.assert_array_equal(H[:, :3, 3], np.tile(p[0], (6, 1)))
    H = kin.make_transform(R[0], p)
    assert H.shape == (6, 4, 4)
    np.testing.assert_array_equal(H[:, :3, :3], np.tile(R[0], (6, 1, 1)))


def test_point_in_a_body_frame_eq_3_125():
    rng = np.random.default_rng(3)
    R, p, H = random_transforms(rng, N)
    P_B = rng.normal(size=(N, 3))
    np.testing.assert_allclose(kin.transform_points(H, P_B), np.einsum("nij,nj->ni", R, P_B) + p, atol=1e-13)


def test_composition_eqs_3_131_3_132_and_3_134():
    rng = np.random.default_rng(4)
    R10, P10, H10 = random_transforms(rng, N)
    R21, P21, H21 = random_transforms(rng, N)
    H20 = kin.compose(H10, H21)
    np.testing.assert_allclose(H20[:, :3, :3], R10 @ R21, atol=1e-14)  # Eq. 3.131
    np.testing.assert_allclose(H20[:, :3, 3], np.einsum("nij,nj->ni", R10, P21) + P10, atol=1e-13)  # Eq. 3.132
    np.testing.assert_array_equal(H20[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (N, 1)))
    # Eqs. 3.126–3.130: a point of {2} taken to {1} then to {0} lands where H_2^0 sends it
    P2 = rng.normal(size=(N, 3))
    two_steps = kin.transform_points(H10, kin.transform_points(H21, P2))
    np.testing.assert_allclose(kin.transform_points(H20, P2), two_steps, atol=1e-12)


# --- inverse (Eq. 3.136) ---------------------------------------------------------------------


def test_invert_transform_is_eq_3_136_and_the_matrix_inverse():
    rng = np.random.default_rng(5)
    R, p, H = random_transforms(rng, N)
    inv = kin.invert_transform(H)
    Rt = np.swapaxes(R, 1, 2)
    np.testing.assert_array_equal(inv[:, :3, :3], Rt)
    np.testing.assert_allclose(inv[:, :3, 3], -np.einsum("nij,nj->ni", Rt, p), atol=1e-14)
    np.testing.assert_array_equal(inv[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (N, 1)))
    np.testing.assert_allclose(inv, np.linalg.inv(H), atol=1e-13)
    np.testing.assert_allclose(inv @ H, np.tile(np.eye(4), (N, 1, 1)), atol=1e-13)
    np.testing.assert_allclose(kin.invert_transform(H[0]), np.linalg.inv(H[0]), atol=1e-13)


# --- points (w = 1, Eq. 3.135) and directions (w = 0) ----------------------------------------


def test_points_use_w_1_and_directions_w_0():
    rng = np.random.default_rng(6)
    _, _, H = random_transforms(rng, N)
    v = rng.normal(size=(N, 3))
    for function, w in ((kin.transform_points, 1), (kin.transform_directions, 0)):
        expected = np.einsum("nij,nj->ni", H, homogeneous(v, w))
        np.testing.assert_allclose(expected[:, 3], w)
        np.testing.assert_allclose(function(H, v), expected[:, :3], atol=1e-13)


def test_directions_ignore_translation():
    rng = np.random.default_rng(7)
    R = random_rotations(rng, N)
    d = rng.normal(size=(N, 3))
    moved = kin.transform_directions(kin.make_transform(R, rng.normal(scale=100.0, size=(N, 3))), d)
    np.testing.assert_array_equal(moved, kin.transform_directions(kin.make_transform(R), d))
    # the difference of two points is a direction
    a, b = rng.normal(size=(2, N, 3))
    H = kin.make_transform(R, rng.normal(size=(N, 3)))
    difference = kin.transform_points(H, a) - kin.transform_points(H, b)
    np.testing.assert_allclose(difference, kin.transform_directions(H, a - b), atol=1e-12)


@pytest.mark.parametrize("function", [kin.transform_points, kin.transform_directions])
@pytest.mark.parametrize("h_shape, v_shape", [((5, 4, 4), (5, 3)), ((4, 4), (5, 3)), ((5, 4, 4), (3,)), ((4, 4), (3,))])
def test_batch_shapes(function, h_shape, v_shape):
    rng = np.random.default_rng(8)
    _, _, H = random_transforms(rng, 5)
    H = H if h_shape == (5, 4, 4) else H[0]
    v = rng.normal(size=v_shape)
    out = function(H, v)
    assert out.shape == (*np.broadcast_shapes(h_shape[:-2], v_shape[:-1]), 3)
    w = 1.0 if function is kin.transform_points else 0.0
    Hb, vb = np.broadcast_to(H, (5, 4, 4)), np.broadcast_to(v, (5, 3))
    expected = np.array([Hi[:3, :3] @ vi + w * Hi[:3, 3] for Hi, vi in zip(Hb, vb, strict=True)])
    np.testing.assert_allclose(out, expected if out.ndim == 2 else expected[0], atol=1e-14)


# --- current vs fixed frame (Eqs. 3.72–3.73, 3.137–3.138) ------------------------------------


def test_compose_current_postmultiplies_fixed_premultiplies():
    rng = np.random.default_rng(9)
    _, _, H = random_transforms(rng, N)
    _, _, M = random_transforms(rng, N)
    np.testing.assert_allclose(kin.compose(H, M, "current"), H @ M, atol=1e-14)  # Eq. 3.137
    np.testing.assert_allclose(kin.compose(H, M, "fixed"), M @ H, atol=1e-14)  # Eq. 3.138
    np.testing.assert_array_equal(kin.compose(H, M), kin.compose(H, M, "current"))
    assert (np.abs(kin.compose(H, M, "current") - kin.compose(H, M, "fixed")).max(axis=(1, 2)) > 1e-6).all()
    R1, R = H[:, :3, :3], M[:, :3, :3]
    np.testing.assert_allclose(kin.compose(R1, R, "current"), R1 @ R, atol=1e-14)  # Eq. 3.72
    np.testing.assert_allclose(kin.compose(R1, R, "fixed"), R @ R1, atol=1e-14)  # Eq. 3.73


def test_fixed_frame_rotation_by_the_detour_of_eq_3_70():
    """R in the fixed frame equals R_0^1 R R_1^0 applied in the current frame (Eqs. 3.70–3.71)."""
    rng = np.random.default_rng(10)
    R10, R = random_rotations(rng, N), random_rotations(rng, N)
    R01 = np.swapaxes(R10, 1, 2)
    np.testing.assert_allclose(kin.compose(R10, R01 @ R @ R10, "current"), kin.compose(R10, R, "fixed"), atol=1e-13)


@pytest.mark.parametrize("kind", ["rotation", "transform"])
def test_the_chapters_two_orderings_reach_Ra_Rb_Rc_Rd(kind):
    """The two step lists after Eq. 3.73, each starting from the identity."""
    rng = np.random.default_rng(11)
    if kind == "rotation":
        Ra, Rb, Rc, Rd = random_rotations(rng, 4)
        start = np.eye(3)
    else:
        Ra, Rb, Rc, Rd = random_transforms(rng, 4)[2]
        start = np.eye(4)
    first = [(Rb, "current"), (Rc, "current"), (Ra, "fixed"), (Rd, "current")]
    second = [(Rc, "fixed"), (Rd, "current"), (Rb, "fixed"), (Ra, "fixed")]
    for steps in (first, second):
        pose = start
        for motion, frame in steps:
            pose = kin.compose(pose, motion, frame)
        np.testing.assert_allclose(pose, Ra @ Rb @ Rc @ Rd, atol=1e-13)


# --- Example 3.5, the document viewer --------------------------------------------------------

H10_EQ_3_139 = np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]], dtype=float)
H21_EQ_3_145 = np.array([[0, -1, 0, 0.5], [-1, 0, 0, 0.5], [0, 0, -1, 1], [0, 0, 0, 1]], dtype=float)
H31_EQ_3_147 = np.array([[0, 1, 0, 0.5], [-1, 0, 0, 0.5], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float)
H32_EQ_3_152 = np.array([[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 1], [0, 0, 0, 1]], dtype=float)
FRAME_1 = np.eye(3)  # rows: x̂1, ŷ1, ẑ1 in frame {1}


def dot_product_rotation(axes_B):
    """Eqs. 3.144/3.146: entry (i, j) is (axis i of {1}) · (axis j of {B}); axes_B are rows in {1}."""
    return np.array([[np.dot(a, b) for b in axes_B] for a in FRAME_1])


def document_viewer():
    H10 = kin.make_transform(np.eye(3), [1.0, 0.0, 1.0])  # frames {0}, {1} aligned
    x2, y2, z2 = [0, -1, 0], [-1, 0, 0], [0, 0, -1]  # Eqs. 3.140–3.142
    R21 = np.column_stack([x2, y2, z2])  # Eq. 3.143, by inspection
    np.testing.assert_array_equal(R21, dot_product_rotation([x2, y2, z2]))  # Eq. 3.144
    H21 = kin.make_transform(R21, [0.5, 0.5, 1.0])
    R31 = dot_product_rotation([[0, -1, 0], [1, 0, 0], [0, 0, 1]])  # Eq. 3.146
    H31 = kin.make_transform(R31, [0.5, 0.5, 0.0])
    return H10, H21, H31


def test_example_3_5_given_transforms():
    H10, H21, H31 = document_viewer()
    np.testing.assert_array_equal(H10, H10_EQ_3_139)
    np.testing.assert_array_equal(H21, H21_EQ_3_145)
    np.testing.assert_array_equal(H31, H31_EQ_3_147)


def test_example_3_5_camera_transform_is_its_own_inverse():
    _, H21, _ = document_viewer()
    np.testing.assert_array_equal(kin.invert_transform(H21), H21)
    np.testing.assert_array_equal(H21 @ H21, np.eye(4))


def test_example_3_5_object_in_the_camera_frame():
    H10, H21, H31 = document_viewer()
    H32 = kin.compose(kin.invert_transform(H21), H31)  # Eq. 3.149
    np.testing.assert_array_equal(H32, H32_EQ_3_152)
    # the object sits 1 m along the camera's z axis, its z axis opposite the camera's
    np.testing.assert_array_equal(kin.transform_points(H32, [0.0, 0.0, 0.0]), [0.0, 0.0, 1.0])
    np.testing.assert_array_equal(kin.transform_directions(H32, [0.0, 0.0, 1.0]), [0.0, 0.0, -1.0])
    # both routes from {3} to {0} agree: directly through {1}, or through the camera
    np.testing.assert_array_equal(H10 @ H31, H10 @ H21 @ H32)


# --- Pinocchio's SE3 -------------------------------------------------------------------------


def test_matches_pinocchio_se3():
    rng = np.random.default_rng(12)
    R, p, H = random_transforms(rng, N)
    R2, p2, H2 = random_transforms(rng, N)
    points = rng.normal(size=(N, 3))
    M = [pin.SE3(Ri, pi) for Ri, pi in zip(R, p, strict=True)]
    M2 = [pin.SE3(Ri, pi) for Ri, pi in zip(R2, p2, strict=True)]
    np.testing.assert_allclose(kin.invert_transform(H), np.array([m.inverse().homogeneous for m in M]), atol=1e-13)
    composed = np.array([(a * b).homogeneous for a, b in zip(M, M2, strict=True)])
    np.testing.assert_allclose(kin.compose(H, H2), composed, atol=1e-13)
    moved = np.array([m.act(x) for m, x in zip(M, points, strict=True)])
    np.testing.assert_allclose(kin.transform_points(H, points), moved, atol=1e-13)
    rotated = np.array([m.rotation @ x for m, x in zip(M, points, strict=True)])
    np.testing.assert_allclose(kin.transform_directions(H, points), rotated, atol=1e-13)
    np.testing.assert_allclose(kin.make_transform(R, p), np.array([m.homogeneous for m in M]), atol=0)


# --- bad transforms --------------------------------------------------------------------------

USES_A_TRANSFORM = {
    "invert_transform": lambda H: kin.invert_transform(H),
    "transform_points": lambda H: kin.transform_points(H, [1.0, 2.0, 3.0]),
    "transform_directions": lambda H: kin.transform_directions(H, [1.0, 2.0, 3.0]),
    "compose H": lambda H: kin.compose(H, np.eye(4)),
    "compose motion": lambda H: kin.compose(np.eye(4), H),
}


def bad_transforms():
    H = kin.make_transform(kin.rot_z(0.3), [1.0, 2.0, 3.0])
    cases = {}
    for name, row in [("projective row", [0.1, 0, 0, 1]), ("scaled w", [0, 0, 0, 2]), ("zero row", [0, 0, 0, 0])]:
        cases[name] = H.copy()
        cases[name][3] = row
    cases["scaled rotation"] = H.copy()
    cases["scaled rotation"][:3, :3] *= 1.01
    cases["sheared rotation"] = H.copy()
    cases["sheared rotation"][0, 1] += 0.01
    cases["reflection"] = H.copy()
    cases["reflection"][:3, 2] *= -1
    cases["one bad in a batch"] = np.stack([H, cases["reflection"], H])
    return cases


@pytest.mark.parametrize("function", USES_A_TRANSFORM)
@pytest.mark.parametrize("case", bad_transforms())
def test_bad_transforms_are_rejected(function, case):
    with pytest.raises(kin.KinematicsError, match=r"H|motion"):
        USES_A_TRANSFORM[function](bad_transforms()[case])


def test_make_transform_rejects_a_non_rotation():
    with pytest.raises(kin.KinematicsError, match=r"\bR\b"):
        kin.make_transform(np.diag([1.0, 1.0, -1.0]), [0.0, 0.0, 0.0])
    with pytest.raises(kin.KinematicsError, match=r"\bR\b"):
        kin.make_transform(2.0 * np.eye(3))


def test_compose_rejects_mixed_kinds_and_bad_frames():
    with pytest.raises(kin.KinematicsError, match="motion"):
        kin.compose(np.eye(3), np.eye(4))
    with pytest.raises(kin.KinematicsError, match="H"):
        kin.compose(np.eye(2), np.eye(2))
    with pytest.raises(kin.KinematicsError, match=r"frame.*current.*fixed"):
        kin.compose(np.eye(4), np.eye(4), "world")
