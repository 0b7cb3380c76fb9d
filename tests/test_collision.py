"""Self-collision (kinematics.robot.collision): robot.in_collision / in_collision_batch / collision_pairs / named_q.

References, independent of the code under test: raw Pinocchio (its own ``buildGeomFromUrdf``,
``addAllCollisionPairs`` and ``removeCollisionPairs`` reading the SRDF file itself); the SRDF's numbers
read here with the standard library's XML parser; for DH robots, capsules rebuilt from the generated
URDF's cylinders and a hand-written segment–segment distance (Ericson, Real-Time Collision Detection,
§5.1.9) at the link poses of ``fk_frames``.
"""

import threading
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import kinematics as kin
from kinematics import CollisionWarning
from kinematics.robot.collision import collision_model
from kinematics.robot.example_robot_data import share_dir, urdf_path

PANDA_SRDF = share_dir() / "example-robot-data" / "robots" / "panda_description" / "srdf" / "panda.srdf"
FOLDED = np.array([0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.01, 0.01])
"""The Panda upright with its elbow folded to -3 rad: link 7 and the hand come down into link 1."""


@pytest.fixture(scope="module")
def panda():
    return kin.load("panda")


@pytest.fixture(scope="module")
def raw_panda(panda):
    """Pinocchio's own collision model of the Panda, with the SRDF's disabled pairs removed by Pinocchio."""
    geometry = pin.buildGeomFromUrdf(panda.model, str(urdf_path("panda")), pin.COLLISION,
                                     package_dirs=[str(share_dir())])
    geometry.addAllCollisionPairs()
    pin.removeCollisionPairs(panda.model, geometry, str(PANDA_SRDF))
    return geometry


def raw_colliding_links(robot, geometry, q):
    """The link pairs raw Pinocchio finds colliding at user configuration q."""
    data, geometry_data = robot.model.createData(), pin.GeometryData(geometry)
    pin.computeCollisions(robot.model, data, geometry, geometry_data, robot.pinocchio_q(q), False)
    frames, objects = robot.model.frames, geometry.geometryObjects
    results = zip(geometry.collisionPairs, geometry_data.collisionResults, strict=True)
    return {frozenset((frames[objects[pair.first].parentFrame].name, frames[objects[pair.second].parentFrame].name))
            for pair, result in results if result.isCollision()}


def test_the_panda_checks_exactly_the_pairs_raw_pinocchio_keeps_after_the_srdf(panda, raw_panda):
    frames, objects = panda.model.frames, raw_panda.geometryObjects
    raw = {frozenset((frames[objects[p.first].parentFrame].name, frames[objects[p.second].parentFrame].name))
           for p in raw_panda.collisionPairs}
    assert {frozenset(pair) for pair in collision_model(panda).pair_links} == raw
    assert len(raw) == 20  # 10 links, 45 pairs, 25 of them disabled by the SRDF (adjacent ones included)


def test_the_panda_default_state_is_collision_free_and_the_folded_arm_is_not(panda, raw_panda):
    default = panda.named_q("default")
    assert not panda.in_collision(default)
    assert panda.collision_pairs(default) == []
    assert raw_colliding_links(panda, raw_panda, default) == set()

    assert panda.in_collision(FOLDED)
    pairs = panda.collision_pairs(FOLDED)
    assert {frozenset((a, b)) for a, b, _ in pairs} == raw_colliding_links(panda, raw_panda, FOLDED)
    assert ("panda_link1", "panda_link7") in [(a, b) for a, b, _ in pairs]  # link 7 driven into link 1
    assert all(distance <= 0.0 for *_, distance in pairs)
    assert panda.in_collision_batch(np.array([default, FOLDED])).tolist() == [False, True]


def test_random_configurations_agree_with_raw_pinocchio(panda, raw_panda):
    Q = panda.random_q_batch(300, rng=7)
    batch = panda.in_collision_batch(Q)
    raw = [bool(raw_colliding_links(panda, raw_panda, q)) for q in Q]
    assert batch.dtype == bool and batch.shape == (300,)
    assert batch.tolist() == raw == [panda.in_collision(q) for q in Q]
    assert 0 < sum(raw) < 300  # some configurations collide, most do not
    for q in Q[batch][:10]:
        assert {frozenset((a, b)) for a, b, _ in panda.collision_pairs(q)} == raw_colliding_links(panda, raw_panda, q)


