"""Mobile bases and mobile manipulators in Pinocchio (chapter §3.6.4): description files → URDF with a planar
base joint → FK and Jacobians in user coordinates (x, y, θ, arm joints), and the whole-body Jacobian."""

from pathlib import Path

import numpy as np
import pytest

import kinematics as kin
from kinematics.crosscheck import user_fd_jacobian
from kinematics.descriptions import load_description
from kinematics.descriptions.mobile import MobileBase, MobileManipulator
from kinematics.mobile import (
    DifferentialDrive,
    Omnidirectional,
    Unicycle,
    whole_body_jacobian,
    whole_body_names,
    whole_body_velocity_map,
)

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ROOT / "robots"


@pytest.fixture(scope="module")
def youbot():
    return kin.load(ROBOTS / "youbot_like.toml")


@pytest.fixture(scope="module")
def diff_arm():
    return kin.load(ROBOTS / "diff_drive_manipulator.toml")


def random_q(robot, rng):
    q = robot.random_q(rng)
    q[:2] = rng.uniform(-3, 3, 2)
    return q


def planar(x, y, theta):
    return kin.make_transform(kin.rot_z(theta), [x, y, 0.0])


def test_descriptions_give_the_drive_models_and_coordinates(youbot, diff_arm):
    base = load_description(ROBOTS / "diff_drive_base.toml")
    assert isinstance(base, MobileBase) and base.drive == "differential"
    model = kin.mobile.drive_model(base)
    assert isinstance(model, DifferentialDrive) and model.b == pytest.approx(0.4)
    assert isinstance(kin.mobile.drive_model(load_description(ROBOTS / "youbot_base.toml")), Omnidirectional)
    assert youbot.dof == 8 and diff_arm.dof == 8  # §3.6.4: 3 base + 5 arm
    assert youbot.joint_names == ["base_x", "base_y", "base_theta"] + [f"arm_joint_{i}" for i in range(1, 6)]
    assert youbot.configuration_space().external == ("base_x", "base_y", "base_theta")
    assert str(youbot.configuration_space()).startswith("ℝ² × 𝕊")
    assert kin.load(ROBOTS / "diff_drive_base.toml").dof == 3


@pytest.mark.parametrize("name", ["youbot_like", "diff_drive_manipulator"])
def test_fk_is_the_planar_pose_composed_with_the_mount_and_the_arms_dh_fk(name):
    robot = kin.load(ROBOTS / f"{name}.toml")
    description = load_description(ROBOTS / f"{name}.toml")
    assert isinstance(description, MobileManipulator)
    table = description.arm_table
    rng = np.random.default_rng(30)
    for _ in range(100):
        q = random_q(robot, rng)
        expected = planar(*q[:3]) @ description.mount @ table.fk(q[3:])  # numpy DH product, not Pinocchio
        np.testing.assert_allclose(robot.fk(q), expected, atol=1e-12)
    assert robot.ee_frame == "arm_" + table.ee_frame


def test_jacobians_match_finite_differences(youbot):
    rng = np.random.default_rng(31)
    for _ in range(10):
        q = random_q(youbot, rng)
        for frame in (None, "base_footprint", "arm_frame_3"):
            np.testing.assert_allclose(youbot.jacobian(q, frame), user_fd_jacobian(youbot, q, frame or youbot.ee_frame),
                                       atol=1e-8)
    # base columns are ∂/∂x, ∂/∂y in world axes and ∂/∂θ, whatever the heading
    J = youbot.jacobian(q, "base_footprint")
    np.testing.assert_allclose(J[:, :3], [[1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 1]], atol=1e-15)


def test_whole_body_jacobian_of_a_differential_drive_follows_the_constrained_motion(diff_arm):
    """J_wb (v, ω, q̇_arm) = d/dt FK along the motion the base can really make: an exact step of the drive."""
    model = kin.mobile.drive_model(load_description(ROBOTS / "diff_drive_manipulator.toml"))
    rng = np.random.default_rng(32)
    h = 1e-6
    for _ in range(20):
        q = random_q(diff_arm, rng)
        u, rates = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 5)
        J_wb = whole_body_jacobian(diff_arm, model, q)
        assert J_wb.shape == (6, 7)

        def pose(t, q=q, u=u, rates=rates):
            return diff_arm.fk(np.concatenate([model.step(q[:3], u, t), q[3:] + t * rates]))

        Hp, Hm = pose(h), pose(-h)
        twist = np.concatenate([(Hp[:3, 3] - Hm[:3, 3]) / (2 * h),
                                kin.matrix_to_rotvec(Hp[:3, :3] @ Hm[:3, :3].T) / (2 * h)])
        np.testing.assert_allclose(J_wb @ np.concatenate([u, rates]), twist, atol=1e-8)
        # the base part of T maps (v, ω) into velocities the drive allows (W G = 0, Eq. 3.6)
        T = whole_body_velocity_map(diff_arm, model, q)
        assert model.satisfies_constraints(q[:3], T[:3] @ np.concatenate([u, rates]))
        np.testing.assert_array_equal(T[3:, 2:], np.eye(5))
    assert whole_body_names(diff_arm, model) == ["base_v", "base_omega", *diff_arm.joint_names[3:]]


