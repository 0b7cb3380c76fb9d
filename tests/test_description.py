"""Description files: the shipped robots carry their published parameters, bad files are explained."""

from pathlib import Path

import numpy as np
import pytest

from kinematics import KinematicsError
from kinematics.descriptions import load_description
from kinematics.dh import DHLink, DHTable

ROOT = Path(__file__).resolve().parents[1]
DESCRIPTIONS = sorted((ROOT / "robots").glob("*.toml"))

MINIMAL = """
kind = "dh"
name = "arm"
convention = "standard"

[[links]]
a = 0.5
alpha = 0.0
d = 0.0
theta = 0.0
"""


def write(tmp_path, text, name="arm.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_at_least_the_required_robots_are_shipped_and_named_after_their_files():
    names = {path.stem for path in DESCRIPTIONS}
    assert {"planar_2r", "planar_3r", "scara", "stanford_arm", "puma560", "ur5_dh", "panda_mdh"} <= names
    for path in DESCRIPTIONS:
        assert load_description(path).name == path.stem
    readme = (ROOT / "robots" / "README.md").read_text(encoding="utf-8")
    assert all(f"{name}.toml" in readme for name in names)


def test_a_shipped_name_loads_as_its_file_does_from_any_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no robots/ folder here
    for path in DESCRIPTIONS:
        assert load_description(path.stem).to_urdf() == load_description(path).to_urdf()
    (tmp_path / "puma560").write_text('kind = "dh"\nname = "local"\n', encoding="utf-8")  # a file wins over a name
    with pytest.raises(KinematicsError, match="puma560"):
        load_description("puma560")
    with pytest.raises(KinematicsError, match="not found"):
        load_description("no_such_robot")


def rows(table):
    return [(l.a, l.alpha, l.d, l.theta, l.joint) for l in table.links]


def test_ur5_has_universal_robots_published_parameters():
    table = load_description(ROOT / "robots" / "ur5_dh.toml")
    h = np.pi / 2
    assert table.convention == "standard"
    assert rows(table) == [
        (0.0, h, 0.089159, 0.0, "revolute"), (-0.425, 0.0, 0.0, 0.0, "revolute"),
        (-0.39225, 0.0, 0.0, 0.0, "revolute"), (0.0, h, 0.10915, 0.0, "revolute"),
        (0.0, -h, 0.09465, 0.0, "revolute"), (0.0, 0.0, 0.0823, 0.0, "revolute"),
    ]
    np.testing.assert_array_equal(table.upper, np.full(6, 2 * np.pi))


def test_panda_has_franka_published_modified_parameters():
    table = load_description(ROOT / "robots" / "panda_mdh.toml")
    h = np.pi / 2
    assert table.convention == "modified" and table.dof == 7 and table.ee_frame == "tool"
    assert [(l.a, l.alpha, l.d) for l in table.links] == [
        (0.0, 0.0, 0.333), (0.0, -h, 0.0), (0.0, h, 0.316), (0.0825, h, 0.0),
        (-0.0825, -h, 0.384), (0.0, h, 0.0), (0.088, h, 0.0), (0.0, 0.0, 0.107),
    ]
    assert table.links[-1].joint == "fixed"
    np.testing.assert_array_equal(table.lower, [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
    np.testing.assert_array_equal(table.upper, [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])


def test_joint_types_of_the_classic_arms():
    tables = {p.stem: load_description(p) for p in DESCRIPTIONS}
    joints = {name: "".join(l.joint[0].upper() for l in t.links)
              for name, t in tables.items() if isinstance(t, DHTable)}
    assert joints["scara"] == "RRPR"
    assert joints["stanford_arm"] == "RRPRRR"
    assert joints["puma560"] == "RRRRRR"
    assert joints["planar_2r"] == "RR" and joints["planar_3r"] == "RRR"


def test_puma560_matches_corke_and_armstrong():
    table = load_description(ROOT / "robots" / "puma560.toml")
    assert [(l.a, l.d) for l in table.links] == [
        (0, 0.672), (0.4318, 0), (0.0203, 0.15005), (0, 0.4318), (0, 0), (0, 0),
    ]
    np.testing.assert_allclose(np.degrees(table.lower), [-160, -45, -225, -110, -100, -266])


def test_degrees_and_radians_give_the_same_table(tmp_path):
    rad = write(
        tmp_path, MINIMAL.replace("alpha = 0.0", "alpha = 1.5707963267948966\nlower = -0.5\nupper = 1.0"), "rad.toml"
    )
    deg = write(
        tmp_path,
        MINIMAL.replace('convention = "standard"', 'convention = "standard"\nangle_unit = "deg"').replace(
            "alpha = 0.0", f"alpha = 90.0\nlower = {float(np.degrees(-0.5))!r}\nupper = {float(np.degrees(1.0))!r}"
        ),
        "deg.toml",
    )
    a, b = load_description(rad), load_description(deg)
    assert a.links[0].alpha == b.links[0].alpha
    np.testing.assert_allclose([b.links[0].lower, b.links[0].upper], [-0.5, 1.0], rtol=1e-15)


def test_prismatic_limits_stay_in_metres_with_degrees(tmp_path):
    text = MINIMAL.replace('convention = "standard"', 'convention = "standard"\nangle_unit = "deg"')
    text = text.replace("alpha = 0.0", 'alpha = 0.0\njoint = "prismatic"\nlower = 0.1\nupper = 0.3\noffset = 0.05')
    link = load_description(write(tmp_path, text)).links[0]
    assert (link.lower, link.upper, link.offset) == (0.1, 0.3, 0.05)


def test_base_and_tool_rpy_follow_urdf(tmp_path):
    """rpy = (r, p, y) means R = Rz(y) Ry(p) Rx(r), as in URDF."""
    text = MINIMAL + "\n[base]\nxyz = [0.1, 0.2, 0.3]\nrpy = [0.3, -0.4, 0.5]\n\n[tool]\nxyz = [0.0, 0.0, 0.1]\n"
    table = load_description(write(tmp_path, text))
    r, p, y = 0.3, -0.4, 0.5
    Rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    Rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    np.testing.assert_allclose(table.base[:3, :3], Rz @ Ry @ Rx, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(table.base[:3, 3], [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(table.tool, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]])
    assert isinstance(table, DHTable) and table.links == (DHLink(0.5, 0.0, 0.0, 0.0),)


@pytest.mark.parametrize(
    "edit, words",
    [
        (lambda t: t.replace('kind = "dh"', 'kind = "dh"\ncolour = "red"\nmass = 3'),
         ["unknown key(s) colour, mass", "top level", "valid keys"]),
        (lambda t: t.replace("theta = 0.0", "theta = 0.0\nthetta = 1.0"), ["unknown key(s) thetta", "links[0]"]),
        (lambda t: t.replace('name = "arm"\n', ""), ["missing key(s) name", "top level"]),
        (lambda t: t.replace("d = 0.0\n", ""), ["missing key(s) d", "links[0]"]),
        (lambda t: t.replace("a = 0.5", 'a = "0.5"'), ["links[0].a", "number", "str"]),
        (lambda t: t.replace("a = 0.5", "a = true"), ["links[0].a", "number", "bool"]),
        (lambda t: t.replace("a = 0.5", "a = nan"), ["links[0].a", "finite"]),
        (lambda t: t.replace('name = "arm"', "name = 3"), ["name", "string", "int"]),
        (lambda t: t.replace('name = "arm"', 'name = "my arm"'), ["name", "'my arm'"]),
        (lambda t: t.replace('"standard"', '"craig"'), ["convention", "standard, modified", "'craig'"]),
        (lambda t: t.replace('kind = "dh"', 'kind = "mobile"'), ["kind", "dh", "'mobile'"]),
        (lambda t: t.replace('kind = "dh"', 'kind = "dh"\nangle_unit = "grad"'), ["angle_unit", "rad, deg", "'grad'"]),
        (lambda t: t.replace("theta = 0.0", 'theta = 0.0\njoint = "ball"'), ["links[0]", "joint", "'ball'"]),
        (lambda t: t.replace("theta = 0.0", "theta = 0.0\nlower = 1.0\nupper = 0.0"), ["links[0]", "lower", "upper"]),
        (lambda t: t.split("[[links]]")[0] + "links = 3\n", ["links", "array of tables", "int"]),
        (lambda t: t + "\n[base]\nxyz = [0.0, 0.0]\n", ["base.xyz", "3 numbers"]),
        (lambda t: t + "\n[tool]\nrpy = [0.0, 0.0, 0.0]\nquat = [1, 0, 0, 0]\n", ["unknown key(s) quat", "tool"]),
        (lambda t: t + "\n[tool]\nxyz = [0.0, 'x', 0.0]\n", ["tool.xyz[1]", "number"]),
        (lambda t: t.replace("a = 0.5", "a = 0.5 0.6"), ["not valid TOML"]),
    ],
)
def test_bad_files_are_explained(tmp_path, edit, words):
    path = write(tmp_path, edit(MINIMAL))
    with pytest.raises(KinematicsError) as info:
        load_description(path)
    message = str(info.value)
    assert message.startswith(str(path))
    for word in words:
        assert word in message


def test_missing_file(tmp_path):
    with pytest.raises(KinematicsError, match="description file not found"):
        load_description(tmp_path / "nothing.toml")
