"""Velocity kinematics (chapter §3.9): Examples 3.8 and 3.9, Eq. 3.224, inverse velocity against numpy
and scipy, null spaces, manipulability, singularities, point velocities against finite differences,
and a self-motion of the Panda that keeps its hand still."""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

import kinematics as kin
from kinematics import closed_form as cf
from kinematics.velocity import is_singular, manipulability, null_space_motion

ROOT = Path(__file__).resolve().parents[1]
L1 = L2 = 0.5  # Examples 3.8 and 3.9
THETA = np.array([8 * np.pi / 15, -np.pi / 2])


@pytest.fixture(scope="module")
def planar_2r():
    return kin.load(ROOT / "robots" / "planar_2r.toml")


def jv_eq_3_208(t1, t2, l1=L1, l2=L2):
    return np.array([[-l1 * np.sin(t1) - l2 * np.sin(t1 + t2), -l2 * np.sin(t1 + t2)],
                     [l1 * np.cos(t1) + l2 * np.cos(t1 + t2), l2 * np.cos(t1 + t2)]])


def jv_inverse_eq_3_224(t1, t2, l1=L1, l2=L2):
    return np.array([[l2 * np.cos(t1 + t2), l2 * np.sin(t1 + t2)],
                     [-l1 * np.cos(t1) - l2 * np.cos(t1 + t2), -l1 * np.sin(t1) - l2 * np.sin(t1 + t2)]]) / (
        l1 * l2 * np.sin(t2))


# -- Examples 3.8 and 3.9 (§3.9.4) -----------------------------------------------------------------

@pytest.mark.parametrize("source", ["closed form", "pinocchio"])
def test_example_3_8_cue_velocity_and_where_the_ball_hits_the_rail(source, planar_2r):
    J_V = cf.planar_2r_jacobian(L1, L2, *THETA)[:2] if source == "closed form" else planar_2r.jacobian(THETA)[:2]
    xdot = J_V @ [-1.0, 1.0]  # θ̇1 = −1, θ̇2 = 1 rad/s
    np.testing.assert_allclose(xdot, [0.497261, 0.052264], atol=5e-7)  # Eq. 3.228
    slope = xdot[1] / xdot[0]
    assert round(slope, 5) == 0.10510
    # the ball starts at the centre of the 2 m × 1 m table and rolls 1 m to the short rail
    assert round(1.0 * slope, 3) == 0.105  # "about 10.5 cm above the center"


@pytest.mark.parametrize("source", ["closed form", "pinocchio"])
def test_example_3_9_joint_rates_for_the_corner_pocket(source, planar_2r):
    phi = np.arctan2(0.5, 1.0)
    assert round(phi, 5) == 0.46365
    xdot = 10.0 * np.array([np.cos(phi), np.sin(phi)])  # Eq. 3.229
    np.testing.assert_allclose(xdot, [8.9443, 4.4721], atol=5e-5)
    J_V = cf.planar_2r_jacobian(L1, L2, *THETA)[:2] if source == "closed form" else planar_2r.jacobian(THETA)[:2]
    np.testing.assert_allclose(np.linalg.inv(J_V), [[-1.9890, -0.2091], [1.7800, 2.1981]], atol=5e-5)  # Eq. 3.231
    np.testing.assert_allclose(jv_inverse_eq_3_224(*THETA), np.linalg.inv(J_V), atol=1e-12)
    qdot = kin.inverse_velocity(J_V, xdot, method="inverse")
    np.testing.assert_allclose(qdot, [-18.725, 25.751], atol=5e-4)  # Eq. 3.234
    np.testing.assert_allclose(J_V @ qdot, xdot, atol=1e-12)


def test_eq_3_224_is_the_inverse_of_eq_3_208_away_from_singularities():
    rng = np.random.default_rng(3)
    for _ in range(200):
        l1, l2 = rng.uniform(0.1, 2.0, 2)
        t1, t2 = rng.uniform(-np.pi, np.pi, 2)
        if abs(np.sin(t2)) < 0.05:
            continue
        J_V = cf.planar_2r_jacobian(l1, l2, t1, t2)[:2]
        np.testing.assert_allclose(J_V, jv_eq_3_208(t1, t2, l1, l2), atol=1e-14)
        np.testing.assert_allclose(jv_inverse_eq_3_224(t1, t2, l1, l2) @ J_V, np.eye(2), atol=1e-10)


