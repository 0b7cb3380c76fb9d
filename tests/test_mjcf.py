"""MJCF files load through Pinocchio and agree with MuJoCo's own forward kinematics (``mj_kinematics``,
body poses ``xpos``/``xmat``, site poses ``site_xpos``/``site_xmat``) to 1e-9, root-body poses given
every way MJCF allows included (Pinocchio 4.1 alone drops the first body's pose); joint limits agree with
MuJoCo's ``jnt_range``/``jnt_limited``; malformed or unsupported files are clear errors."""

import pickle

import numpy as np
import pytest

import kinematics as kin

mujoco = pytest.importorskip("mujoco")

TOL = 1e-9
MESH_ASSET = '<asset><mesh name="shell" file="meshes/missing_shell.stl"/></asset>'
MESH_GEOM = '<geom type="mesh" mesh="shell"/>'


def arm(root_pose='pos="0.1 -0.2 0.3" quat="1 0 0 1"', compiler='angle="radian"', extra="", root_joint=""):
    """A three-joint arm (hinge, hinge, slide) with a site at its tip, under a root body posed by ``root_pose``."""
    return f"""<mujoco model="arm">
  <compiler {compiler}/>
  <default>
    <geom type="capsule" size="0.02" rgba="0.8 0.6 0.4 1"/>
    <default class="arm"><joint axis="0 1 0" range="-1.5 1.5"/></default>
  </default>
  {MESH_ASSET}
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="base" {root_pose}>
      {root_joint}
      {MESH_GEOM}
      <geom type="cylinder" size="0.05 0.05"/>
      <body name="upper" pos="0 0 0.1" euler="0.1 0.2 0.3" childclass="arm">
        <joint name="shoulder" axis="0 0 1" range="-3 3"/>
        <geom fromto="0 0 0 0.3 0 0"/>
        <body name="fore" pos="0.3 0 0" axisangle="1 1 0 0.4">
          <joint name="elbow" pos="0.01 0 0"/>
          <geom fromto="0 0 0 0.25 0 0"/>
          <body name="slider" pos="0.25 0 0" xyaxes="0 1 0 -1 0.2 0">
            <joint name="extend" type="slide" axis="1 0 0.5" range="-0.1 0.2"/>
            <geom type="box" size="0.02 0.02 0.02"/>
            <site name="tip" pos="0.05 0 0" zaxis="0 1 1"/>
          </body>
        </body>
      </body>
    </body>
    {extra}
  </worldbody>
</mujoco>"""


def mujoco_poses(text, Q):
    """Per configuration: {body or site name: 4×4 pose} from MuJoCo's own forward kinematics (which needs the
    mesh file that kinematics does without: the mesh is left out)."""
    model = mujoco.MjModel.from_xml_string(text.replace(MESH_ASSET, "").replace(MESH_GEOM, ""))
    data = mujoco.MjData(model)
    out = []
    for q in Q:
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        poses = {}
        for kind, n, pos, mat in ((mujoco.mjtObj.mjOBJ_BODY, model.nbody, data.xpos, data.xmat),
                                  (mujoco.mjtObj.mjOBJ_SITE, model.nsite, data.site_xpos, data.site_xmat)):
            for i in range(n):
                name = mujoco.mj_id2name(model, kind, i)
                if name:
                    H = np.eye(4)
                    H[:3, :3], H[:3, 3] = mat[i].reshape(3, 3), pos[i]
                    poses[name] = H
        out.append(poses)
    return model, out


def assert_matches_mujoco(robot, text, n=20):
    model, reference = mujoco_poses(text, Q := robot.coordinates.sample(np.random.default_rng(1), n))
    assert robot.dof == model.nq
    for q, poses in zip(Q, reference, strict=True):
        for name, H in poses.items():
            np.testing.assert_allclose(robot.fk(q, name), H, atol=TOL, err_msg=name)


