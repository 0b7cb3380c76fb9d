"""Small robustness cases of issue 18, each against an independent reference (numpy, Pinocchio itself, a hand
computation): files that block, limits written as ``-0``, namespace prefixes urdfdom accepts, the advice of
the relative-mesh error, Boolean joint vectors, and IK targets beyond any reach.
"""

import math
import os
import sys
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from timing import time_limit

import kinematics as kin

ROOT = Path(__file__).resolve().parent.parent
HOSTILE = ROOT / "tests" / "data" / "hostile"
ONE_JOINT = ('<robot name="one"><link name="a"/><link name="b"/><joint name="j" type="{kind}"><parent link="a"/>'
             '<child link="b"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>'
             '<limit lower="{lower}" upper="{upper}" effort="1" velocity="1"/></joint>{extra}</robot>')


@pytest.mark.parametrize("path", ["/proc/kmsg", "/proc/self/status", "/sys/kernel/mm/transparent_hugepage/enabled"])
def test_files_of_proc_and_sys_are_refused_without_reading(path):
    """/proc/kmsg blocks on read (for root): ``load`` used to hang there."""
    with time_limit(5.0), pytest.raises(kin.URDFError, match="the kernel makes up"):
        kin.load(path)
    with time_limit(5.0), pytest.raises(kin.URDFError, match="the kernel makes up"):
        kin.Robot.from_urdf(Path(path))


@pytest.mark.parametrize("suffix", [".urdf", ".toml"])
def test_a_fifo_is_refused_at_once_instead_of_blocking(tmp_path, suffix):
    fifo = tmp_path / f"x{suffix}"
    os.mkfifo(fifo)
    with time_limit(5.0), pytest.raises(kin.KinematicsError, match=r"not a regular file.*FIFO"):
        kin.load(str(fifo))


def test_devices_and_folders_are_not_read(tmp_path):
    (tmp_path / "zero.urdf").symlink_to("/dev/zero")
    for source, kind in ((tmp_path / "zero.urdf", "character device"), (tmp_path, "folder")):
        with time_limit(5.0), pytest.raises(kin.URDFError, match=f"not a regular file.*{kind}"):
            kin.Robot.from_urdf(source)


@pytest.mark.parametrize("kind", ["revolute", "prismatic"])
def test_a_limit_written_minus_zero_is_an_ordinary_zero_interval(kind):
    """upper="-0" with lower="0" is the interval [0, 0]; numpy's uniform(lower, upper) refused it (high - low < 0)."""
    robot = kin.load(ONE_JOINT.format(kind=kind, lower="0", upper="-0", extra=""))
    assert robot.lower.tolist() == robot.upper.tolist() == [0.0]
    assert not np.signbit(robot.upper).any() and not np.signbit(robot.lower).any()
    assert np.random.default_rng(0).uniform(robot.lower, robot.upper).tolist() == [0.0]
    assert robot.random_q(0).tolist() == [0.0]
    assert robot.ik(robot.fk([0.0])).success


def test_an_undeclared_namespace_prefix_loads_as_it_does_in_pinocchio():
    """Old Gazebo tags write <sensor:camera> without xmlns:sensor; urdfdom reads such a file, and so does the check."""
    gazebo = ('<gazebo reference="b"><sensor:camera name="c" sensor:update_rate="30"><sensor:imageSize>640 480'
              "</sensor:imageSize></sensor:camera></gazebo>")
    text = ONE_JOINT.format(kind="revolute", lower="-1", upper="1", extra=gazebo)
    robot = kin.load(text)
    reference = pin.buildModelFromXML(text)
    assert [f.name for f in robot.model.frames] == [f.name for f in reference.frames]
    data = reference.createData()
    pin.framesForwardKinematics(reference, data, np.array([0.5]))
    np.testing.assert_allclose(robot.fk([0.5], "b"), data.oMf[reference.getFrameId("b")].homogeneous, atol=1e-15)


def test_an_undeclared_xacro_prefix_is_still_refused_as_unexpanded_xacro():
    with pytest.raises(kin.URDFError, match="xacro element <include>"):
        kin.load((HOSTILE / "unbound_prefix.urdf").read_text())


def test_the_relative_mesh_error_for_text_gives_advice_that_works(tmp_path):
    text = ('<robot name="m"><link name="a"><visual><geometry><mesh filename="meshes/a.stl"/></geometry></visual>'
            "</link></robot>")
    with pytest.raises(kin.URDFError) as error:
        kin.load(text).mesh_path("meshes/a.stl")
    message = str(error.value)
    assert "pass package_dirs or a file" not in message and "load the URDF from its file" in message
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "a.stl").write_text("solid a\nendsolid a\n")
    (tmp_path / "m.urdf").write_text(text)
    assert kin.load(str(tmp_path / "m.urdf")).mesh_path("meshes/a.stl") == (tmp_path / "meshes" / "a.stl").resolve()


def test_boolean_joint_vectors_are_refused_on_every_path(panda):
    for q in (np.zeros(9, bool), [True] * 9, np.ones(9, np.bool_)):
        for call in (panda.fk, panda.jacobian):
            with pytest.raises(kin.KinematicsError, match=r"^q must be a numeric array"):
                call(q)
    np.testing.assert_array_equal(panda.fk(np.zeros(9, np.int64)), panda.fk(np.zeros(9)))  # integers are numbers


@pytest.mark.parametrize("target", [[1e200, 0.0, 0.0], [1e300, -1e300, 1e300], [0.0, 0.0, 1e16]])
def test_ik_towards_a_target_beyond_any_reach_reports_its_true_finite_error_without_warnings(ur5, target):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's overflow RuntimeWarnings used to come out of the seed table
        result = ur5.ik(np.array(target), max_iter=20, restarts=1)
    p = ur5.fk(result.q)[:3, 3]
    expected = math.hypot(*(a - b for a, b in zip(target, p, strict=True)))  # by hand, without overflow
    assert not result.success and math.isfinite(result.position_error)
    assert result.position_error == pytest.approx(expected, rel=1e-12)
    assert "from the origin" in result.message


def test_ik_far_but_representable_targets_are_solved_as_before(ur5):
    """Below FAR_TARGET nothing changes: a target 100 m away is the solver's own business."""
    H = ur5.fk(ur5.random_q(3))
    H[:3, 3] += 100.0
    result = ur5.ik(H, max_iter=20, restarts=1, rng=0)
    assert not result.success and "from the origin" not in result.message
