"""xacro files: the two test packages in tests/data/xacro expand to the URDF written out by hand below
(poses to 1e-12), ``$(find)`` searches package_dirs, the file's surroundings and ROS_PACKAGE_PATH, and
bad input (missing package, bad argument, malformed file, an include outside the packages) is a
KinematicsError naming it."""

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

import kinematics as kin
from kinematics.cli import main
from kinematics.urdf.xacro import expand_xacro

DATA = Path(__file__).resolve().parent / "data" / "xacro"
ROBOT = DATA / "robot_description" / "urdf" / "robot.urdf.xacro"
XACRO_NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'


def expected_urdf(prefix="", with_tool=True):
    """The URDF robot.urdf.xacro stands for, written out by hand from the macros and limits.yaml."""
    p = prefix
    lengths, pitches, axes = (0.1, 0.3, 0.25), (math.pi / 2, 0.0, math.pi / 2), ("0 0 1", "0 1 0", "0 1 0")
    limits = ((-3.14159, 3.14159), (-math.pi / 2, math.pi / 2), (-2.0, 2.5))
    parts = [f'<robot name="xacro_arm"><link name="world"/><link name="{p}base"/>',
             f'<joint name="{p}base_joint" type="fixed"><parent link="world"/><child link="{p}base"/>'
             f'<origin xyz="0 0 0.05" rpy="0 0 {math.pi / 4!r}"/></joint>']
    parent = f"{p}base"
    for i in range(3):
        parts.append(f'<link name="{p}link{i + 1}"/><joint name="{p}joint{i + 1}" type="revolute">'
                     f'<parent link="{parent}"/><child link="{p}link{i + 1}"/>'
                     f'<origin xyz="0 0 {lengths[i]!r}" rpy="0 {pitches[i]!r} 0"/><axis xyz="{axes[i]}"/>'
                     f'<limit lower="{limits[i][0]!r}" upper="{limits[i][1]!r}" effort="10" velocity="3.15"/></joint>')
        parent = f"{p}link{i + 1}"
    tip, offset = ("tool", 0.1) if with_tool else ("flange", 0.01)
    parts.append(f'<link name="{p}{tip}"/><joint name="{p}{tip}_joint" type="fixed"><parent link="{p}link3"/>'
                 f'<child link="{p}{tip}"/><origin xyz="{offset!r} 0 0"/></joint></robot>')
    return kin.Robot.from_urdf("".join(parts))


def assert_same_robot(robot, expected):
    assert robot.joint_names == expected.joint_names and robot.ee_frame == expected.ee_frame
    assert set(expected.frame_names) <= set(robot.frame_names)
    np.testing.assert_allclose(robot.lower, expected.lower, atol=1e-12)
    np.testing.assert_allclose(robot.upper, expected.upper, atol=1e-12)
    for q in np.random.default_rng(0).uniform(-2, 2, (20, 3)):
        for frame in expected.frame_names:
            np.testing.assert_allclose(robot.fk(q, frame), expected.fk(q, frame), atol=1e-12)


@pytest.mark.parametrize("args", [None, {"prefix": "left_"}, {"with_tool": "false"},
                                  {"prefix": "r_", "with_tool": "false"}])
def test_the_test_packages_expand_to_the_urdf_written_by_hand(args):
    robot = kin.load(ROBOT, xacro_args=args)
    args = args or {}
    assert_same_robot(robot, expected_urdf(args.get("prefix", ""), args.get("with_tool", "true") == "true"))
    assert robot.source.kind == "urdf" and "<xacro:" not in robot.to_urdf()


def test_package_meshes_resolve_in_the_included_package():
    robot = kin.load(ROBOT)
    assert robot.mesh_path("package://arm_description/meshes/link.stl") == DATA / "arm_description/meshes/link.stl"
    assert "package://arm_description/meshes/link.stl" in robot.to_urdf()


def copy_outside_the_packages(tmp_path):
    """robot.urdf.xacro alone in a folder with no package around it (its own include beside it)."""
    shutil.copy(ROBOT, tmp_path / "robot.urdf.xacro")
    shutil.copy(ROBOT.parent / "materials.xacro", tmp_path / "materials.xacro")
    return tmp_path / "robot.urdf.xacro"


def test_find_searches_package_dirs_then_ros_package_path(tmp_path, monkeypatch):
    path = copy_outside_the_packages(tmp_path)
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    with pytest.raises(kin.KinematicsError, match=r"package 'arm_description' not found; searched .*"):
        kin.load(path)
    assert_same_robot(kin.load(path, package_dirs=[DATA]), expected_urdf())
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(DATA))
    robot = kin.load(path)
    assert_same_robot(robot, expected_urdf())
    assert robot.mesh_path("package://arm_description/meshes/link.stl").is_file()


def test_a_missing_package_names_it_and_the_folders_searched(tmp_path):
    path = tmp_path / "r.urdf.xacro"
    path.write_text(f'<robot name="r" {XACRO_NS}><xacro:include filename="$(find no_such_pkg)/x.xacro"/>'
                    '<link name="a"/></robot>', encoding="utf-8")
    with pytest.raises(kin.KinematicsError) as error:
        kin.load(path, package_dirs=[DATA])
    assert "no_such_pkg" in str(error.value) and str(DATA) in str(error.value)