# -- inverse_velocity -------------------------------------------------------------------------------

def random_matrix(rng, m, n, rank=None):
    rank = min(m, n) if rank is None else rank
    return rng.normal(size=(m, rank)) @ rng.normal(size=(rank, n))


@settings(max_examples=200, deadline=None)
@given(m=st.integers(1, 6), n=st.integers(1, 8), seed=st.integers(0, 2**32 - 1))
def test_pinv_transpose_and_dls_against_numpy_and_scipy(m, n, seed):
    rng = np.random.default_rng(seed)
    J, xdot, lam = random_matrix(rng, m, n), rng.normal(size=m), rng.uniform(0.01, 1.0)
    # pinv: the minimum-norm least-squares solution
    np.testing.assert_allclose(kin.inverse_velocity(J, xdot, "pinv"), scipy.linalg.lstsq(J, xdot)[0], atol=1e-8)
    np.testing.assert_allclose(kin.inverse_velocity(J, xdot, "transpose"), J.T @ xdot, atol=1e-12)
    # dls minimises |J q̇ − ẋ|² + λ²|q̇|², the least-squares problem of the stacked [J; λI] q̇ = [ẋ; 0]
    stacked = scipy.linalg.lstsq(np.vstack([J, lam * np.eye(n)]), np.concatenate([xdot, np.zeros(n)]))[0]
    np.testing.assert_allclose(kin.inverse_velocity(J, xdot, "dls", damping=lam), stacked, atol=1e-8)


def test_inverse_matches_scipy_solve_and_batches_match_single_calls():
    rng = np.random.default_rng(4)
    J, xdot = rng.normal(size=(5, 6, 6)), rng.normal(size=(5, 6))
    for method, damping in [("inverse", 0.0), ("pinv", 0.0), ("transpose", 0.0), ("dls", 0.1)]:
        batch = kin.inverse_velocity(J, xdot, method, damping)
        for k in range(5):
            np.testing.assert_allclose(batch[k], kin.inverse_velocity(J[k], xdot[k], method, damping), atol=1e-12)
    for k in range(5):
        np.testing.assert_allclose(kin.inverse_velocity(J[k], xdot[k], "inverse"), scipy.linalg.solve(J[k], xdot[k]),
                                   atol=1e-10)


def test_dls_stays_bounded_at_a_singularity_where_inverse_refuses():
    J_V = cf.planar_2r_jacobian(L1, L2, 0.3, 0.0)[:2]  # stretched out: rank 1
    with pytest.raises(kin.KinematicsError, match="rank 1"):
        kin.inverse_velocity(J_V, [1.0, 0.0], "inverse")
    along_arm = np.array([np.cos(0.3), np.sin(0.3)])  # the direction the tip cannot move
    qdot = kin.inverse_velocity(J_V, along_arm, "dls", damping=0.1)
    assert np.all(np.isfinite(qdot)) and np.linalg.norm(qdot) < 1e-12


@pytest.mark.parametrize("kwargs, message", [
    ({"J": np.ones((2, 3)), "xdot": [1, 1], "method": "inverse"}, "square"),
    ({"J": np.eye(2), "xdot": [1, 1], "method": "dls"}, "damping must be > 0"),
    ({"J": np.eye(2), "xdot": [1, 1], "method": "pinv", "damping": 0.1}, "only to method 'dls'"),
    ({"J": np.eye(2), "xdot": [1, 1], "method": "lu"}, "inverse, pinv, transpose, dls"),
    ({"J": np.eye(2), "xdot": [1, 1, 1]}, "xdot must have shape"),
    ({"J": np.eye(2), "xdot": [1, np.nan]}, "finite"),
    ({"J": np.eye(2), "xdot": [1, 1], "method": "dls", "damping": -1.0}, "damping must be >= 0"),
])
def test_inverse_velocity_rejects_bad_input(kwargs, message):
    with pytest.raises(kin.KinematicsError, match=message):
        kin.inverse_velocity(**kwargs)


# -- null space, manipulability, singularities ------------------------------------------------------

