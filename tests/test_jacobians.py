"""robot.jacobian_dot and robot.analytic_jacobian (kinematics/jacobians.py) against references that are
not the implementation: central finite differences of robot.jacobian / fk / matrix_to_euler along
the user coordinates (continuous, planar and floating joints included), the closed-form 2R Jacobian
of Eq. 3.212 differentiated by hand, and Pinocchio's classical frame acceleration (a different
algorithm: J̇ q̇ is the acceleration at q̈ = 0)."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from samples import MOBILE_ARM

import kinematics as kin
from kinematics import closed_form as cf
from kinematics.spatial.euler import ORDERS, euler_rate_matrix

ROOT = Path(__file__).resolve().parents[1]
H = 1e-6  # finite-difference step [rad or m]; central differences are then good to ~1e-10
FD_TOL = 5e-9
FLYER = """<robot name="flyer">
  <link name="world"/><link name="body"/><link name="arm"/><link name="tip"/>
  <joint name="base" type="floating"><parent link="world"/><child link="body"/></joint>
  <joint name="j1" type="revolute"><parent link="body"/><child link="arm"/><origin xyz="0.1 0.2 0.3" rpy="0.2 0 0.4"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="arm"/><child link="tip"/><origin xyz="0.5 0 0.1"/>
    <axis xyz="1 0 0"/></joint>