@pytest.mark.parametrize("args, message", [
    ({"prefix": 1}, "xacro_args must map argument names to strings"),
    ({"not a name": "x"}, "xacro_args must map"),
    (["prefix"], "xacro_args must be a dict"),
])
def test_bad_xacro_args_are_errors(args, message):
    with pytest.raises(kin.KinematicsError, match=message):
        kin.load(ROBOT, xacro_args=args)


def test_xacro_args_for_a_file_that_is_not_xacro_is_an_error():
    with pytest.raises(kin.KinematicsError, match=r"xacro_args apply to a \.xacro file only"):
        kin.load("ur5", xacro_args={"prefix": "a"})


def test_an_argument_without_default_that_is_not_given_is_an_error(tmp_path):
    path = tmp_path / "r.urdf.xacro"
    path.write_text(f'<robot name="r" {XACRO_NS}><link name="$(arg size)"/></robot>', encoding="utf-8")
    with pytest.raises(kin.URDFError, match="size"):
        kin.load(path)
    assert kin.load(path, xacro_args={"size": "big"}).frame_names == ["big"]


@pytest.mark.parametrize("text", [
    f'<robot name="r" {XACRO_NS}><link name="a"></robot>',  # malformed XML
    f'<robot name="r" {XACRO_NS}><link name="${{1 / 0}}"/></robot>',  # an expression that fails
    f'<robot name="r" {XACRO_NS}><xacro:call macro="nothing"/><link name="a"/></robot>',  # an unknown macro
    f'<robot name="r" {XACRO_NS}><link name="a"/><link name="a"/></robot>',  # expands to a bad URDF
])
def test_malformed_xacro_is_a_urdf_error(tmp_path, text):
    path = tmp_path / "bad.urdf.xacro"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(kin.URDFError):
        kin.load(path)


def test_includes_and_yaml_outside_the_package_folders_are_refused(tmp_path):
    package = tmp_path / "pkg"
    (package / "urdf").mkdir(parents=True)
    (package / "package.xml").write_text("<package><name>pkg</name></package>", encoding="utf-8")
    (tmp_path / "secret.yaml").write_text("a: 1\n", encoding="utf-8")
    (tmp_path / "outside.xacro").write_text(f'<robot {XACRO_NS}><link name="b"/></robot>', encoding="utf-8")
    yaml = '<xacro:property name="s" value="${xacro.load_yaml(\'../../secret.yaml\')}"/><link name="l${s[\'a\']}"/>'
    for body in ('<xacro:include filename="../../outside.xacro"/>', yaml):
        path = package / "urdf" / "r.urdf.xacro"
        path.write_text(f'<robot name="r" {XACRO_NS}>{body}<link name="a"/></robot>', encoding="utf-8")
        with pytest.raises(kin.KinematicsError, match="outside its package folders"):
            kin.load(path)


def test_a_missing_xacro_file_is_an_error(tmp_path):
    with pytest.raises(kin.URDFError, match="robot file not found"):
        kin.load(tmp_path / "none.urdf.xacro")
    with pytest.raises(kin.URDFError, match="does not exist"):
        expand_xacro(tmp_path / "none.urdf.xacro")


def test_cli_takes_xacro_args_wherever_it_takes_a_robot(capsys):
    status = main(["fk", str(ROBOT), "--xacro-arg", "prefix:=left_", "--xacro-arg", "with_tool:=false",
                   "--q", "0.1", "0.2", "0.3", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert status == 0 and out["frame"] == "left_flange"
    expected = expected_urdf("left_", False).fk([0.1, 0.2, 0.3])
    np.testing.assert_allclose(out["transform"], expected, atol=1e-12)
    assert main(["info", str(ROBOT), "--xacro-arg", "prefix:=a_"]) == 0
    assert "a_joint1" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exit_status:
        main(["info", str(ROBOT), "--xacro-arg", "prefix"])
    assert exit_status.value.code == 2 and "NAME:=VALUE" in capsys.readouterr().err


def test_teach_takes_xacro_args(monkeypatch):
    import signal

    import kinematics.viewer.teach_page as teach_page

    served = []

    class Page:  # stands in for the server: records the robot and returns at once
        def __init__(self, robot, q, port, open_browser):
            served.append(robot)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

        def wait(self):
            pass

    monkeypatch.setattr(teach_page, "TeachServer", Page)
    monkeypatch.setattr(signal, "signal", lambda *args: None)
    assert main(["teach", str(ROBOT), "--xacro-arg", "prefix:=t_"]) == 0
    assert served[0].joint_names == ["t_joint1", "t_joint2", "t_joint3"]


def test_the_viewer_draws_the_package_meshes_of_a_xacro_robot():
    from kinematics.viewer import Viewer
    from kinematics.viewer.scene import unpack

    robot = kin.load(ROBOT, xacro_args={"prefix": "v_"})
    viewer = Viewer(robot, [0.1, 0.2, 0.3], serve=False)
    for i in (1, 2, 3):
        node = viewer.window.node(f"/meshcat/robot/v_link{i}/visual_0")
        assert unpack(node.object)["object"]["geometries"][0]["type"] == "_meshfile"
