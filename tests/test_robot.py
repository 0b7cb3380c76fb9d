"""Robot: loading, user coordinates, FK and Jacobians through Pinocchio, checked independently.

References: finite differences in user coordinates and on Pinocchio's manifold, yourdfpy's
forward kinematics of the same URDF, and poses written out by hand for small URDFs.
"""

import numpy as np
import pinocchio as pin
import pytest
from samples import MOBILE_ARM

import kinematics as kin
from kinematics.crosscheck import user_fd_jacobian
from kinematics.robot.example_robot_data import ROBOTS, share_dir


@pytest.fixture(scope="module")
def mobile_arm():
    return kin.Robot.from_urdf(MOBILE_ARM)


def test_user_coordinates_have_one_number_per_degree_of_freedom(mobile_arm):
    assert mobile_arm.dof == 5
    assert mobile_arm.joint_names == ["base_x", "base_y", "base_theta", "shoulder", "slide"]
    assert mobile_arm.model.nq == 7 and mobile_arm.model.nv == 5  # planar (4) + continuous (2) + prismatic (1)
    np.testing.assert_array_equal(mobile_arm.lower, [-np.inf, -np.inf, -np.inf, -np.inf, 0.0])
    np.testing.assert_array_equal(mobile_arm.upper, [np.inf, np.inf, np.inf, np.inf, 0.4])


def test_fk_of_a_planar_base_continuous_and_prismatic_chain_equals_the_hand_product(mobile_arm):
    rng = np.random.default_rng(1)
    for _ in range(50):
        x, y, theta, shoulder, slide = q = mobile_arm.random_q(rng)
        H = kin.make_transform(kin.rot_z(theta), [x, y, 0.1])
        H = H @ kin.make_transform(kin.rot_y(shoulder), [0.2, 0, 0.3])
        H = H @ kin.make_transform(kin.euler_to_matrix([0.3, 0.2, 0.1], "XYZ", "fixed"), [0, 0, 0.5])
        H = H @ kin.make_transform(p=[slide + 0.1, 0, 0])
        np.testing.assert_allclose(mobile_arm.fk(q, "tip"), H, atol=1e-14)
    assert mobile_arm.ee_frame == "tip"


def test_user_coordinates_round_trip_through_pinocchio(mobile_arm):
    rng = np.random.default_rng(2)
    Q = mobile_arm.random_q_batch(100, rng)
    back = mobile_arm.coordinates.from_pinocchio(mobile_arm.coordinates.to_pinocchio(Q))
    np.testing.assert_allclose(back, Q, atol=1e-14)
    q_pin = mobile_arm.pinocchio_q(Q[0])
    assert np.isclose(q_pin[2] ** 2 + q_pin[3] ** 2, 1.0) and np.isclose(q_pin[4] ** 2 + q_pin[5] ** 2, 1.0)


@pytest.mark.parametrize("name", ["mobile_arm", "panda", "ur5", "double_pendulum_continuous", "tiago_no_hand"])
def test_jacobian_equals_finite_differences_in_user_coordinates(name, mobile_arm):
    robot = mobile_arm if name == "mobile_arm" else kin.load(name)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = robot.random_q(rng) + rng.normal(0.0, 0.5, robot.dof) * np.isinf(robot.upper)
        np.testing.assert_allclose(robot.jacobian(q), user_fd_jacobian(robot, q, robot.ee_frame), atol=1e-7)


def test_local_jacobian_is_the_world_one_in_frame_axes(panda):
    rng = np.random.default_rng(4)
    for _ in range(20):
        q = panda.random_q(rng)
        R = panda.fk(q)[:3, :3]
        J_world, J_local = panda.jacobian(q), panda.jacobian(q, reference="local")
        np.testing.assert_allclose(J_local[:3], R.T @ J_world[:3], atol=1e-13)
        np.testing.assert_allclose(J_local[3:], R.T @ J_world[3:], atol=1e-13)