</robot>"""
"""A free-flying base carrying a revolute and a continuous joint: rotation-vector coordinates."""


@pytest.fixture(scope="module")
def robots(panda, ur5):
    return {"panda": panda, "ur5": ur5, "mobile_arm": kin.Robot.from_urdf(MOBILE_ARM),
            "flyer": kin.Robot.from_urdf(FLYER)}


@pytest.fixture(scope="module")
def planar_2r():
    return kin.load(ROOT / "robots" / "planar_2r.toml")


def along(f, q, qdot):
    """d/dt f(q + t q̇) at t = 0 by central differences."""
    return (f(q + H * qdot) - f(q - H * qdot)) / (2 * H)


def configurations(robot, rng, n=12):
    for k in range(n):
        q = robot.random_q(rng)
        if robot.name == "flyer" and k < 3:  # rotation vectors next to 0, where the series take over
            q[3:6] = 10.0 ** (-4 * k - 1) * rng.normal(size=3)
        yield q, rng.normal(size=robot.dof)


# -- jacobian_dot --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["panda", "ur5", "mobile_arm", "flyer"])
@pytest.mark.parametrize("reference", ["world", "local"])
def test_jacobian_dot_is_the_derivative_of_the_jacobian_along_qdot(robots, name, reference):
    robot = robots[name]
    rng = np.random.default_rng(1)
    for q, qdot in configurations(robot, rng):
        dJ = robot.jacobian_dot(q, qdot, reference=reference)
        assert dJ.shape == (6, robot.dof)
        expected = along(lambda x: robot.jacobian(x, reference=reference), q, qdot)
        np.testing.assert_allclose(dJ, expected, rtol=0, atol=FD_TOL)


def test_jacobian_dot_of_another_frame(robots):
    robot = robots["mobile_arm"]
    q, qdot = np.array([0.3, -0.2, 0.7, 0.4, 0.1]), np.array([0.5, -1.0, 2.0, 0.3, -0.4])
    for frame in ("upper", "slider", "base"):
        np.testing.assert_allclose(robot.jacobian_dot(q, qdot, frame),
                                   along(lambda x: robot.jacobian(x, frame), q, qdot), atol=FD_TOL)  # noqa: B023


def eq_3_212_dot(l1, l2, t1, t2, d1, d2):
    """Eq. 3.212 differentiated by hand: d/dt of [[−l1 s1 − l2 s12, −l2 s12], [l1 c1 + l2 c12, l2 c12], [1, 1]]."""
    c1, s1, c12, s12, d12 = np.cos(t1), np.sin(t1), np.cos(t1 + t2), np.sin(t1 + t2), d1 + d2
    return np.array([[-l1 * c1 * d1 - l2 * c12 * d12, -l2 * c12 * d12],
                     [-l1 * s1 * d1 - l2 * s12 * d12, -l2 * s12 * d12],
                     [0.0, 0.0]])


def test_jacobian_dot_of_the_planar_2r_arm_is_eq_3_212_differentiated_by_hand(planar_2r):
    rng = np.random.default_rng(2)
    for _ in range(200):
        theta, rates = rng.uniform(-np.pi, np.pi, 2), rng.normal(size=2)
        dJ = planar_2r.jacobian_dot(theta, rates)
        np.testing.assert_allclose(dJ[[0, 1, 5]], eq_3_212_dot(0.5, 0.5, *theta, *rates), rtol=0, atol=1e-15)
        np.testing.assert_array_equal(dJ[[2, 3, 4]], 0.0)
        # and the closed form's own derivative, by differences, agrees with the hand derivation
        fd = along(lambda t: cf.planar_2r_jacobian(0.5, 0.5, *t), theta, rates)
        np.testing.assert_allclose(fd, eq_3_212_dot(0.5, 0.5, *theta, *rates), atol=FD_TOL)


def test_jacobian_dot_times_qdot_is_pinocchios_classical_acceleration(panda, ur5):
    """[p̈; ω̇] = J q̈ + J̇ q̇: with q̈ = 0 the frame's acceleration (forwardKinematics with a = 0 and
    getFrameClassicalAcceleration, a recursive algorithm that never forms J̇) is J̇ q̇."""
    rng = np.random.default_rng(3)
    for robot in (panda, ur5):
        model, data, fid = robot.model, robot.model.createData(), robot.frame_id()
        for _ in range(20):
            q, qdot = robot.random_q(rng), rng.normal(size=robot.dof)
            pin.forwardKinematics(model, data, q, qdot, np.zeros(model.nv))
            pin.updateFramePlacements(model, data)
            a = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).vector
            np.testing.assert_allclose(robot.jacobian_dot(q, qdot) @ qdot, a, atol=1e-12)


def test_jacobian_dot_is_zero_at_rest_and_linear_in_qdot(panda):
    q = panda.random_q(4)
    np.testing.assert_array_equal(panda.jacobian_dot(q, np.zeros(panda.dof)), 0.0)
    u, w = np.random.default_rng(5).normal(size=(2, panda.dof))
    np.testing.assert_allclose(panda.jacobian_dot(q, 2 * u - 3 * w),
                               2 * panda.jacobian_dot(q, u) - 3 * panda.jacobian_dot(q, w), atol=1e-12)


@pytest.mark.parametrize("call, argument", [
    (lambda r: r.jacobian_dot(r.neutral(), np.zeros(3)), "qdot"),
    (lambda r: r.jacobian_dot(r.neutral(), [np.nan] * r.dof), "qdot"),
    (lambda r: r.jacobian_dot([0.0] * 2, np.zeros(r.dof)), "q"),
    (lambda r: r.jacobian_dot(r.neutral(), np.zeros(r.dof), reference="body"), "reference"),
    (lambda r: r.jacobian_dot(r.neutral(), np.zeros(r.dof), frame="nowhere"), "frame"),
    (lambda r: r.analytic_jacobian(r.neutral(), order="ABC"), "order"),
    (lambda r: r.analytic_jacobian(r.neutral(), euler_frame="world"), "euler_frame"),
    (lambda r: r.analytic_jacobian([np.inf] * r.dof), "q"),
    (lambda r: r.analytic_jacobian(r.neutral(), frame="nowhere"), "frame"),
])
def test_bad_input_names_the_argument(ur5, call, argument):
    with pytest.raises(kin.KinematicsError, match=rf"\b{argument}\b"):
        call(ur5)


# -- analytic_jacobian ---------------------------------------------------------------------------

def euler_rates_by_differences(robot, q, order, frame):
    columns = []
    for i in range(robot.dof):
        e = np.zeros(robot.dof)
        e[i] = H
        plus = kin.matrix_to_euler(robot.fk(q + e)[:3, :3], order, frame)
        minus = kin.matrix_to_euler(robot.fk(q - e)[:3, :3], order, frame)
        columns.append(kin.wrap_angle(plus - minus) / (2 * H))
    return np.array(columns).T


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("euler_frame", ["current", "fixed"])
def test_analytic_jacobian_gives_the_rates_of_matrix_to_euler(robots, order, euler_frame):
    rng = np.random.default_rng(ORDERS.index(order))
    for name in ("panda", "mobile_arm", "flyer"):
        robot = robots[name]
        for _ in range(3):
            q = robot.random_q(rng)
            A = robot.analytic_jacobian(q, order=order, euler_frame=euler_frame)
            assert A.shape == (6, robot.dof)
            np.testing.assert_array_equal(A[:3], robot.jacobian(q)[:3])
            np.testing.assert_allclose(A[3:], euler_rates_by_differences(robot, q, order, euler_frame), atol=1e-7)


def test_analytic_jacobian_of_the_planar_2r_arm(planar_2r):
    """Its tip turns about z by φ = θ1 + θ2: for XYZ angles in the current frame γ = φ, so the last row
    is [1, 1] (Eq. 3.210); at ZYZ, R = R_z(φ) is a gimbal lock (β = 0) and the rates do not exist."""
    theta = np.array([0.4, -1.1])
    A = planar_2r.analytic_jacobian(theta, order="XYZ")
    np.testing.assert_allclose(A[[0, 1]], cf.planar_2r_jacobian(0.5, 0.5, *theta)[:2], atol=1e-15)
    np.testing.assert_allclose(A[3:], [[0.0, 0.0], [0.0, 0.0], [1.0, 1.0]], atol=1e-15)
    with pytest.raises(kin.KinematicsError, match="gimbal lock"):
        planar_2r.analytic_jacobian(theta, order="ZYZ")


WRIST = """<robot name="zyx_wrist">
  <link name="base"/><link name="a"/><link name="b"/><link name="hand"/>
  <joint name="yaw" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="pitch" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/></joint>
  <joint name="roll" type="continuous"><parent link="b"/><child link="hand"/><axis xyz="1 0 0"/></joint>