def test_named_q_is_the_srdf_group_state(panda):
    root = ET.parse(PANDA_SRDF).getroot()
    state = next(s for s in root.iter("group_state") if s.get("name") == "default")
    values = {j.get("name"): float(j.get("value")) for j in state.iter("joint")}
    q = panda.named_q("default")
    expected = panda.neutral()
    for joint, value in values.items():
        expected[panda.joint_names.index(joint)] = value
    expected[panda.joint_names.index("panda_finger_joint2")] = values["panda_finger_joint1"]  # URDF <mimic>
    np.testing.assert_array_equal(q, expected)
    assert q is not panda.named_q("default")  # a fresh array every call


def test_the_collision_model_is_built_once_and_shared(panda):
    panda.in_collision(FOLDED)
    assert collision_model(panda) is collision_model(panda)


def test_threads_get_the_answers_a_single_thread_gets(panda):
    Q = panda.random_q_batch(60, rng=11)
    expected = panda.in_collision_batch(Q).tolist()
    results: dict[int, list[bool]] = {}

    def work(k):
        results[k] = [panda.in_collision(q) for q in Q]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(result == expected for result in results.values()) and len(results) == 4


# -- DH robots: the rods are capsules ---------------------------------------------------------------------
def segment_distance(p1, q1, p2, q2):
    """Shortest distance between segments p1q1 and p2q2 (Ericson §5.1.9, clamped to both segments)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    c, b = d1 @ r, d1 @ d2
    denominator = a * e - b * b
    s = np.clip((b * f - c * e) / denominator, 0.0, 1.0) if denominator > 1e-15 else 0.0
    t = (b * s + f) / e
    if t < 0.0:
        t, s = 0.0, np.clip(-c / a, 0.0, 1.0)
    elif t > 1.0:
        t, s = 1.0, np.clip((b - c) / a, 0.0, 1.0)
    return float(np.linalg.norm(p1 + d1 * s - (p2 + d2 * t)))


def capsules(robot):
    """link → [(p, q, radius)] in the link frame, from the URDF's collision cylinders (the spheres are the caps)."""
    out = {}
    for link in ET.fromstring(robot.to_urdf()).iter("link"):
        for collision in link.iter("collision"):
            cylinder = collision.find("geometry/cylinder")
            if cylinder is None:
                continue
            origin = collision.find("origin")
            xyz = np.array([float(v) for v in origin.get("xyz").split()])
            roll, pitch, yaw = (float(v) for v in origin.get("rpy").split())
            R = kin.rot_z(yaw) @ kin.rot_y(pitch) @ kin.rot_x(roll)
            half = 0.5 * float(cylinder.get("length")) * R[:, 2]
            out.setdefault(link.get("name"), []).append((xyz - half, xyz + half, float(cylinder.get("radius"))))
    return out


def capsule_distance(robot, shapes, q, link_a, link_b):
    """Signed distance between two links' capsules at q: segment distance minus both radii."""
    poses = robot.fk_frames(q)
    best = np.inf
    for pa, qa, ra in shapes.get(link_a, []):
        for pb, qb, rb in shapes.get(link_b, []):
            Ha, Hb = poses[link_a], poses[link_b]
            ends = [H[:3, :3] @ p + H[:3, 3] for H, p in ((Ha, pa), (Ha, qa), (Hb, pb), (Hb, qb))]
            best = min(best, segment_distance(*ends) - ra - rb)
    return best