def test_wheels_of_the_diff_drive_roll_without_slip_at_the_speeds_of_eqs_3_42_3_43(diff_arm):
    """Pinocchio's velocity of each wheel frame under (v, ω): along the wheel's rolling direction, at v ∓ bω/2."""
    model = DifferentialDrive(0.4)
    rng = np.random.default_rng(33)
    for _ in range(10):
        q = random_q(diff_arm, rng)
        v, omega = rng.uniform(-1, 1, 2)
        speeds = dict(zip(("left_wheel", "right_wheel"), model.inverse(v, omega), strict=True))
        for wheel, speed in speeds.items():
            velocity = whole_body_jacobian(diff_arm, model, q, wheel)[:3, :2] @ [v, omega]
            R = diff_arm.fk(q, wheel)[:3, :3]
            assert velocity @ R[:, 1] == pytest.approx(0.0, abs=1e-12)  # no sideways slip (Eq. 3.10)
            assert velocity @ R[:, 0] == pytest.approx(speed, abs=1e-12)
        # the wheel axles (URDF frames' y-axes) meet the instantaneous centre (0, v/ω) in the body frame
        frames = [np.linalg.inv(diff_arm.fk(q, "base_footprint")) @ diff_arm.fk(q, w) for w in speeds]
        result = kin.mobile.instantaneous_center([H[:2, 3] for H in frames], [H[:2, 1] for H in frames])
        assert result.consistent and abs(result.center[0]) < 1e-12


def test_omnidirectional_whole_body_jacobian_is_the_body_twist(youbot):
    model = Omnidirectional()
    rng = np.random.default_rng(34)
    q = random_q(youbot, rng)
    J_local = whole_body_jacobian(youbot, model, q, "base_footprint", reference="local")
    np.testing.assert_allclose(J_local[:, :3], [[1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 1]],
                               atol=1e-15)
    np.testing.assert_allclose(J_local[:, 3:], 0.0, atol=1e-15)  # the arm does not move the base
    assert whole_body_jacobian(youbot, model, q).shape == (6, 8)


def test_whole_body_needs_one_planar_base():
    arm = kin.load(ROBOTS / "youbot_arm.toml")
    with pytest.raises(kin.KinematicsError, match="planar base joint"):
        whole_body_jacobian(arm, Unicycle(), arm.neutral())


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


BASE = """
kind = "mobile_base"
name = "{name}"
drive = "{drive}"
[footprint]
size = [0.6, 0.4, 0.1]
{wheels}
"""


def wheel(name, kind, x, y, yaw=0.0):
    return f'[[wheels]]\nname = "{name}"\ntype = "{kind}"\nposition = [{x}, {y}]\nyaw = {yaw}\nradius = 0.1\n'


def test_ackermann_base_gives_the_bicycle_half_model(tmp_path):
    wheels = (wheel("rl", "fixed", 0, 0.3) + wheel("rr", "fixed", 0, -0.3)
              + wheel("fl", "steered", 1.2, 0.3) + wheel("fr", "steered", 1.2, -0.3))
    path = write(tmp_path, "car.toml", BASE.format(name="car", drive="ackermann", wheels=wheels))
    model = kin.mobile.drive_model(load_description(path))
    assert isinstance(model, kin.mobile.Bicycle) and model.b == pytest.approx(1.2)
    robot = kin.load(path)
    assert robot.dof == 3
    np.testing.assert_allclose(robot.fk([0, 0, 0], "fl")[:3, 3], [1.2, 0.3, 0.1], atol=1e-15)  # wheel centre


