"""Configuration spaces (§3.6): factors, external and internal variables, two-joint topologies."""

import numpy as np
import pytest

import kinematics as kin


def two_joint_robot(first: str, second: str, offset: str = "1 0 0", axis2: str = "0 0 1") -> kin.Robot:
    limit = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
    return kin.Robot.from_urdf(f"""<robot name="two">
      <link name="l0"/><link name="l1"/><link name="l2"/>
      <joint name="j1" type="{first}"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/>{limit}</joint>
      <joint name="j2" type="{second}"><parent link="l1"/><child link="l2"/><origin xyz="{offset}"/>
        <axis xyz="{axis2}"/>{limit}</joint>
    </robot>""")


@pytest.mark.parametrize(
    "first, second, offset, axis2, topology, text, pair",
    [
        ("prismatic", "prismatic", "1 0 0", "1 0 0", "plane", "ℝ²", False),
        ("revolute", "prismatic", "1 0 0", "1 0 0", "cylinder", "𝕊 × ℝ", False),
        ("prismatic", "revolute", "1 0 0", "0 0 1", "cylinder", "ℝ × 𝕊", False),
        ("revolute", "revolute", "1 0 0", "0 0 1", "torus", "𝕊 × 𝕊", False),  # planar 2R: parallel axes (Fig. 3.19)
        # a pan-tilt: the axes meet at a point, yet both angles wrap on their own — a torus, not a sphere
        ("revolute", "continuous", "0 0 1", "0 1 0", "torus", "𝕊 × 𝕊", True),
        ("revolute", "revolute", "1 0 0", "0 1 0", "torus", "𝕊 × 𝕊", False),  # skew axes: no common point
    ],
)
def test_two_joint_topologies(first, second, offset, axis2, topology, text, pair):
    space = two_joint_robot(first, second, offset, axis2).configuration_space()
    assert space.topology == topology
    assert str(space) == text
    assert space.spherical_pair is pair
    assert space.dimension == 2 and space.external == ()


def test_a_pan_tilt_is_a_torus_that_covers_the_sphere_of_directions_twice():
    # T² = 𝕊 × 𝕊 → 𝕊²: (pan, tilt) ↦ the tilt link's x axis. Hand derivation for pan about z, tilt about the
    # turned y: d = Rz(pan) Ry(tilt) e_x = (cos pan cos tilt, sin pan cos tilt, −sin tilt).
    robot = two_joint_robot("continuous", "continuous", "0 0 1", "0 1 0")
    assert robot.configuration_space().topology == "torus"
    rng = np.random.default_rng(4)
    for pan, tilt in rng.uniform(-np.pi, np.pi, (50, 2)):
        d = np.array([np.cos(pan) * np.cos(tilt), np.sin(pan) * np.cos(tilt), -np.sin(tilt)])
        np.testing.assert_allclose(robot.fk([pan, tilt], "l2")[:3, 0], d, atol=1e-12)
        # a second, distinct point of the torus points the same way: the map is 2-to-1 (not a homeomorphism)
        other = np.array([pan + np.pi, np.pi - tilt])
        np.testing.assert_allclose(robot.fk(other, "l2")[:3, 0], d, atol=1e-12)
        assert np.abs(kin.wrap_angle(other - [pan, tilt])).max() > 1e-3
    # the whole circle tilt = π/2 (a loop on the torus that cannot shrink) goes to one point, the pole
    poles = np.array([robot.fk([pan, np.pi / 2], "l2")[:3, 0] for pan in np.linspace(-np.pi, np.pi, 13)])
    np.testing.assert_allclose(poles, np.tile([0, 0, -1], (13, 1)), atol=1e-12)


def test_a_mobile_manipulator_has_external_and_internal_variables():
    # a youBot-like base on the floor (x, y, θ) carrying a five-joint arm: 3 + 5 = 8 (§3.6.4)
    joints = "".join(
        f'<joint name="a{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/>'
        f'<origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>'
        for i in range(1, 6)
    )
    links = "".join(f'<link name="l{i}"/>' for i in range(6))
    robot = kin.Robot.from_urdf(f"""<robot name="youbot_like"><link name="floor"/>{links}
      <joint name="base" type="planar"><parent link="floor"/><child link="l0"/><axis xyz="0 0 1"/></joint>
      {joints}</robot>""")
    space = robot.configuration_space()
    assert robot.dof == space.dimension == 8
    assert space.external == ("base_x", "base_y", "base_theta")  # ℝ² × 𝕊, Eq. 3.153
    assert space.internal == ("a1", "a2", "a3", "a4", "a5")
    assert str(space) == "ℝ² × " + " × ".join(["𝕊"] * 6) and space.topology is None  # six circles, not 𝕊⁶