def test_a_planar_3r_folded_back_collides_where_its_capsules_overlap():
    robot = kin.load("robots/planar_3r.toml")
    shapes = capsules(robot)
    assert collision_model(robot).pair_links and {tuple(p) for p in collision_model(robot).pair_links} == {
        ("link_1", "link_3")}  # links 1–2 and 2–3 are adjacent
    radius = shapes["link_1"][0][2]
    assert radius == shapes["link_3"][0][2] > 0.0
    theta2, crossed = 2.8, 0
    for theta3 in np.linspace(-np.pi, np.pi, 181):
        q = np.array([0.0, theta2, theta3])
        distance = capsule_distance(robot, shapes, q, "link_1", "link_3")
        if abs(distance) < 1e-6:
            continue  # grazing: either answer is right
        assert robot.in_collision(q) == (distance < 0.0), theta3
        pairs = robot.collision_pairs(q)
        if distance < 0.0:
            assert [(a, b) for a, b, _ in pairs] == [("link_1", "link_3")]
            if distance > -2 * radius + 1e-9:  # the rods' axes do not cross: the depth is 2r minus their distance
                assert pairs[0][2] == pytest.approx(distance, abs=1e-9)
            else:  # they cross: moving one rod off the plane by 2r would part them
                assert -2 * radius - 1e-9 <= pairs[0][2] < 0.0
            crossed += distance <= -2 * radius + 1e-9
    assert crossed > 0
    pointing_down = -np.pi / 2 - theta2  # link 3 straight down from joint 3, through link 1
    assert robot.in_collision([0.0, theta2, pointing_down])
    first = robot.collision_pairs([0.0, theta2, pointing_down])
    robot.collision_pairs([0.0, theta2, 2.0])
    assert robot.collision_pairs([0.0, theta2, pointing_down]) == first  # no warm start from the call before
    assert not robot.in_collision([0.0, theta2, 0.0])


@pytest.mark.parametrize("source", ["robots/ur5_dh.toml", "robots/puma560.toml", "robots/youbot_arm.toml",
                                    "robots/panda_mdh.toml", "robots/stanford_arm.toml"])
def test_dh_primitives_collide_where_the_geometry_says(source):
    robot = kin.load(source)
    shapes = capsules(robot)
    pairs = {tuple(p) for p in collision_model(robot).pair_links}
    Q = robot.random_q_batch(150, rng=3)
    collided = 0
    for q in Q:
        distances = {pair: capsule_distance(robot, shapes, q, *pair) for pair in pairs}
        if any(abs(d) < 1e-6 for d in distances.values()):
            continue
        expected = {pair for pair, d in distances.items() if d < 0.0}
        assert {(a, b) for a, b, _ in robot.collision_pairs(q)} == expected
        assert robot.in_collision(q) == bool(expected)
        collided += bool(expected)
    if source not in ("robots/puma560.toml", "robots/stanford_arm.toml"):  # these two rarely fold into themselves
        assert collided > 0


def test_a_dh_robot_neutral_pose_stretched_upright_is_free():
    for source in ("robots/ur5_dh.toml", "robots/puma560.toml", "robots/scara.toml", "robots/youbot_like.toml"):
        robot = kin.load(source)
        assert not robot.in_collision(robot.neutral()), source


def test_a_mobile_manipulator_arm_can_hit_its_own_chassis():
    robot = kin.load("robots/youbot_like.toml")
    Q = robot.random_q_batch(400, rng=5)
    links = {link for q in Q for a, b, _ in robot.collision_pairs(q) for link in (a, b)}
    assert "base_footprint" in links  # the chassis box is a collision shape too


# -- meshes: inside their package, with fallbacks ---------------------------------------------------------
def two_link_urdf(collision_a: str, collision_b: str, visual: str = '<box size="0.2 0.2 0.2"/>') -> str:
    """A base box and a link on a prismatic joint along x that slides into it at q < 0.2."""
    return f"""<robot name="slider">
      <link name="base"><visual><geometry>{visual}</geometry></visual>
        <collision><geometry>{collision_a}</geometry></collision></link>
      <link name="slider"><visual><geometry>{visual}</geometry></visual>
        <collision><geometry>{collision_b}</geometry></collision></link>
      <link name="tip"/>
      <joint name="j" type="prismatic"><parent link="base"/><child link="tip"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="k" type="prismatic"><parent link="tip"/><child link="slider"/><axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>"""


def test_links_joined_through_a_link_without_geometry_count_as_adjacent():
    robot = kin.Robot.from_urdf(two_link_urdf('<box size="0.2 0.2 0.2"/>', '<box size="0.2 0.2 0.2"/>'))
    # base and slider are not adjacent: the massless link "tip" between them carries no geometry, so they
    # count as adjacent (as in MoveIt): nothing is checked
    assert collision_model(robot).pair_links == []
    assert not robot.in_collision([0.0, 0.0])


