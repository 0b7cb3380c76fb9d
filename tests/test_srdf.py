"""The SRDF reader (kinematics.urdf.srdf): what it reads, and the untrusted XML it refuses.

References: example-robot-data's SRDF files read with the standard library's parser, and texts written here.
"""

import xml.etree.ElementTree as ET

import pytest

from kinematics import URDFError
from kinematics.robot.example_robot_data import share_dir
from kinematics.urdf import SRDF, read_srdf
from kinematics.urdf.srdf import MAX_SRDF_BYTES

ROBOTS = share_dir() / "example-robot-data" / "robots"


@pytest.mark.parametrize("relative", ["panda_description/srdf/panda.srdf", "ur_description/srdf/ur5.srdf",
                                      "talos_data/srdf/talos.srdf", "solo_description/srdf/solo.srdf"])
def test_example_robot_data_srdfs_read_as_the_standard_parser_reads_them(relative):
    path = ROBOTS / relative
    root = ET.parse(path).getroot()
    srdf = read_srdf(path)
    assert isinstance(srdf, SRDF) and srdf.name == root.get("name")
    assert srdf.disabled == {tuple(sorted((e.get("link1"), e.get("link2")))) for e in root.iter("disable_collisions")}
    for state in root.iter("group_state"):
        for joint in state.iter("joint"):
            assert srdf.states[state.get("name")][joint.get("name")] == tuple(map(float, joint.get("value").split()))
    assert read_srdf(path.read_text()) == read_srdf(path.read_bytes()) == srdf


def test_states_of_one_name_in_several_groups_merge_and_enable_collisions_undoes_a_disable():
    srdf = read_srdf("""<robot name="r">
      <group_state name="home" group="arm"><joint name="a" value="1"/></group_state>
      <group_state name="home" group="hand"><joint name="f" value="0.02"/></group_state>
      <group_state name="pose"><joint name="base" value="1 2 0.5"/></group_state>
      <disable_collisions link1="b" link2="a"/><disable_collisions link1="c" link2="a"/>
      <enable_collisions link1="a" link2="c"/>
    </robot>""")
    assert srdf.states["home"] == {"a": (1.0,), "f": (0.02,)} and srdf.groups["home"] == ("arm", "hand")
    assert srdf.states["pose"] == {"base": (1.0, 2.0, 0.5)}
    assert srdf.disabled == {("a", "b")}


@pytest.mark.parametrize(("text", "message"), [
    ('<!DOCTYPE robot [<!ENTITY x "y">]><robot/>', "DOCTYPE or ENTITY"),
    ('<?xml version="1.0"?><!DOCTYPE r SYSTEM "http://example.com/r.dtd"><robot/>', "DOCTYPE or ENTITY"),
    ("<robot><group_state name='s'>", "not well-formed"),
    ("<mujoco/>", "root element must be <robot>"),
    ("<robot><disable_collisions link1='a'/></robot>", "link2"),
    ("<robot><group_state name='s'><joint name='j' value='inf'/></group_state></robot>", "finite"),
    ("<robot><group_state name='s'><joint name='j' value='x'/></group_state></robot>", "1 to 7 numbers"),
    ("<robot><group_state name='s'><joint name='j'/></group_state></robot>", "1 to 7 numbers"),
    ("<robot><group_state name='s'><joint name='j' value='1 2 3 4 5 6 7 8'/></group_state></robot>", "1 to 7"),
    ("<robot><group_state name='s'><joint name='j' value='1e300'/></group_state></robot>", "within"),
    ("<robot><group_state name='s'><joint name='j' value='1'/><joint name='j' value='2'/></group_state></robot>",
     "two values"),
    ("<robot><group_state><joint name='j' value='1'/></group_state></robot>", "name attribute"),
    ("<robot>" + "<a>" * 70 + "</a>" * 70 + "</robot>", "nest more than"),
    ("<robot>" + "<g/>" * 100_001 + "</robot>", "more than 100000 XML elements"),
    ("<robot " + " ".join(f'a{i}="1"' for i in range(65)) + "/>", "attributes"),
])
def test_hostile_or_broken_srdf_is_a_urdf_error(text, message):
    with pytest.raises(URDFError, match=message):
        read_srdf(text)


def test_size_limits_and_missing_files(tmp_path):
    with pytest.raises(URDFError, match="bytes"):
        read_srdf("<robot>" + " " * MAX_SRDF_BYTES + "</robot>")
    big = tmp_path / "big.srdf"
    big.write_bytes(b"<robot>" + b" " * MAX_SRDF_BYTES + b"</robot>")
    with pytest.raises(URDFError, match="bytes"):
        read_srdf(big)
    with pytest.raises(URDFError, match="does not exist"):
        read_srdf(tmp_path / "none.srdf")
    with pytest.raises(URDFError, match="does not exist"):
        read_srdf(tmp_path)  # a folder
    with pytest.raises(URDFError, match="srdf must be"):
        read_srdf(3.5)  # type: ignore[arg-type]
    with pytest.raises(URDFError, match="not well-formed"):
        read_srdf(b"\xff\xfe<robot/>")