def write(tmp_path, text, name="robot.xml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("root_pose", [
    'pos="0.1 -0.2 0.3"',
    'quat="1 0 0 1"',  # unnormalised, as MuJoCo Menagerie's UR5e writes its base
    'pos="0.1 -0.2 0.3" quat="0.3 -0.2 0.9 0.4"',
    'euler="0.4 -0.7 1.1"',
    'axisangle="1 2 -1 0.8"',  # an unnormalised axis
    'xyaxes="0 1 0 -1 0 0.3"',
    'zaxis="0.2 1 1"',
    'pos="1 2 3" zaxis="0 0 -1"',
])
def test_root_body_poses_match_mujoco(tmp_path, root_pose):
    text = arm(root_pose)
    assert_matches_mujoco(kin.load(write(tmp_path, text)), text)


@pytest.mark.parametrize("compiler", [
    'angle="degree"', "", 'angle="radian" eulerseq="ZYX"', 'angle="degree" eulerseq="xYz"',
    'angle="radian" eulerseq="zyx"',
])
def test_angle_units_and_euler_sequences_match_mujoco(tmp_path, compiler):
    text = arm('pos="0 0 0.2" euler="20 -30 45"', compiler)
    robot = kin.load(write(tmp_path, text))
    assert_matches_mujoco(robot, text)
    model = mujoco.MjModel.from_xml_string(text.replace(MESH_ASSET, "").replace(MESH_GEOM, ""))
    lower = np.where(model.jnt_limited, model.jnt_range[:, 0], -np.inf)
    upper = np.where(model.jnt_limited, model.jnt_range[:, 1], np.inf)
    np.testing.assert_allclose(robot.lower, lower, atol=1e-12)
    np.testing.assert_allclose(robot.upper, upper, atol=1e-12)


def test_a_root_joint_and_several_top_level_bodies_match_mujoco(tmp_path):
    extra = ('<body name="other" pos="1 0 0" quat="0 0 0 1"><joint name="swing" axis="1 0 0"/>'
             '<geom type="sphere" size="0.02"/><body name="other_tip" pos="0 0 0.2"/></body>')
    text = arm(root_joint='<joint name="base_yaw" axis="0 0 1" range="-2 2"/>', extra=extra)
    robot = kin.load(write(tmp_path, text))
    assert robot.joint_names == ["base_yaw", "shoulder", "elbow", "extend", "swing"]
    assert_matches_mujoco(robot, text)


def test_bodies_and_sites_are_frames_and_the_algorithms_work(tmp_path):
    text = arm()
    robot = kin.load(write(tmp_path, text))  # the mesh file is missing: kinematics does not need it
    assert {"world", "base", "upper", "fore", "slider", "tip"} <= set(robot.frame_names)
    assert robot.ee_frame == "tip" and robot.name == "arm" and robot.source.kind == "mjcf"  # the site on the tip
    q = robot.random_q(2)
    h = 1e-6
    J = robot.jacobian(q)
    for i in range(robot.dof):  # linear rows against central differences of fk
        dq = np.zeros(robot.dof)
        dq[i] = h
        np.testing.assert_allclose(J[:3, i], (robot.fk(q + dq)[:3, 3] - robot.fk(q - dq)[:3, 3]) / (2 * h), atol=1e-7)
    result = robot.ik(robot.fk(q)[:3, 3], q0=robot.neutral())
    assert result.success
    np.testing.assert_allclose(robot.fk(result.q)[:3, 3], robot.fk(q)[:3, 3], atol=1e-6)
    clone = pickle.loads(pickle.dumps(robot))
    np.testing.assert_array_equal(clone.fk(q), robot.fk(q))
    with pytest.raises(kin.KinematicsError, match="MJCF"):
        robot.to_urdf()


def test_mjcf_text_loads_as_the_file_does(tmp_path):
    text = arm()
    np.testing.assert_array_equal(kin.load(text).fk([0.1, 0.2, 0.05]),
                                  kin.load(write(tmp_path, text)).fk([0.1, 0.2, 0.05]))