@settings(max_examples=200, deadline=None)
@given(m=st.integers(1, 6), n=st.integers(1, 8), data=st.data())
def test_null_space_is_an_orthonormal_basis_of_the_right_dimension(m, n, data):
    rank = data.draw(st.integers(0, min(m, n)))
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    J = random_matrix(rng, m, n, rank) if rank else np.zeros((m, n))
    N = kin.null_space(J)
    assert N.shape == (n, n - rank)
    np.testing.assert_allclose(J @ N, 0.0, atol=1e-9 * max(1.0, np.abs(J).max()))
    np.testing.assert_allclose(N.T @ N, np.eye(n - rank), atol=1e-12)
    reference = scipy.linalg.null_space(J, rcond=1e-10)  # the same subspace: equal projectors
    np.testing.assert_allclose(N @ N.T, reference @ reference.T, atol=1e-9)


def test_manipulability_is_sqrt_det_j_jt():
    rng = np.random.default_rng(5)
    for m, n in [(2, 2), (3, 5), (6, 6), (6, 7)]:
        J = rng.normal(size=(m, n))
        assert manipulability(J) == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)), rel=1e-10)


def test_robot_manipulability_of_the_ur5_and_the_planar_2r(planar_2r):
    ur5 = kin.load("ur5")
    rng = np.random.default_rng(6)
    for _ in range(20):
        q = ur5.random_q(rng)
        J = ur5.jacobian(q)
        assert ur5.manipulability(q) == pytest.approx(abs(np.linalg.det(J)), rel=1e-9)
        t = rng.uniform(-np.pi, np.pi, 2)
        # det J_V = l1 l2 sin θ2 (the denominator of Eq. 3.224)
        assert planar_2r.manipulability(t, rows=(0, 1)) == pytest.approx(L1 * L2 * abs(np.sin(t[1])), abs=1e-14)


def test_planar_2r_singular_set_is_theta2_in_0_and_pi(planar_2r):
    rng = np.random.default_rng(7)
    for t1 in rng.uniform(-np.pi, np.pi, 20):
        for t2 in (0.0, np.pi, -np.pi):
            assert cf.planar_2r_singular(t2)
            assert planar_2r.is_singular([t1, t2], rows=(0, 1))
            assert planar_2r.manipulability([t1, t2], rows=(0, 1)) < 1e-15
        t2 = rng.uniform(0.1, np.pi - 0.1) * rng.choice([-1, 1])
        assert not cf.planar_2r_singular(t2)
        assert not planar_2r.is_singular([t1, t2], rows=(0, 1))
    # the 6 × 2 Jacobian keeps rank 2 there: the ω row separates the columns (Eq. 3.221)
    assert not planar_2r.is_singular([0.3, 0.0])
    np.testing.assert_array_equal(cf.planar_2r_singular([0.0, 1e-10, 1e-3, np.pi]), [True, True, False, True])


@pytest.mark.parametrize("source", ["ur5", "robots/ur5_dh.toml"])
def test_ur5_wrist_singularity_is_detected(source):
    robot = kin.load(source if source == "ur5" else ROOT / source)
    rng = np.random.default_rng(8)
    for _ in range(10):
        q = robot.random_q(rng)
        q[4] = rng.choice([0.0, np.pi])  # θ5 = 0 or π: joint axes 4 and 6 line up
        assert robot.is_singular(q)
        assert robot.manipulability(q) < 1e-12
        q[4] = rng.uniform(0.3, np.pi - 0.3)
        q[2] = rng.uniform(0.3, np.pi - 0.3)  # away from the elbow singularity too
        assert not robot.is_singular(q)
    q = robot.random_q(rng)
    q[4] = 1e-4
    assert not robot.is_singular(q) and robot.is_singular(q, tol=1e-3)


def test_is_singular_uses_the_smallest_singular_value():
    J = np.diag([1.0, 1e-7])
    assert is_singular(J) and not is_singular(J, tol=1e-8)
    np.testing.assert_array_equal(is_singular(np.stack([J, np.eye(2)])), [True, False])


# -- point velocities (Eqs. 3.192–3.195) ------------------------------------------------------------

def moving_frame(t):
    """{B} moving in {G}: origin, orientation, and a point A moving in {B}."""
    w = np.array([0.3, -1.2, 0.7])  # constant axis and rate: Ω_B^G = w
    R = kin.rotvec_to_matrix(w * t) @ kin.rot_x(0.4)
    p_B = np.array([np.sin(t), t**2, np.cos(2 * t)])
    p_A = np.array([0.2 + t, -0.5 * t**2, 0.1])
    return p_B, R, p_A


