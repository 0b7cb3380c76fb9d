"""The URDF of a DH table reproduces the table in Pinocchio and yourdfpy, and the shipped
Panda and UR5 tables reproduce example-robot-data's URDFs."""

import io
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from kinematics.cli import main
from kinematics.descriptions import load_description
from kinematics.dh import DHLink, DHTable
from kinematics.urdf.write import NO_LIMIT as UNBOUNDED

ROOT = Path(__file__).resolve().parents[1]
ALL_DESCRIPTIONS = sorted((ROOT / "robots").glob("*.toml"))
DESCRIPTIONS = [path for path in ALL_DESCRIPTIONS if isinstance(load_description(path), DHTable)]  # kind = "dh"
ERD = Path(pin.__file__).parents[4] / "share" / "example-robot-data" / "robots"
RNG_SEED = 2024


def random_q(table, rng, n):
    """n configurations within the limits; unbounded coordinates within ±2π rad or ±1 m."""
    span = np.array([2 * np.pi if l.joint == "revolute" else 1.0 for l in table.links if l.movable])
    lower = np.where(np.isfinite(table.lower), table.lower, np.minimum(table.upper, 0) - span)
    upper = np.where(np.isfinite(table.upper), table.upper, np.maximum(lower, 0) + span)
    return rng.uniform(lower, upper, (n, table.dof))


class PinocchioArm:
    """Pinocchio model of a URDF, driven with the table's q (continuous joints take [cos q, sin q])."""

    def __init__(self, model, joint_names):
        self.model, self.data = model, model.createData()
        self.slots = []
        for name in joint_names:
            joint = model.joints[model.getJointId(name)]
            self.slots.append((joint.idx_q, joint.nq))

    def configuration(self, q):
        x = pin.neutral(self.model)
        for (i, nq), v in zip(self.slots, q, strict=True):
            x[i : i + nq] = [np.cos(v), np.sin(v)] if nq == 2 else [v]
        return x

    def frames(self, q, names):
        pin.framesForwardKinematics(self.model, self.data, self.configuration(q))
        return [self.data.oMf[self.model.getFrameId(name)].homogeneous for name in names]


def check_against_pinocchio(table, Q, tol):
    arm = PinocchioArm(pin.buildModelFromXML(table.to_urdf()), table.joint_names)
    assert arm.model.nv == table.dof
    n = len(table.links)
    names = [f"frame_{i}" for i in range(n + 1)] + [table.ee_frame]
    dh_frames, dh_ee = table.frames(Q), table.fk(Q)
    worst = 0.0
    for k, q in enumerate(Q):
        got = arm.frames(q, names)
        worst = max(worst, max(np.abs(got[i] - dh_frames[i][k]).max() for i in range(n + 1)))
        worst = max(worst, np.abs(got[-1] - dh_ee[k]).max())
    assert worst <= tol


@pytest.mark.parametrize("path", DESCRIPTIONS, ids=lambda p: p.stem)
def test_shipped_tables_equal_pinocchio_fk_of_their_urdf(path):
    table = load_description(path)
    Q = random_q(table, np.random.default_rng(RNG_SEED), 1000)
    check_against_pinocchio(table, Q, 1e-12)


def random_table(rng):
    n = int(rng.integers(1, 7))
    links = []
    for _ in range(n):
        joint = rng.choice(["revolute", "revolute", "prismatic", "fixed"])
        a, d = rng.uniform(-0.5, 0.5, 2)
        alpha, theta = rng.uniform(-np.pi, np.pi, 2)
        extra = {}
        if joint != "fixed":
            extra["offset"] = rng.uniform(-0.3, 0.3)
            bounds = rng.choice(["none", "both", "lower", "upper"])
            lo, hi = np.sort(rng.uniform(-2, 2, 2))
            extra["lower"] = lo if bounds in ("both", "lower") else None
            extra["upper"] = hi if bounds in ("both", "upper") else None
        links.append(DHLink(a, alpha, d, theta, joint=str(joint), **extra))

    def pose():
        H = np.eye(4)
        H[:3, :3] = pin.exp3(rng.uniform(-2, 2, 3))
        H[:3, 3] = rng.uniform(-1, 1, 3)
        return H

    convention = str(rng.choice(["standard", "modified"]))
    return DHTable(links, convention=convention, base=pose(), tool=pose() if rng.random() < 0.5 else None)