def test_includes_expand_inside_the_files_folder(tmp_path):
    body = ('<mujoco><worldbody><body name="b" pos="0 0 1"><joint name="j"/><geom size="0.1"/></body>'
            '</worldbody></mujoco>')
    write(tmp_path, body, "part.xml")
    scene = write(tmp_path, '<mujoco model="scene"><include file="part.xml"/></mujoco>', "scene.xml")
    robot = kin.load(scene)
    assert robot.joint_names == ["j"]
    np.testing.assert_allclose(robot.fk([0.3], "b")[:3, 3], [0, 0, 1], atol=1e-12)
    outside = tmp_path / "sub"
    outside.mkdir()
    write(outside, '<mujoco><include file="../part.xml"/></mujoco>', "escape.xml")
    with pytest.raises(kin.URDFError, match="must name a file inside"):
        kin.load(outside / "escape.xml")


@pytest.mark.parametrize("text, message", [
    ("<mujoco><worldbody><body name='a'></worldbody></mujoco>", "not well-formed"),
    ('<!DOCTYPE m [<!ENTITY x "y">]><mujoco/>', "DOCTYPE"),
    ("<mujoco><compiler angle='grad'/><worldbody/></mujoco>", "angle"),
    ("<mujoco/>", "worldbody"),
    ("<mujoco><worldbody><body><joint type='ball'/><geom size='1'/></body></worldbody></mujoco>", "ball"),
    ("<mujoco><worldbody><body><joint/><joint/><geom size='1'/></body></worldbody></mujoco>", "one joint per body"),
    ("<mujoco><worldbody><frame><body name='a'/></frame></worldbody></mujoco>", "<frame>"),
    ("<mujoco><worldbody><body pos='nan 0 0'/></worldbody></mujoco>", "finite"),
    ("<mujoco><worldbody><body pos='0 0'/></worldbody></mujoco>", "3 numbers"),
    ("<mujoco><worldbody><body><joint axis='0 0 0'/></body></worldbody></mujoco>", "non-zero"),
    ("<mujoco><worldbody><body quat='0 0 0 0'/></worldbody></mujoco>", "non-zero quaternion"),
    ("<mujoco><worldbody><body><joint range='1 -1'/></body></worldbody></mujoco>", "must not exceed"),
    ("<mujoco><worldbody><body name='a'/><body name='a'/></worldbody></mujoco>", "used twice"),
    ("<mujoco><worldbody><body name='world'/></worldbody></mujoco>", "used twice"),
    ("<mujoco><worldbody><body quat='1 0 0 0' euler='0 0 1'/></worldbody></mujoco>", "orientation twice"),
    ("<mujoco><worldbody><body><joint class='nope'/></body></worldbody></mujoco>", "default class"),
])
def test_malformed_or_unsupported_mjcf_is_a_urdf_error(tmp_path, text, message):
    with pytest.raises(kin.URDFError, match=message):
        kin.load(write(tmp_path, text))


def test_mjcf_text_may_not_include_files():
    with pytest.raises(kin.URDFError, match="includes are read only from a file"):
        kin.load("<mujoco><include file='x.xml'/><worldbody/></mujoco>")


def test_a_missing_mjcf_file_is_an_error(tmp_path):
    with pytest.raises(kin.URDFError):
        kin.load(tmp_path / "none.xml")


@pytest.mark.parametrize("text, message", [
    ("<mujoco><worldbody>" + "<body>" * 70 + "</body>" * 70 + "</worldbody></mujoco>", "nest more than"),
    ("<mujoco><worldbody><body>" + "<site/>" * 100_001 + "</body></worldbody></mujoco>", "more than 100000"),
    ("<mujoco><worldbody><body " + " ".join(f"a{i}='1'" for i in range(70)) + "/></worldbody></mujoco>",
     "attributes"),
    ("<mujoco><worldbody>" + "<body><joint/></body>" * 129 + "</worldbody></mujoco>", "degrees of freedom"),
])
def test_size_and_entity_caps_hold_before_pinocchio_sees_the_file(text, message):
    with pytest.raises(kin.URDFError, match=message):
        kin.load(text)