def test_point_velocity_equals_finite_differences_of_a_moving_frame():
    def world(s):
        return moving_frame(s)[0] + moving_frame(s)[1] @ moving_frame(s)[2]

    for t in (0.0, 0.7, -1.3):
        h = 1e-6
        numeric = (world(t + h) - world(t - h)) / (2 * h)
        _p_B, R, p_A = moving_frame(t)
        v_B, v_A = np.array([np.cos(t), 2 * t, -2 * np.sin(2 * t)]), np.array([1.0, -t, 0.0])
        got = kin.point_velocity(v_B, R, [0.3, -1.2, 0.7], p_A, v_A)
        np.testing.assert_allclose(got, numeric, atol=1e-8)


def test_point_velocity_special_cases_eq_3_192_and_3_194():
    R, p = kin.rot_z(0.5), np.array([1.0, 2.0, 0.5])
    v, v_A, w = np.array([0.1, 0.2, 0.3]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 2.0])
    np.testing.assert_allclose(kin.point_velocity(v, R, np.zeros(3), p, v_A), v + R @ v_A)  # Eq. 3.192
    np.testing.assert_allclose(kin.point_velocity(np.zeros(3), R, w, p), np.cross(w, R @ p))  # Eq. 3.194
    batch = kin.point_velocity(np.zeros((4, 3)), np.stack([R] * 4), w, p)
    np.testing.assert_allclose(batch, np.tile(np.cross(w, R @ p), (4, 1)))
    with pytest.raises(kin.KinematicsError, match="R_B must be a rotation"):
        kin.point_velocity(v, 2 * R, w, p)


def test_robot_jacobian_column_is_the_point_velocity_of_a_joint(planar_2r):
    # Eq. 3.217 from Eq. 3.194: joint i turning at unit rate moves the tip as ẑ × (P_n − P_{i−1})
    q = np.array([0.4, 1.1])
    tip = planar_2r.fk(q)[:3, 3]
    elbow = planar_2r.fk(q, "frame_1")
    v = kin.point_velocity(np.zeros(3), elbow[:3, :3], elbow[:3, 2], elbow[:3, :3].T @ (tip - elbow[:3, 3]))
    np.testing.assert_allclose(v, planar_2r.jacobian(q)[:3, 1], atol=1e-14)


# -- redundancy: self-motion of the Panda -----------------------------------------------------------

def test_panda_elbow_moves_while_the_hand_stays_put(panda):
    q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785, 0.02, 0.02])
    arm = list(range(7))  # the fingers (joints 8, 9) stay fixed
    path = null_space_motion(panda, q0, steps=60, step=0.01, joints=arm)
    hand0, elbow0 = panda.fk(q0, "panda_hand"), panda.fk(q0, "panda_link4")[:3, 3]
    drift = max(np.abs(panda.fk(q, "panda_hand") - hand0).max() for q in path)
    elbow_moved = np.linalg.norm(panda.fk(path[-1], "panda_link4")[:3, 3] - elbow0)
    assert drift <= 1e-9
    assert elbow_moved > 0.01
    np.testing.assert_array_equal(path[:, 7:], np.tile(q0[7:], (len(path), 1)))
    assert np.all((path >= panda.lower) & (path <= panda.upper))
    # each step is a null-space motion to first order: J_arm Δq is second order in the step
    J = panda.jacobian(path[10])[:, arm]
    dq = path[11, arm] - path[10, arm]
    assert np.linalg.norm(J @ dq) < 1e-3 * np.linalg.norm(dq)


def test_planar_3r_tip_stays_put_while_its_orientation_turns():
    robot = kin.load(ROOT / "robots" / "planar_3r.toml")
    q0 = np.array([0.3, 1.2, -0.8])
    path = null_space_motion(robot, q0, steps=80, step=0.02, rows=(0, 1))  # hold x, y only
    tips = robot.fk_batch(path)
    np.testing.assert_allclose(tips[:, :3, 3], np.tile(tips[0, :3, 3], (len(path), 1)), atol=1e-12)
    phi = np.unwrap(np.arctan2(tips[:, 1, 0], tips[:, 0, 0]))
    assert np.ptp(phi) > 0.3  # the 1-D null space of the 2 × 3 J_V turns the last link


def test_self_motion_needs_a_null_space(planar_2r):
    with pytest.raises(kin.KinematicsError, match="no null space"):
        null_space_motion(planar_2r, [0.3, 0.5], steps=1)