def boxes_robot(tmp_path, mesh_a: str):
    """base —x slider→ mid (a sphere far away) —y slider→ slider: base and slider are not adjacent."""
    text = f"""<robot name="boxes">
      <link name="base"><visual><geometry><box size="0.2 0.2 0.2"/></geometry></visual>
        <collision><geometry>{mesh_a}</geometry></collision></link>
      <link name="mid"><collision><origin xyz="0 0 5"/><geometry><sphere radius="0.01"/></geometry></collision></link>
      <link name="slider"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
      <joint name="x" type="prismatic"><parent link="base"/><child link="mid"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="y" type="prismatic"><parent link="mid"/><child link="slider"/><axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>"""
    package = tmp_path / "pkg"
    package.mkdir(exist_ok=True)
    (package / "package.xml").write_text("<package/>")
    path = package / "boxes.urdf"
    path.write_text(text)
    return kin.Robot.from_urdf(path, package_dirs=[tmp_path])


def test_base_and_slider_boxes_collide_where_they_overlap(tmp_path):
    robot = boxes_robot(tmp_path, '<box size="0.2 0.2 0.2"/>')
    assert [tuple(p) for p in collision_model(robot).pair_links] == [("base", "slider")]
    for x, y in [(0.1, 0.1), (0.19, 0.0), (0.0, -0.19), (0.21, 0.0), (0.15, 0.25), (0.5, 0.5)]:
        overlap = abs(x) < 0.2 and abs(y) < 0.2  # two 0.2 m cubes, centres (0, 0) and (x, y)
        assert robot.in_collision([x, y]) == overlap, (x, y)
        if overlap:
            (_, _, distance), = robot.collision_pairs([x, y])
            assert distance == pytest.approx(-(0.2 - max(abs(x), abs(y))), abs=1e-9)  # the smaller overlap


def test_a_missing_collision_mesh_falls_back_to_the_visual_with_a_warning(tmp_path):
    robot = boxes_robot(tmp_path, '<mesh filename="package://pkg/missing.stl"/>')
    with pytest.warns(CollisionWarning, match="missing.stl.*visual geometry instead"):
        assert robot.in_collision([0.1, 0.1])  # the base's visual box stands in for its mesh
    assert not robot.in_collision([0.5, 0.0])


def test_a_collision_mesh_outside_its_package_is_never_read(tmp_path):
    secret = tmp_path / "secret.stl"
    secret.write_text("solid x\nendsolid x\n")
    robot = boxes_robot(tmp_path, '<mesh filename="package://pkg/../secret.stl"/>')
    with pytest.warns(CollisionWarning, match="escapes its package"):
        assert robot.in_collision([0.1, 0.1])  # the visual box, not the file outside the package


def test_an_unreadable_mesh_without_a_usable_visual_leaves_the_link_out(tmp_path):
    text = two_link_urdf('<mesh filename="package://pkg/bad.stl"/>', '<box size="0.2 0.2 0.2"/>',
                         visual='<mesh filename="package://pkg/bad.stl"/>')
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "package.xml").write_text("<package/>")
    (package / "bad.stl").write_text("not a mesh")
    (package / "r.urdf").write_text(text)
    robot = kin.Robot.from_urdf(package / "r.urdf", package_dirs=[tmp_path])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert not robot.in_collision([0.0, 0.0])
    messages = [str(w.message) for w in caught if issubclass(w.category, CollisionWarning)]
    assert any("cannot be read" in m and "left out of collision checks" in m for m in messages)


# -- SRDF: found, given, refused ---------------------------------------------------------------------------
SRDF_TEXT = """<robot name="boxes">
  <group_state name="home" group="all"><joint name="x" value="0.5"/><joint name="y" value="-0.25"/></group_state>
  <disable_collisions link1="slider" link2="base" reason="Never"/>
</robot>"""


