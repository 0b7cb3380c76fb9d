"""Twists: se3_exp / se3_log against scipy's matrix exponential and logarithm of the 4×4 twist matrix
and against Pinocchio (exp6, log6, SE3.action); the adjoint against its defining identity; screw
interpolation against expm(t · logm(H0⁻¹ H1)). Thousands of samples, with rotation angles spread
over [0, π] and packed within 1e-9 of 0 and of π.

Measured worst errors (2000 samples per group, |v| ~ N(0, 1)): below 5e-15 against expm and against
the generating twist everywhere, including θ within 1e-9 of 0 and π (benchmarks/se3_accuracy.py
prints the table). Pinocchio's exp6/log6 are themselves less accurate near 0 and π (up to ~5e-11),
so they are compared at 1e-9.
"""

import itertools

import numpy as np
import pinocchio as pin
import pytest
import scipy.linalg
from scipy.spatial.transform import Rotation

import kinematics as kin

N = 2000
TIGHT = 2e-14


def hat(xi):
    """The 4×4 twist matrix [[ [ω]×, v ], [0, 0]] of xi = [v, ω], written out."""
    v, w = xi[:3], xi[3:]
    return np.array([[0.0, -w[2], w[1], v[0]], [w[2], 0.0, -w[0], v[1]], [-w[1], w[0], 0.0, v[2]], [0.0] * 4])