def test_continuous_joints_against_pinocchio_manifold_finite_differences():
    robot = kin.load("double_pendulum_continuous")
    model, data = robot.model, robot.data
    fid = robot.model.getFrameId(robot.ee_frame)
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.uniform(-10, 10, robot.dof)  # any finite q, far outside (−π, π]
        q_pin = robot.pinocchio_q(q)
        J_world = robot.jacobian(q)
        h = 1e-6
        for k in range(model.nv):
            step = np.zeros(model.nv)
            step[k] = h
            pin.forwardKinematics(model, data, pin.integrate(model, q_pin, step))
            plus = pin.updateFramePlacement(model, data, fid).copy()
            pin.forwardKinematics(model, data, pin.integrate(model, q_pin, -step))
            minus = pin.updateFramePlacement(model, data, fid).copy()
            np.testing.assert_allclose(J_world[:3, k], (plus.translation - minus.translation) / (2 * h), atol=1e-8)
            np.testing.assert_allclose(J_world[3:, k], pin.log3(plus.rotation @ minus.rotation.T) / (2 * h), atol=1e-8)


def test_fk_agrees_with_yourdfpy_for_every_frame(ur5):
    import io

    import yourdfpy

    urdf = yourdfpy.URDF.load(io.BytesIO(ur5.to_urdf().encode()), load_meshes=False)
    rng = np.random.default_rng(6)
    for _ in range(10):
        q = ur5.random_q(rng)
        urdf.update_cfg(dict(zip(ur5.joint_names, q, strict=True)))
        poses = ur5.fk_frames(q)
        for link in urdf.link_map:
            np.testing.assert_allclose(poses[link], urdf.get_transform(link, urdf.base_link), atol=1e-12)


def test_fk_frames_and_fk_batch_agree_with_fk(panda):
    rng = np.random.default_rng(7)
    Q = panda.random_q_batch(25, rng)
    batch = panda.fk_batch(Q, "panda_link5")
    assert batch.shape == (25, 4, 4)
    for q, H in zip(Q, batch, strict=True):
        np.testing.assert_allclose(H, panda.fk(q, "panda_link5"), rtol=0, atol=1e-12)
        frames = panda.fk_frames(q)
        assert set(frames) == set(panda.frame_names)
        np.testing.assert_array_equal(frames[panda.ee_frame], panda.fk(q))