def test_a_free_floating_root_matches_mujoco():
    """User coordinates of a free joint (position, rotation vector) go to MuJoCo as qpos (position, w x y z)."""
    text = arm('pos="0.1 0 0.3" quat="1 2 3 4"', root_joint='<freejoint name="float"/>')
    robot = kin.load(text)
    assert robot.joint_names[:6] == ["float_x", "float_y", "float_z", "float_rx", "float_ry", "float_rz"]
    model = mujoco.MjModel.from_xml_string(text.replace(MESH_ASSET, "").replace(MESH_GEOM, ""))
    data = mujoco.MjData(model)
    for q in robot.random_q_batch(10, 0):
        x = robot.pinocchio_q(q)  # Pinocchio's x y z qx qy qz qw, then the arm
        data.qpos[:] = np.concatenate([x[:3], [x[6], *x[3:6]], x[7:]])
        mujoco.mj_kinematics(model, data)
        for i in range(1, model.nbody):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i)
            np.testing.assert_allclose(robot.fk(q, name)[:3, 3], data.xpos[i], atol=TOL)
            np.testing.assert_allclose(robot.fk(q, name)[:3, :3], data.xmat[i].reshape(3, 3), atol=TOL)


UR5E_LIKE = """<mujoco model="ur5e_like">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="ur5e">
      <joint axis="0 1 0" range="-6.28319 6.28319"/>
      <geom type="capsule" size="0.04 0.05"/>
      <default class="elbow"><joint range="-3.1415 3.1415"/></default>
    </default>
  </default>
  <worldbody>
    <light name="spotlight" mode="targetbodycom" target="wrist_2_link" pos="0 -1 2"/>
    <body name="base" quat="1 0 0 1" childclass="ur5e">
      <geom type="cylinder" size="0.06 0.04"/>
      <body name="shoulder_link" pos="0 0 0.163">
        <joint name="shoulder_pan_joint" axis="0 0 1"/>
        <geom/>
        <body name="upper_arm_link" pos="0 0.138 0" quat="1 0 1 0">
          <joint name="shoulder_lift_joint"/>
          <geom/>
          <body name="forearm_link" pos="0 -0.131 0.425">
            <joint name="elbow_joint" class="elbow"/>
            <geom/>
            <body name="wrist_1_link" pos="0 0 0.392" quat="1 0 1 0">
              <joint name="wrist_1_joint"/>
              <geom/>
              <body name="wrist_2_link" pos="0 0.127 0">
                <joint name="wrist_2_joint" axis="0 0 1"/>
                <geom/>
                <body name="wrist_3_link" pos="0 0 0.1">
                  <joint name="wrist_3_joint"/>
                  <geom/>
                  <site name="attachment_site" pos="0 0.1 0" quat="-1 1 0 0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""


def test_a_menagerie_style_ur5e_matches_mujoco(tmp_path):
    """The UR5e of MuJoCo Menagerie starts with <body name="base" quat="1 0 0 1"> (written here in its style):
    Pinocchio 4.1 alone drops that turn (measured: its attachment site up to 1.24 m from MuJoCo's); load() does not."""
    path = write(tmp_path, UR5E_LIKE)
    robot = kin.load(path)
    assert robot.joint_names[0] == "shoulder_pan_joint" and robot.dof == 6
    assert robot.ee_frame == "attachment_site"  # Menagerie's flange site, not the wrist_3_link body
    assert_matches_mujoco(robot, UR5E_LIKE, n=50)
    model = mujoco.MjModel.from_xml_string(UR5E_LIKE)
    np.testing.assert_allclose(robot.lower, model.jnt_range[:, 0], atol=1e-12)


def test_the_default_end_effector_is_a_site_on_the_tip_link_preferring_end_effector_words(tmp_path):
    two_sites = arm().replace('<site name="tip" pos="0.05 0 0" zaxis="0 1 1"/>',
                              '<site name="camera_mount" pos="0 0.02 0"/><site name="grip_site" pos="0.05 0 0"/>')
    assert kin.load(write(tmp_path, two_sites)).ee_frame == "grip_site"
    elsewhere = arm().replace('<site name="tip" pos="0.05 0 0" zaxis="0 1 1"/>', "").replace(
        '<joint name="elbow" pos="0.01 0 0"/>', '<joint name="elbow" pos="0.01 0 0"/><site name="elbow_site"/>')
    assert kin.load(write(tmp_path, elsewhere)).ee_frame == "slider"  # a site on another link is not the tip