def test_the_srdf_beside_the_urdf_is_read_and_disables_its_pairs(tmp_path):
    robot = boxes_robot(tmp_path, '<box size="0.2 0.2 0.2"/>')
    assert robot.srdf is None
    (tmp_path / "pkg" / "boxes.srdf").write_text(SRDF_TEXT)
    robot = kin.Robot.from_urdf(tmp_path / "pkg" / "boxes.urdf")
    assert robot.srdf is not None and robot.srdf.disabled == {("base", "slider")}
    assert not robot.in_collision([0.0, 0.0])  # the only pair is disabled
    np.testing.assert_array_equal(robot.named_q("home"), [0.5, -0.25])
    assert kin.Robot.from_urdf(tmp_path / "pkg" / "boxes.urdf", srdf=False).srdf is None


def test_srdf_given_as_text_or_path(tmp_path):
    path = tmp_path / "given.srdf"
    path.write_text(SRDF_TEXT)
    for srdf in (SRDF_TEXT, path, str(path), SRDF_TEXT.encode()):
        robot = kin.load(two_link_urdf('<box size="0.2 0.2 0.2"/>', '<box size="0.2 0.2 0.2"/>'), srdf=srdf)
        np.testing.assert_array_equal(robot.named_q("home"), [0.0, 0.0])  # no joint x or y here: ignored
    ur5 = kin.load("ur5")
    assert ur5.srdf is not None and ("base_link", "shoulder_link") in ur5.srdf.disabled


def test_a_broken_srdf_found_beside_the_urdf_warns_and_is_ignored(tmp_path):
    boxes_robot(tmp_path, '<box size="0.2 0.2 0.2"/>')
    (tmp_path / "pkg" / "boxes.srdf").write_text("<robot><disable_collisions link1='a'/></robot>")
    with pytest.warns(CollisionWarning, match="is ignored"):
        robot = kin.Robot.from_urdf(tmp_path / "pkg" / "boxes.urdf")
    assert robot.srdf is None


@pytest.mark.parametrize("srdf", [
    "<robot><group_state name='s'><joint name='x' value='nan'/></group_state></robot>",
    '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY e SYSTEM "file:///etc/passwd">]><robot>&e;</robot>',
    "<robot><disable_collisions link1='a' link2='b'>",
    "<robots/>",
    "/no/such/file.srdf",
    42,
])
def test_a_bad_srdf_given_is_a_urdf_error(srdf):
    with pytest.raises(kin.URDFError, match=r"SRDF|srdf"):
        kin.load("robots/planar_2r.toml", srdf=srdf)


# -- bad input, as everywhere else -------------------------------------------------------------------------
@pytest.mark.parametrize("q", [np.zeros(8), np.full(9, np.nan), "q", [[0.0] * 9] * 2, None, [np.inf] + [0.0] * 8])
def test_bad_configurations_are_kinematics_errors(panda, q):
    for method in (panda.in_collision, panda.collision_pairs):
        with pytest.raises(kin.KinematicsError, match="q"):
            method(q)


@pytest.mark.parametrize("Q", [np.zeros(9), np.zeros((3, 8)), np.full((2, 9), np.nan), "Q", None])
def test_bad_batches_are_kinematics_errors(panda, Q):
    with pytest.raises(kin.KinematicsError, match="Q"):
        panda.in_collision_batch(Q)


def test_an_empty_batch_gives_an_empty_answer(panda):
    assert panda.in_collision_batch(np.zeros((0, 9))).shape == (0,)


def test_named_q_refuses_unknown_names_and_robots_without_an_srdf(panda):
    with pytest.raises(kin.KinematicsError, match="default"):
        panda.named_q("ready")
    with pytest.raises(kin.KinematicsError, match="name must be"):
        panda.named_q(3)
    with pytest.raises(kin.KinematicsError, match="no SRDF"):
        kin.load("robots/planar_2r.toml").named_q("home")


def test_robots_without_collision_geometry_never_collide():
    robot = kin.load("robots/diff_drive_base.toml")  # its chassis and wheels are one body
    assert not robot.in_collision(robot.neutral())
    assert robot.collision_pairs(robot.neutral()) == []
    assert robot.in_collision_batch(robot.random_q_batch(5, rng=0)).tolist() == [False] * 5


def test_every_shipped_urdf_carries_collision_geometry():
    root = Path(__file__).resolve().parent.parent / "urdf"
    for path in sorted(root.glob("*.urdf")):
        assert ET.parse(path).getroot().find("link/collision") is not None, path.name