def twists(rng, angles):
    axes = rng.normal(size=(len(angles), 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    return np.concatenate([rng.normal(size=(len(angles), 3)), axes * np.asarray(angles)[:, None]], axis=1)


def angle_groups(rng):
    return {
        "uniform in [0, π]": rng.uniform(0.0, np.pi, N),
        "small, 1e-12 to 0.1": 10.0 ** rng.uniform(-12, -1, N),
        "within 1e-9 of 0": rng.uniform(0.0, 1e-9, N),
        "near π, 1e-9 to 0.1 below": np.pi - 10.0 ** rng.uniform(-9, -1, N),
        "within 1e-9 of π": np.pi - rng.uniform(0.0, 1e-9, N),
        "exactly 0": np.zeros(N),
    }


GROUPS = list(angle_groups(np.random.default_rng(0)))


@pytest.fixture(scope="module")
def samples():
    rng = np.random.default_rng(17)
    out = {}
    for name, angles in angle_groups(rng).items():
        xi = twists(rng, angles)
        out[name] = xi, np.array([scipy.linalg.expm(hat(x)) for x in xi])
    return out


@pytest.mark.parametrize("group", GROUPS)
def test_exp_is_the_matrix_exponential_of_the_twist_matrix(samples, group):
    xi, expm = samples[group]
    assert np.abs(kin.se3_exp(xi) - expm).max() < TIGHT


@pytest.mark.parametrize("group", GROUPS)
def test_log_recovers_the_generating_twist_also_next_to_0_and_pi(samples, group):
    xi, expm = samples[group]
    assert np.abs(kin.se3_log(expm) - xi).max() < TIGHT


@pytest.mark.parametrize("group", [g for g in GROUPS if "π" not in g])
def test_log_is_scipys_matrix_logarithm(samples, group):
    """logm is the principal logarithm; it is ill-conditioned at half turns, so compared away from π."""
    _, expm = samples[group]
    for H, ours in zip(expm[:200], kin.se3_log(expm[:200]), strict=True):
        L = scipy.linalg.logm(H).real
        np.testing.assert_allclose(ours, [L[0, 3], L[1, 3], L[2, 3], L[2, 1], L[0, 2], L[1, 0]], rtol=0, atol=1e-13)


@pytest.mark.parametrize("group", GROUPS)
def test_exp_and_log_agree_with_pinocchio(samples, group):
    xi, expm = samples[group]
    pin_exp = np.array([pin.exp6(x).homogeneous for x in xi[:500]])
    pin_log = np.array([pin.log6(H).vector for H in expm[:500]])
    assert np.abs(kin.se3_exp(xi[:500]) - pin_exp).max() < 1e-9
    assert np.abs(kin.se3_log(expm[:500]) - pin_log).max() < 1e-9


@pytest.mark.parametrize("group", GROUPS)
def test_log_then_exp_gives_back_the_transform(samples, group):
    _, expm = samples[group]
    assert np.abs(kin.se3_exp(kin.se3_log(expm)) - expm).max() < TIGHT


def test_exp_of_a_pure_rotation_or_translation():
    w = np.array([0.3, -0.2, 0.9])
    H = kin.se3_exp(np.r_[0.0, 0.0, 0.0, w])
    np.testing.assert_array_equal(H[:3, :3], kin.rotvec_to_matrix(w))
    np.testing.assert_array_equal(H[:3, 3], 0.0)
    np.testing.assert_array_equal(kin.se3_exp([1.0, -2.0, 3.0, 0.0, 0.0, 0.0]), kin.make_transform(p=[1.0, -2.0, 3.0]))


def test_a_screw_about_z_by_hand():
    """ω = (0, 0, 1), v = ω × (−c) + h ω: a turn by 1 rad about the line through c = (1, 0, 0) along z,
    with a slide h = 0.5 along it (Chasles' screw)."""
    c, h = np.array([1.0, 0.0, 0.0]), 0.5
    w = np.array([0.0, 0.0, 1.0])
    H = kin.se3_exp(np.r_[np.cross(-w, c) + h * w, w])
    expected = kin.make_transform(kin.rot_z(1.0), c - kin.rot_z(1.0) @ c + [0.0, 0.0, h])
    np.testing.assert_allclose(H, expected, atol=1e-15)


def test_log_angle_lies_in_0_pi_and_half_turns_are_exact():
    for R in (kin.rot_x(np.pi), kin.rot_x(-np.pi), kin.axis_angle_to_matrix([1.0, 2.0, 2.0], np.pi)):
        H = kin.make_transform(R, [0.3, -0.1, 0.7])
        xi = kin.se3_log(H)
        assert np.linalg.norm(xi[3:]) == pytest.approx(np.pi, abs=1e-15)
        np.testing.assert_allclose(kin.se3_exp(xi), H, atol=1e-15)
        np.testing.assert_allclose(scipy.linalg.expm(hat(xi)), H, atol=1e-14)
    for angle in (4.0, 2 * np.pi - 1e-3, 7.0):  # exp of a longer turn: log returns the equivalent short one
        xi = np.r_[0.4, 0.1, -0.3, 0.0, angle, 0.0]
        back = kin.se3_log(kin.se3_exp(xi))
        assert np.linalg.norm(back[3:]) <= np.pi
        np.testing.assert_allclose(kin.se3_exp(back), kin.se3_exp(xi), atol=1e-14)


def test_batches_have_the_shapes_of_the_rotation_functions():
    rng = np.random.default_rng(5)
    xi = twists(rng, rng.uniform(0, np.pi, 7))
    H = kin.se3_exp(xi)
    assert H.shape == (7, 4, 4) and kin.se3_log(H).shape == (7, 6) and kin.adjoint(H).shape == (7, 6, 6)
    for k in range(7):
        np.testing.assert_array_equal(H[k], kin.se3_exp(xi[k]))
        np.testing.assert_array_equal(kin.adjoint(H)[k], kin.adjoint(H[k]))
    assert kin.se3_exp(xi[0]).shape == (4, 4) and kin.se3_log(H[0]).shape == (6,)
    assert kin.se3_exp(np.zeros((0, 6))).shape == (0, 4, 4)


# -- adjoint ---------------------------------------------------------------------------------------

def test_adjoint_is_pinocchios_action_matrix_and_moves_twists_between_frames():
    rng = np.random.default_rng(8)
    for _ in range(200):
        H = kin.make_transform(Rotation.random(random_state=rng).as_matrix(), rng.normal(size=3))
        xi = rng.normal(size=6)
        Ad = kin.adjoint(H)
        np.testing.assert_allclose(Ad, pin.SE3(H).action, atol=1e-15)
        # the defining identity: exp([Ad ξ]) = H exp([ξ]) H⁻¹, with scipy's expm on both sides
        np.testing.assert_allclose(scipy.linalg.expm(hat(Ad @ xi)), H @ scipy.linalg.expm(hat(xi)) @ np.linalg.inv(H),
                                   atol=1e-12)
        np.testing.assert_allclose(kin.adjoint(kin.invert_transform(H)), np.linalg.inv(Ad), atol=1e-12)


def test_adjoint_turns_a_local_jacobian_into_one_about_the_world_origin(panda):
    """Pinocchio's LOCAL Jacobian (body twist of the frame) mapped by Ad(H) is its WORLD Jacobian (the
    spatial twist, about the world origin)."""
    q = panda.random_q(3)
    fid = panda.frame_id()
    J_local = pin.computeFrameJacobian(panda.model, panda.data, panda.pinocchio_q(q), fid, pin.LOCAL)
    J_world = pin.computeFrameJacobian(panda.model, panda.data, panda.pinocchio_q(q), fid, pin.WORLD)
    np.testing.assert_allclose(kin.adjoint(panda.fk(q)) @ J_local, J_world, atol=1e-12)


# -- transform_interpolate -------------------------------------------------------------------------

def random_pose(rng):
    return kin.make_transform(Rotation.random(random_state=rng).as_matrix(), rng.normal(size=3))


def test_interpolation_is_h0_expm_of_t_logm():
    rng = np.random.default_rng(11)
    t = np.linspace(0.0, 1.0, 9)
    for _ in range(100):
        H0, H1 = random_pose(rng), random_pose(rng)
        L = scipy.linalg.logm(np.linalg.inv(H0) @ H1).real
        expected = np.array([H0 @ scipy.linalg.expm(s * L) for s in t])
        np.testing.assert_allclose(kin.transform_interpolate(H0, H1, t), expected, atol=1e-11)


def test_interpolation_ends_at_both_poses_and_moves_at_constant_twist():
    rng = np.random.default_rng(12)
    H0, H1 = random_pose(rng), random_pose(rng)
    path = kin.transform_interpolate(H0, H1, np.linspace(0.0, 1.0, 11))
    np.testing.assert_allclose(path[0], H0, atol=1e-15)
    np.testing.assert_allclose(path[-1], H1, atol=1e-13)
    steps = np.array([kin.se3_log(np.linalg.inv(a) @ b) for a, b in itertools.pairwise(path)])
    np.testing.assert_allclose(steps, np.broadcast_to(steps[0], steps.shape), atol=1e-13)  # one twist each step
    np.testing.assert_allclose(10 * steps[0], kin.se3_log(kin.invert_transform(H0) @ H1), atol=1e-12)


def test_interpolated_rotations_are_slerp_and_the_screw_differs_from_a_straight_line():
    H0 = kin.make_transform(kin.rot_x(0.2), [0.0, 0.0, 0.0])
    H1 = kin.make_transform(kin.rot_z(2.0) @ kin.rot_x(0.2), [1.0, 1.0, 0.5])
    t = np.linspace(0.0, 1.0, 21)
    path = kin.transform_interpolate(H0, H1, t)
    q = kin.quat_slerp(kin.matrix_to_quat(H0[:3, :3]), kin.matrix_to_quat(H1[:3, :3]), t)
    np.testing.assert_allclose(path[:, :3, :3], kin.quat_to_matrix(q), atol=1e-14)
    straight = (1 - t)[:, None] * H0[:3, 3] + t[:, None] * H1[:3, 3]
    assert np.abs(path[:, :3, 3] - straight).max() > 0.1


def test_interpolation_broadcasts_poses_and_fractions():
    rng = np.random.default_rng(13)
    H0, H1 = np.array([random_pose(rng) for _ in range(4)]), np.array([random_pose(rng) for _ in range(4)])
    assert kin.transform_interpolate(H0[0], H1[0], 0.3).shape == (4, 4)
    assert kin.transform_interpolate(H0[0], H1[0], [0.3, 0.6]).shape == (2, 4, 4)
    batch = kin.transform_interpolate(H0, H1, [0.0, 0.25, 0.5, 1.0])
    for k, s in enumerate([0.0, 0.25, 0.5, 1.0]):
        np.testing.assert_allclose(batch[k], kin.transform_interpolate(H0[k], H1[k], s), atol=1e-15)
    np.testing.assert_allclose(kin.transform_interpolate(H0, H1[0], 0.5)[2],
                               kin.transform_interpolate(H0[2], H1[0], 0.5), atol=1e-15)


@pytest.mark.parametrize("t", [-0.1, 1.5, [0.5, 2.0]])
def test_fractions_outside_0_1_are_rejected(t):
    with pytest.raises(kin.KinematicsError, match=r"\bt\b"):
        kin.transform_interpolate(np.eye(4), kin.se3_exp([1, 0, 0, 0, 0, 1]), t)