@pytest.mark.parametrize("drive, wheels, message", [
    ("differential", wheel("a", "fixed", 0, 0.2) + wheel("b", "fixed", 0, -0.2) + wheel("c", "fixed", 0.3, 0),
     "exactly 2 fixed"),
    ("differential", wheel("a", "fixed", 0.1, 0.2) + wheel("b", "fixed", 0, -0.2), "x = 0"),
    ("differential", wheel("a", "fixed", 0, 0.2, 0.5) + wheel("b", "fixed", 0, -0.2), "yaw"),
    ("differential", wheel("a", "fixed", 0, 0.3) + wheel("b", "fixed", 0, -0.2), "symmetric"),
    ("omnidirectional", wheel("a", "omni", 0, 0.2) + wheel("b", "fixed", 0, -0.2), "only omni and caster"),
    ("ackermann", wheel("a", "fixed", 0, 0.2) + wheel("b", "fixed", 0, -0.2), "steered"),
    ("hover", wheel("a", "omni", 0, 0), "drive must be one of"),
    ("omnidirectional", wheel("a", "mecanum", 0, 0), "type must be one of"),
    ("omnidirectional", wheel("a", "omni", 0, 0) + wheel("a", "omni", 1, 0), "unique"),
    ("omnidirectional", wheel("world", "omni", 0, 0), "unique"),
])
def test_bad_mobile_bases_are_explained(tmp_path, drive, wheels, message):
    path = write(tmp_path, "bad.toml", BASE.format(name="bad", drive=drive, wheels=wheels))
    with pytest.raises(kin.KinematicsError, match=message) as error:
        load_description(path)
    assert str(path) in str(error.value)


ARM_URDF = """<robot name="stick">
  <link name="root"/><link name="tip"/>
  <joint name="hinge" type="revolute"><parent link="root"/><child link="tip"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_manipulator_with_a_urdf_arm_and_the_errors_of_its_references(tmp_path):
    write(tmp_path, "arm.urdf", ARM_URDF)
    write(tmp_path, "base.toml", BASE.format(name="base", drive="omnidirectional", wheels=wheel("w", "omni", 0, 0)))
    text = ('kind = "mobile_manipulator"\nname = "mm"\nbase = "base.toml"\n'
            '[arm]\ndescription = "arm.urdf"\nxyz = [0.2, 0, 0.3]\n')
    robot = kin.load(write(tmp_path, "mm.toml", text))
    assert robot.joint_names == ["base_x", "base_y", "base_theta", "hinge"] and robot.ee_frame == "tip"
    q = np.array([1.0, 2.0, 0.5, 0.4])
    expected = (planar(1.0, 2.0, 0.5) @ kin.make_transform(p=[0.2, 0, 0.3])
                @ kin.make_transform(kin.rot_y(0.4), [0, 0, 0.1]))
    np.testing.assert_allclose(robot.fk(q), expected, atol=1e-14)
    with pytest.raises(kin.KinematicsError, match="kind = \"mobile_base\""):
        load_description(write(tmp_path, "mm2.toml", text.replace('base = "base.toml"', 'base = "mm.toml"')))
    with pytest.raises(kin.KinematicsError, match="not found"):
        load_description(write(tmp_path, "mm3.toml", text.replace('base = "base.toml"', 'base = "none.toml"')))
    write(tmp_path, "clash.urdf", ARM_URDF.replace('"tip"', '"w"'))  # the arm's tip is named like the base's wheel
    clash = text.replace("arm.urdf", "clash.urdf")
    with pytest.raises(kin.KinematicsError, match=r"clash.*w.*prefix"):
        load_description(write(tmp_path, "mm4.toml", clash))
    prefixed = kin.load(write(tmp_path, "mm5.toml", clash.replace("[arm]\n", '[arm]\nprefix = "arm_"\n')))
    assert prefixed.joint_names[3] == "arm_hinge" and "arm_w" in prefixed.frame_names
    with pytest.raises(kin.KinematicsError, match=r"\.toml.*or a \.urdf"):
        load_description(write(tmp_path, "mm6.toml", text.replace("arm.urdf", "arm.sdf")))


def test_an_unknown_drive_is_named_not_a_key_error():
    """A base built in code (not read from a file) with a drive the package has no model for."""
    wheels = (load_description(ROBOTS / "diff_drive_base.toml").wheels)
    with pytest.raises(kin.KinematicsError, match="drive must be one of differential, ackermann, omnidirectional"):
        MobileBase("hover", "hovercraft", wheels, (0.5, 0.3, 0.1), (0.0, 0.0, 0.05))

    class Described:  # what drive_model reads of a description
        drive, drive_length = "hovercraft", 0.4

    with pytest.raises(kin.KinematicsError, match=r"description\.drive must be one of"):
        kin.mobile.drive_model(Described())