def test_random_tables_equal_pinocchio_fk_of_their_urdf():
    rng = np.random.default_rng(RNG_SEED + 1)
    for _ in range(40):
        table = random_table(rng)
        check_against_pinocchio(table, random_q(table, rng, 25), 1e-12)


@pytest.mark.parametrize("path", DESCRIPTIONS, ids=lambda p: p.stem)
def test_shipped_urdfs_load_in_yourdfpy_with_the_same_fk(path):
    table = load_description(path)
    robot = yourdfpy.URDF.load(io.StringIO(table.to_urdf()))
    assert list(robot.actuated_joint_names) == list(table.joint_names)
    Q = random_q(table, np.random.default_rng(RNG_SEED + 2), 100)
    n = len(table.links)
    dh_frames, dh_ee = table.frames(Q), table.fk(Q)
    for k, q in enumerate(Q):
        robot.update_cfg(q)
        np.testing.assert_allclose(robot.get_transform(table.ee_frame, "base_link"), dh_ee[k], rtol=0, atol=1e-12)
        np.testing.assert_allclose(robot.get_transform(f"frame_{n // 2}", "base_link"), dh_frames[n // 2][k],
                                   rtol=0, atol=1e-12)


def test_joint_types_and_limits_as_pinocchio_reads_them():
    table = DHTable(
        [DHLink(0.1, 0, 0, 0), DHLink(0.1, 0, 0, 0, lower=-1, upper=2), DHLink(0, 0, 0, 0, joint="prismatic"),
         DHLink(0, 0, 0, 0, joint="prismatic", lower=0.0), DHLink(0.2, 0, 0, 0, upper=0.5)]
    )
    urdf = ET.fromstring(table.to_urdf())
    types = {j.get("name"): j.get("type") for j in urdf.iter("joint")}
    assert [types[n] for n in table.joint_names] == ["continuous", "revolute", "prismatic", "prismatic", "revolute"]
    model = pin.buildModelFromXML(table.to_urdf())
    assert model.nq == 6 and model.nv == 5  # the continuous joint takes (cos, sin)
    np.testing.assert_array_equal(model.lowerPositionLimit[2:], [-1, -UNBOUNDED, 0, -UNBOUNDED])
    np.testing.assert_array_equal(model.upperPositionLimit[2:], [2, UNBOUNDED, UNBOUNDED, 0.5])
    assert sys.float_info.max == UNBOUNDED


@pytest.mark.parametrize("path", DESCRIPTIONS, ids=lambda p: p.stem)
def test_urdf_names_are_unique_and_every_dh_frame_is_a_link(path):
    table = load_description(path)
    urdf = ET.fromstring(table.to_urdf())
    links = [l.get("name") for l in urdf.iter("link")]
    joints = [j.get("name") for j in urdf.findall("joint")]
    assert len(set(links)) == len(links) and len(set(joints)) == len(joints)
    assert not set(links) & set(joints)
    assert {f"frame_{i}" for i in range(len(table.links) + 1)} <= set(links)
    assert ("tool" in links) == (table.tool is not None)
    assert urdf.get("name") == table.name


@pytest.mark.parametrize("path", DESCRIPTIONS, ids=lambda p: p.stem)
def test_rods_join_the_dh_frame_origins(path):
    """Every rod (cylinder) ends on spheres, and every frame origin reached by a non-zero a or d is one."""
    table = load_description(path)
    xml = table.to_urdf()
    model = pin.buildModelFromXML(xml)
    geometry = pin.buildGeomFromUrdfString(model, xml, pin.VISUAL)
    arm = PinocchioArm(model, table.joint_names)
    q = random_q(table, np.random.default_rng(RNG_SEED + 3), 1)[0]
    data, gdata = model.createData(), pin.GeometryData(geometry)
    pin.forwardKinematics(model, data, arm.configuration(q))
    pin.updateGeometryPlacements(model, data, geometry, gdata)
    spheres, rods = [], []
    for obj, placement in zip(geometry.geometryObjects, gdata.oMg, strict=True):
        if obj.name.startswith(("link_", "frame_")) and np.allclose(obj.meshColor[:3], [0.75, 0.75, 0.75]):
            if isinstance(obj.geometry, pin.hppfcl.Sphere):
                spheres.append(placement.translation.copy())
            elif isinstance(obj.geometry, pin.hppfcl.Cylinder):
                axis = placement.rotation[:, 2] * obj.geometry.halfLength
                rods += [placement.translation + axis, placement.translation - axis]
    spheres = np.array(spheres)

    def is_sphere(p):
        return np.abs(spheres - p).max(axis=1).min() < 1e-9

    assert rods and all(is_sphere(p) for p in rods)
    frames = table.frames(q)
    for i, link in enumerate(table.links, start=1):
        if abs(link.a) + abs(link.d) > 0 and link.joint != "prismatic":
            assert is_sphere(frames[i][:3, 3]), f"frame_{i}"


def test_panda_table_reproduces_example_robot_data_at_link8_and_the_hand():
    table = load_description(ROOT / "robots" / "panda_mdh.toml")
    model = pin.buildModelFromUrdf(str(ERD / "panda_description" / "urdf" / "panda.urdf"))
    arm = PinocchioArm(model, table.joint_names)
    Q = random_q(table, np.random.default_rng(RNG_SEED + 4), 500)
    link8, tcp = table.frames(Q)[8], table.fk(Q)
    for k, q in enumerate(Q):
        got = arm.frames(q, ["panda_link8", "panda_hand_tcp"])
        np.testing.assert_allclose(got[0], link8[k], rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[1], tcp[k], rtol=0, atol=1e-12)


def test_ur5_table_reproduces_example_robot_data_up_to_base_and_tool():
    """Base and tool transforms are found at one configuration and then hold at many others."""
    table = load_description(ROOT / "robots" / "ur5_dh.toml")
    model = pin.buildModelFromUrdf(str(ERD / "ur_description" / "urdf" / "ur5_robot.urdf"))
    arm = PinocchioArm(model, table.joint_names)
    rng = np.random.default_rng(RNG_SEED + 5)
    q0 = random_q(table, rng, 1)[0]
    _base_link, tool0 = arm.frames(q0, ["base_link", "tool0"])
    # DH frame {0} is the controller's base frame: ur_description's "base" link (base_link turned by π)
    (base,) = arm.frames(q0, ["base"])
    B = np.linalg.inv(base)
    T = np.linalg.inv(B @ tool0) @ table.fk(q0)
    # the URDF writes π/2 as 1.57079632679 (error 5e-12), hence 1e-10 rather than rounding
    np.testing.assert_allclose(T, np.eye(4), rtol=0, atol=1e-10)  # DH frame {6} is tool0
    Q = random_q(table, rng, 500)
    fk = table.fk(Q)
    for k, q in enumerate(Q):
        (got,) = arm.frames(q, ["tool0"])
        np.testing.assert_allclose(B @ got @ T, fk[k], rtol=0, atol=1e-10)


def test_generated_urdf_files_are_up_to_date():
    """Every description file's URDF, the mobile kinds' included."""
    assert len(ALL_DESCRIPTIONS) > len(DESCRIPTIONS)
    for path in ALL_DESCRIPTIONS:
        table = load_description(path)
        generated = ROOT / "urdf" / f"{table.name}.urdf"
        assert generated.read_text(encoding="utf-8") == table.to_urdf(), (
            f"{generated} is stale: run kinematics urdf {path.relative_to(ROOT)} -o {generated.relative_to(ROOT)}"
        )


def test_cli_urdf_prints_and_writes(tmp_path, capsys):
    path = ROOT / "robots" / "planar_2r.toml"
    expected = load_description(path).to_urdf()
    assert main(["urdf", str(path)]) == 0
    assert capsys.readouterr().out == expected
    out = tmp_path / "arm.urdf"
    assert main(["urdf", str(path), "-o", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == expected


@pytest.mark.parametrize("make_args", [
    lambda tmp: ["urdf", str(tmp / "missing.toml")],
    lambda tmp: ["urdf", str(ROOT / "robots" / "ur5_dh.toml"), "-o", str(tmp / "no" / "such" / "dir.urdf")],
])
def test_cli_urdf_bad_input_exits_2_with_one_line(tmp_path, capsys, make_args):
    assert main(make_args(tmp_path)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("kinematics urdf: error:") and "Traceback" not in err