FLYER = """<robot name="flyer"><link name="world"/><link name="body"/><link name="arm"/>
  <joint name="float" type="floating"><parent link="world"/><child link="body"/><origin xyz="0 0 0.5"/></joint>
  <joint name="j" type="revolute"><parent link="body"/><child link="arm"/><origin xyz="0.3 0 0.1"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""


@pytest.mark.parametrize("source", ["panda", "tiago", "robots/stanford_arm.toml", "mobile_arm", "flyer"])
def test_jacobian_batch_agrees_with_jacobian(source, mobile_arm):
    # revolute, prismatic, continuous and planar joints go through ChainFK's columns (Eq. 3.216);
    # a free-flying base through the loop over robot.jacobian
    robot = {"mobile_arm": mobile_arm, "flyer": kin.Robot.from_urdf(FLYER)}.get(source) or kin.load(source)
    rng = np.random.default_rng(8)
    Q = robot.random_q_batch(40, rng)
    frame = robot.frame_names[len(robot.frame_names) // 2]  # a frame partway along as well as the default
    for reference in ("world", "local"):
        for f in (None, frame):
            batch = robot.jacobian_batch(Q, f, reference)
            assert batch.shape == (40, 6, robot.dof)
            one_by_one = np.array([robot.jacobian(q, f, reference) for q in Q])
            np.testing.assert_allclose(batch, one_by_one, rtol=0, atol=1e-12)
    with pytest.raises(kin.KinematicsError, match="Q"):
        robot.jacobian_batch(Q[:, :-1])
    with pytest.raises(kin.KinematicsError, match="reference"):
        robot.jacobian_batch(Q, reference="body")


def test_results_are_copies_not_views_into_pinocchio_data(panda):
    q = panda.neutral()
    H = panda.fk(q)
    H[:] = 0.0
    assert panda.fk(q)[3, 3] == 1.0
    lower = panda.lower
    lower[:] = 99.0
    assert panda.lower[0] != 99.0


def test_end_effector_defaults_to_the_tip_of_the_longest_serial_chain(panda, ur5):
    assert panda.ee_frame == "panda_hand"  # the fingers branch off the hand
    assert ur5.ee_frame == "tool0"
    assert kin.load("kinova").ee_frame == "j2s6s200_end_effector"
    assert kin.Robot.from_urdf(MOBILE_ARM, ee_frame="upper").ee_frame == "upper"


@pytest.mark.parametrize(("name", "tool"), [("tiago", "hand_tool_link"), ("tiago_dual", "hand_right_tool_link")])
def test_a_hands_fingers_are_not_the_end_effector(name, tool):
    robot = kin.load(name)
    assert robot.ee_frame == tool  # not the tip of its longest finger (hand_ring_flex_3_link)
    q = robot.random_q(0)
    moved = q.copy()
    moved[[i for i, joint in enumerate(robot.joint_names) if "hand_" in joint]] += 0.3
    np.testing.assert_allclose(robot.fk(moved), robot.fk(q), atol=1e-12)  # the fingers do not move the tool frame


def test_limits_neutral_and_random_configurations(panda):
    model = panda.model
    np.testing.assert_array_equal(panda.lower, model.lowerPositionLimit)
    np.testing.assert_array_equal(panda.upper, model.upperPositionLimit)
    np.testing.assert_array_equal(panda.neutral(), pin.neutral(model))
    rng = np.random.default_rng(8)
    Q = panda.random_q_batch(500, rng)
    assert ((panda.lower <= Q) & (panda.upper >= Q)).all()
    np.testing.assert_array_equal(panda.random_q(3), panda.random_q(3))


def test_every_example_robot_data_robot_loads():
    for name in ROBOTS:
        robot = kin.load(name)
        q = robot.random_q(0)
        assert robot.fk(q).shape == (4, 4)
        assert robot.jacobian(q).shape == (6, robot.dof)
        assert len(robot.joint_names) == robot.dof


def test_load_accepts_a_path_and_text_equally(tmp_path):
    path = tmp_path / "mobile_arm.urdf"
    path.write_text(MOBILE_ARM)
    from_path, from_text = kin.load(str(path)), kin.load(MOBILE_ARM)
    q = from_path.random_q(0)
    np.testing.assert_array_equal(from_path.fk(q), from_text.fk(q))
    assert from_path.name == "mobile_arm"


@pytest.mark.parametrize("source", ["no_such_robot", "/nonexistent/robot.urdf", "<robot name='x'>", "plain words"])
def test_load_rejects_what_is_not_a_model(source):
    with pytest.raises(kin.URDFError):
        kin.load(source)


@pytest.mark.parametrize("source", ["", " \n", b""])
def test_an_empty_source_is_called_empty_not_a_folder(source):
    with pytest.raises(kin.URDFError, match="source is empty"):  # Path("") is the working folder
        kin.load(source)


def test_unknown_frames_and_bad_arguments_are_named_with_the_valid_choices(panda):
    with pytest.raises(kin.KinematicsError, match="panda_hand"):
        panda.fk(panda.neutral(), "no_such_frame")
    with pytest.raises(kin.KinematicsError, match="world, local"):
        panda.jacobian(panda.neutral(), reference="global")
    with pytest.raises(kin.KinematicsError, match=r"q must have shape \(9,\)"):
        panda.fk(np.zeros(7))
    with pytest.raises(kin.KinematicsError, match="finite"):
        panda.fk(np.full(9, np.nan))
    with pytest.raises(kin.KinematicsError, match="ee_frame"):
        kin.Robot.from_urdf(MOBILE_ARM, ee_frame="nowhere")


def test_meshes_resolve_inside_their_package(panda, tmp_path):
    mesh = panda.mesh_path("package://example-robot-data/robots/panda_description/meshes/collision/link0.stl")
    assert mesh.is_file() and mesh.is_relative_to(share_dir())
    with pytest.raises(kin.URDFError, match="tried"):
        panda.mesh_path("package://example-robot-data/robots/panda_description/meshes/missing.stl")
    with pytest.raises(kin.URDFError, match="escapes"):
        panda.mesh_path("package://example-robot-data/../../../../../etc/passwd")
    with pytest.raises(kin.URDFError, match="absolute"):
        panda.mesh_path("/etc/passwd")
    (tmp_path / "pkg" / "urdf").mkdir(parents=True)
    (tmp_path / "pkg" / "package.xml").write_text("<package/>")
    (tmp_path / "pkg" / "meshes").mkdir()
    (tmp_path / "pkg" / "meshes" / "a.stl").write_text("solid a\nendsolid a\n")
    urdf = tmp_path / "pkg" / "urdf" / "r.urdf"
    urdf.write_text(MOBILE_ARM)
    robot = kin.Robot.from_urdf(urdf)
    assert robot.mesh_path("../meshes/a.stl") == (tmp_path / "pkg" / "meshes" / "a.stl").resolve()
    assert robot.mesh_path("package://pkg/meshes/a.stl") == (tmp_path / "pkg" / "meshes" / "a.stl").resolve()
    with pytest.raises(kin.URDFError, match="escapes"):
        robot.mesh_path("../../outside.stl")
    explicit = kin.Robot.from_urdf(MOBILE_ARM, package_dirs=[tmp_path])
    assert explicit.mesh_path("package://pkg/meshes/a.stl").is_file()


def test_to_urdf_rebuilds_the_same_robot(ur5):
    again = kin.Robot.from_urdf(ur5.to_urdf())
    q = ur5.random_q(9)
    np.testing.assert_array_equal(again.fk(q), ur5.fk(q))


def test_every_method_follows_a_new_ee_frame_at_once():
    robot = kin.load("ur5")
    q = robot.random_q(4)
    wrist = robot.fk(q, "wrist_1_link")
    robot.ee_frame = "wrist_1_link"
    assert robot.ee_frame == "wrist_1_link"
    for H in (robot.fk(q), robot.fk(list(q)), robot.fk_batch(q[None])[0], robot.fk_frames(q)["wrist_1_link"]):
        np.testing.assert_allclose(H, wrist, atol=1e-12)
    np.testing.assert_allclose(robot.jacobian(q), robot.jacobian(q, "wrist_1_link"), atol=1e-12)
    np.testing.assert_allclose(robot.jacobian(list(q)), robot.jacobian(q, "wrist_1_link"), atol=1e-12)
    np.testing.assert_allclose(robot.jacobian_batch(q[None])[0], robot.jacobian(q, "wrist_1_link"), atol=1e-12)
    result = robot.ik(wrist[:3, 3], rng=0)
    assert result.success
    np.testing.assert_allclose(robot.fk(result.q, "wrist_1_link")[:3, 3], wrist[:3, 3], atol=1e-6)
    with pytest.raises(kin.KinematicsError, match="ee_frame"):
        robot.ee_frame = "no_such_link"
    assert robot.ee_frame == "wrist_1_link"


def test_a_missing_file_is_called_missing_and_a_misspelt_name_gets_the_nearest(tmp_path):
    with pytest.raises(kin.URDFError, match=r"robot file not found: .*nothere\.urdf$"):
        kin.load(str(tmp_path / "nothere.urdf"))
    with pytest.raises(kin.URDFError, match=r"not found: .*puma560\.toml \(kin\.load\('puma560'\)"):
        kin.load(tmp_path / "robots" / "puma560.toml")  # a checkout's robots/ path, run elsewhere
    with pytest.raises(kin.URDFError, match="did you mean 'panda'") as info:
        kin.load("Panda")
    assert "ur5" in str(info.value)  # the names are still listed
    with pytest.raises(kin.URDFError) as info:
        kin.load("zzzz")
    assert "did you mean" not in str(info.value)


def test_load_takes_a_dh_table():
    table = kin.robot_to_dh(kin.load("puma560"))
    robot, reference = kin.load(table), kin.Robot.from_dh(table)
    q = reference.random_q(3)
    np.testing.assert_array_equal(robot.fk(q), reference.fk(q))
    assert kin.load(table, ee_frame=reference.frame_names[1]).ee_frame == reference.frame_names[1]


def test_pinocchios_q_given_for_the_user_coordinates_is_told_how_to_convert():
    robot = kin.load("kinova")  # continuous joints: nq 9, dof 6
    q_pin = pin.neutral(robot.model)
    for call in (robot.fk, robot.jacobian, lambda q: robot.fk_batch(q[None]), lambda q: robot.jacobian_batch(q[None])):
        with pytest.raises(kin.KinematicsError, match=r"9 is Pinocchio's nq; robot\.coordinates\.from_pinocchio"):
            call(q_pin)
    q = robot.coordinates.from_pinocchio(q_pin)  # the hint's conversion gives the same pose
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q_pin)
    np.testing.assert_allclose(robot.fk(q), data.oMf[robot.frame_id(None)].homogeneous, atol=1e-12)
    with pytest.raises(kin.KinematicsError) as info:  # another wrong length: no hint
        robot.fk(np.zeros(7))
    assert "nq" not in str(info.value)