def test_real_robots_are_products_of_circles_and_lines():
    panda = kin.load("panda").configuration_space()
    assert str(panda) == " × ".join(["𝕊"] * 7 + ["ℝ²"])  # seven revolute joints, two prismatic fingers (Eq. 3.155)
    assert panda.internal == tuple(kin.load("panda").joint_names)


def test_differences_of_angles_wrap_around_and_lengths_do_not():
    space = two_joint_robot("revolute", "prismatic").configuration_space()
    d = space.difference([np.pi - 0.1, 0.5], [-np.pi + 0.1, -0.5])
    np.testing.assert_allclose(d, [-0.2, 1.0], atol=1e-12)
    rng = np.random.default_rng(0)
    q0, q1 = rng.uniform(-10, 10, (2, 1000, 2))
    d = space.difference(q1, q0)
    assert ((d[:, 0] > -np.pi) & (d[:, 0] <= np.pi)).all()
    np.testing.assert_allclose(np.cos(q0[:, 0] + d[:, 0]), np.cos(q1[:, 0]), atol=1e-12)
    np.testing.assert_allclose(d[:, 1], q1[:, 1] - q0[:, 1])
    with pytest.raises(kin.KinematicsError, match="q1"):
        space.difference([1.0], [0.0, 0.0])


FREE_FLYER = """<robot name="flyer"><link name="world"/><link name="body"/><link name="arm"/>
  <joint name="float" type="floating"><parent link="world"/><child link="body"/><origin xyz="0 0 0.5"/></joint>
  <joint name="j" type="revolute"><parent link="body"/><child link="arm"/><origin xyz="0.3 0 0.1"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""


def test_a_free_flying_base_is_r3_times_so3_with_rotation_vector_coordinates():
    from kinematics.crosscheck import user_fd_jacobian

    robot = kin.Robot.from_urdf(FREE_FLYER)
    space = robot.configuration_space()
    assert str(space) == "ℝ³ × SO(3) × 𝕊"  # Eq. 3.156 with one revolute joint
    assert space.external == tuple(f"float_{c}" for c in ("x", "y", "z", "rx", "ry", "rz"))
    assert robot.dof == 7 and robot.model.nq == 8  # one coordinate per degree of freedom, not a quaternion
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = np.concatenate([rng.uniform(-2, 2, 3), rng.normal(0, 1.2, 3), rng.uniform(-1, 1, 1)])
        H = kin.make_transform(kin.rotvec_to_matrix(q[3:6]), q[:3] + np.array([0, 0, 0.5]))
        H = H @ kin.make_transform(kin.rot_y(q[6]), [0.3, 0, 0.1])
        np.testing.assert_allclose(robot.fk(q, "arm"), H, atol=1e-13)
        np.testing.assert_allclose(robot.jacobian(q, "arm"), user_fd_jacobian(robot, q, "arm"), atol=1e-7)
    # orientation differences are turns, not coordinate differences
    q0, q1 = np.zeros(7), np.zeros(7)
    q0[3:6], q1[3:6] = [0, 0, 3.0], [0, 0, -3.0]  # nearly opposite rotation vectors, 0.28 rad apart
    np.testing.assert_allclose(space.difference(q1, q0)[3:6], [0, 0, 2 * np.pi - 6.0], atol=1e-12)


def test_random_orientations_of_a_free_flyer_cover_so3_uniformly():
    robot = kin.Robot.from_urdf(FREE_FLYER)
    rng = np.random.default_rng(1)
    R = np.array([kin.rotvec_to_matrix(robot.random_q(rng)[3:6]) for _ in range(4000)])
    # uniform on SO(3) (Haar measure): E[R] = 0, and the rotation angle has density (1 − cos θ)/π on [0, π]
    np.testing.assert_allclose(R.mean(axis=0), 0.0, atol=0.05)
    angles = np.arccos(np.clip((np.trace(R, axis1=1, axis2=2) - 1) / 2, -1, 1))
    assert abs(np.mean(angles) - (np.pi / 2 + 2 / np.pi)) < 0.05  # mean angle of a uniform rotation