</robot>"""
"""Three joints about z, y′, x″ at one point: q are the hand's ZYX Euler angles (current frame), Eq. 3.77."""


def test_analytic_jacobian_of_a_zyx_wrist_is_the_identity_up_to_gimbal_lock():
    wrist = kin.Robot.from_urdf(WRIST, ee_frame="hand")
    rng = np.random.default_rng(6)
    for beta in [*rng.uniform(-1.5, 1.5, 20), np.pi / 2 - 1e-3, -np.pi / 2 + 1e-6]:
        q = np.array([rng.uniform(-3, 3), beta, rng.uniform(-3, 3)])
        A = wrist.analytic_jacobian(q, order="ZYX")
        np.testing.assert_allclose(A[:3], 0.0, atol=1e-15)  # the hand's origin stays at the base
        np.testing.assert_allclose(A[3:], np.eye(3), atol=1e-9 / np.cos(beta))
    for gap in (1e-2, 1e-4, 1e-6):
        q = np.array([0.3, np.pi / 2 - gap, 0.2])
        assert np.abs(wrist.analytic_jacobian(q, order="ZYX")[3:] - np.eye(3)).max() < 1e-12 / gap
        # with yaw = π/2 the XYZ angles have β = roll: their rates grow like 1/cos β ≈ 1/gap towards that lock
        rates = wrist.analytic_jacobian([np.pi / 2, 0.3, np.pi / 2 - gap], order="XYZ")[3:]
        assert 0.5 / gap < np.abs(rates).max() < 2.0 / gap
    with pytest.raises(kin.KinematicsError, match=r"gimbal lock.*β = ±π/2"):
        wrist.analytic_jacobian([0.3, np.pi / 2, 0.2], order="ZYX")


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("frame", ["current", "fixed"])
def test_euler_rate_matrix_maps_angle_rates_to_angular_velocity(order, frame):
    """ω from Ṙ Rᵀ = [ω]× (finite differences of euler_to_matrix) equals E(α, β, γ) [α̇, β̇, γ̇]."""
    rng = np.random.default_rng(7)
    angles, rates = rng.uniform(-np.pi, np.pi, (50, 3)), rng.normal(size=(50, 3))
    E = euler_rate_matrix(angles, order, frame)
    assert E.shape == (50, 3, 3)
    for a, r, e in zip(angles, rates, E, strict=True):
        W = along(lambda x: kin.euler_to_matrix(x, order, frame), a, r) @ kin.euler_to_matrix(a, order, frame).T
        np.testing.assert_allclose(e @ r, [W[2, 1], W[0, 2], W[1, 0]], atol=1e-8)
        beta = a[1]
        np.testing.assert_allclose(abs(np.linalg.det(e)), abs(np.cos(beta) if order[0] != order[2] else np.sin(beta)),
                                   atol=1e-14)
