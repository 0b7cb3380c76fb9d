"""The meshcat viewer: the scene it builds, and the server it starts and always ends.

Scene tests record commands without a server (``serve=False``) and decode them as meshcat's
browser side would; poses are compared with the pure-numpy DH product and with the URDF's own
numbers. Server tests read /proc for listening sockets and processes (no psutil).
"""

import os
import signal
import socket
import subprocess
import sys
import textwrap
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

import kinematics as kin
from kinematics.viewer import Viewer
from kinematics.viewer.scene import unpack

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
ROOT = ROBOTS.parent


def transform(viewer, path):
    node = viewer.window.node(f"/meshcat/{path}")
    return np.array(unpack(node.transform)["matrix"]).reshape(4, 4).T  # meshcat sends column-major


def scene_object(viewer, path):
    return unpack(viewer.window.node(f"/meshcat/{path}").object)["object"]


def positions(obj):
    attribute = obj["geometries"][0]["data"]["attributes"]["position"]
    return np.frombuffer(attribute["array"].data, dtype=np.float32).reshape(-1, 3)


def visible(viewer, path):
    """The last "visible" value set on a path (meshcat's default is True)."""
    properties = viewer.window.node(f"/meshcat/{path}").properties
    values = [unpack(p)["value"] for p in properties if unpack(p)["property"] == "visible"]
    return values[-1] if values else True


# -- scene --------------------------------------------------------------------------------------
def test_meshes_stl_obj_dae_from_a_urdf_with_scale_and_origin(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tri.stl").write_text(
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nendsolid t\n")
    (tmp_path / "meshes" / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "meshes" / "tri.dae").write_text('<?xml version="1.0"?><COLLADA version="1.4.1"></COLLADA>\n')
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(textwrap.dedent("""\
        <robot name="arm">
          <material name="red"><color rgba="1 0 0 1"/></material>
          <link name="base"><visual><geometry><mesh filename="meshes/tri.stl" scale="2 3 4"/></geometry>
            <material name="red"/></visual></link>
          <link name="upper"><visual><origin xyz="0 0 0.25" rpy="0 0 1.5707963267948966"/>
            <geometry><mesh filename="meshes/tri.obj"/></geometry></visual>
            <visual><geometry><mesh filename="meshes/tri.dae"/></geometry></visual></link>
          <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
            <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
        </robot>"""))
    robot = kin.load(str(urdf))
    viewer = Viewer(robot, [0.7], serve=False)
    formats = {path: scene_object(viewer, path)["geometries"][0]["format"]
               for path in ("robot/base/visual_0", "robot/upper/visual_0", "robot/upper/visual_1")}
    assert formats == {"robot/base/visual_0": "stl", "robot/upper/visual_0": "obj", "robot/upper/visual_1": "dae"}
    obj = viewer.window.node("/meshcat/robot/upper/visual_0")
    assert unpack(obj.object)["object"]["geometries"][0]["data"] == (tmp_path / "meshes" / "tri.obj").read_text()
    # the mesh scale
    np.testing.assert_allclose(transform(viewer, "robot/base/visual_0"), np.diag([2.0, 3.0, 4.0, 1.0]))
    material = scene_object(viewer, "robot/base/visual_0")["materials"][0]
    assert material["color"] == 0xFF0000  # the URDF's named material
    # link pose: the joint origin, then a turn of 0.7 rad about y (written out by hand)
    c, s = np.cos(0.7), np.sin(0.7)
    np.testing.assert_allclose(transform(viewer, "robot/upper"),
                               [[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0.5], [0, 0, 0, 1]], atol=1e-12)
    np.testing.assert_allclose(transform(viewer, "robot/upper/visual_0"),
                               [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0.25], [0, 0, 0, 1]], atol=1e-12)


def test_missing_mesh_is_a_urdf_error(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text('<robot name="a"><link name="b"><visual><geometry><mesh filename="nowhere.stl"/></geometry>'
                    '</visual></link></robot>')
    with pytest.raises(kin.URDFError, match=r"nowhere\.stl"):
        Viewer(kin.load(str(urdf)), serve=False)


def test_panda_gets_every_dae_visual_of_its_urdf():
    robot = kin.load("panda")
    viewer = Viewer(robot, serve=False)
    text = robot.to_urdf()
    visuals = [node for link, node in viewer.window.node("/meshcat/robot").items() for name in node
               if name.startswith("visual")]
    assert len(visuals) == text.count("<visual>") == 11
    hand = scene_object(viewer, "robot/panda_hand/visual_0")["geometries"][0]
    assert hand["format"] == "dae"
    assert hand["data"] == robot.mesh_path("package://example-robot-data/robots/panda_description/meshes/visual/hand.dae").read_text()


def test_dh_robot_primitives_and_poses_match_the_dh_product():
    robot = kin.load(str(ROBOTS / "puma560.toml"))
    q = np.random.default_rng(3).uniform(-1, 1, robot.dof)
    viewer = Viewer(robot, q, serve=False)
    kinds = {obj["geometries"][0]["type"] for link in viewer.window.node("/meshcat/robot").values()
             for obj in (unpack(node.object)["object"] for node in link.values())}
    assert {"CylinderGeometry", "SphereGeometry"} <= kinds
    np.testing.assert_allclose(transform(viewer, "frames/ee"), robot.dh.fk(q), atol=1e-12)
    frames = robot.dh.frames(q)  # frames {0}..{n} of the DH product
    for k in range(robot.dof + 1):
        np.testing.assert_allclose(transform(viewer, f"robot/frame_{k}"), frames[k], atol=1e-12)
    # a DH cylinder stands on the joint's z axis: the meshcat cylinder's y axis must map onto it
    H = transform(viewer, "robot/frame_0") @ transform(viewer, "robot/frame_0/visual_0")
    np.testing.assert_allclose(H[:3, 1], frames[0][:3, 2], atol=1e-12)


def test_triads_for_world_joints_and_ee_show_and_hide():
    robot = kin.load(str(ROBOTS / "planar_2r.toml"))
    viewer = Viewer(robot, [0.3, -0.2], serve=False)
    assert set(viewer.window.node("/meshcat/frames/joints")) == {"joint1", "joint2"}
    for path in ("frames/world", "frames/ee", "frames/joints/joint1"):
        colours = scene_object(viewer, path)["geometries"][0]["data"]["attributes"]["color"]
        assert colours["itemSize"] == 3  # vertex-coloured RGB lines
    c = np.cos(0.3)
    np.testing.assert_allclose(transform(viewer, "frames/joints/joint2")[:3, 3], [0.5 * c, 0.5 * np.sin(0.3), 0],
                               atol=1e-12)
    viewer.show_frames(joints=False, ee=False)
    assert (visible(viewer, "frames/world"), visible(viewer, "frames/joints"),
            visible(viewer, "frames/ee")) == (True, False, False)
    viewer.show_frames(ee=True)
    assert (visible(viewer, "frames/joints"), visible(viewer, "frames/ee")) == (False, True)


def test_animation_keys_and_end_effector_path_follow_the_trajectory():
    robot = kin.load(str(ROBOTS / "planar_2r.toml"))
    viewer = Viewer(robot, serve=False)
    Q = np.column_stack([np.linspace(0, np.pi / 2, 7), np.linspace(0, -np.pi / 3, 7)])
    path = viewer.animate(Q, dt=0.1)
    expected = np.array([robot.dh.fk(q)[:3, 3] for q in Q])
    np.testing.assert_allclose(path, expected, atol=1e-12)
    np.testing.assert_allclose(positions(scene_object(viewer, "path/ee")), expected, atol=1e-6)  # float32 on the wire
    animation = unpack(viewer.window.tree.animation)["animations"]
    clips = {entry["path"]: entry["clip"] for entry in animation}
    clip = clips["/meshcat/frames/ee"]
    assert clip["fps"] == pytest.approx(10.0)
    track = next(t for t in clip["tracks"] if t["name"] == ".position")
    assert [key["time"] for key in track["keys"]] == list(range(7))
    np.testing.assert_allclose([key["value"] for key in track["keys"]], expected, atol=1e-12)
    np.testing.assert_allclose(transform(viewer, "frames/ee"), robot.dh.fk(Q[-1]), atol=1e-12)  # left at the end
    with pytest.raises(kin.KinematicsError, match="trajectory"):
        viewer.animate(np.zeros((3, 5)))
    with pytest.raises(kin.KinematicsError, match="dt"):
        viewer.animate(Q, dt=0.0)


def test_point_cloud_of_workspace_samples():
    robot = kin.load(str(ROBOTS / "planar_2r.toml"))
    viewer = Viewer(robot, serve=False)
    rng = np.random.default_rng(0)
    points = robot.fk_batch(robot.random_q_batch(300, rng))[:, :3, 3]
    viewer.show_points(points, name="workspace")
    cloud = scene_object(viewer, "points/workspace")
    assert cloud["object"]["type"] == "Points"
    np.testing.assert_allclose(positions(cloud), points, atol=1e-6)
    assert np.all(np.linalg.norm(positions(cloud)[:, :2], axis=1) <= 1.0 + 1e-6)  # l1 + l2 = 1 m
    with pytest.raises(kin.KinematicsError, match="points"):
        viewer.show_points(points[:, :2])
    with pytest.raises(kin.KinematicsError, match="color"):
        viewer.show_points(points, color=(2.0, 0, 0))


def test_mobile_path_and_instantaneous_centre():
    # a unicycle with constant v and ω turns on a circle of radius v/ω about a fixed centre
    v, omega, x0 = 0.5, 0.25, np.array([1.0, -1.0, 0.3])
    t = np.linspace(0, 8, 41)
    theta = x0[2] + omega * t
    path = np.column_stack([x0[0] + v / omega * (np.sin(theta) - np.sin(x0[2])),
                            x0[1] - v / omega * (np.cos(theta) - np.cos(x0[2])), theta])
    centre = x0[:2] + v / omega * np.array([-np.sin(x0[2]), np.cos(x0[2])])
    viewer = Viewer(serve=False)
    viewer.show_mobile(path, centre, name="cart")
    line = positions(scene_object(viewer, "mobile/cart/path"))
    np.testing.assert_allclose(line[:, :2], path[:, :2], atol=1e-5)
    assert np.all(line[:, 2] == 0)
    np.testing.assert_allclose(transform(viewer, "mobile/cart/center")[:3, 3], [*centre, 0], atol=1e-12)
    radius = positions(scene_object(viewer, "mobile/cart/radius"))
    assert np.linalg.norm(radius[1] - radius[0]) == pytest.approx(v / omega, rel=1e-6)
    headings = viewer.window.node("/meshcat/mobile/cart/headings")
    assert 2 <= len(headings) <= 10
    H = transform(viewer, "mobile/cart/headings/0")
    np.testing.assert_allclose(H[:2, 0], [np.cos(theta[0]), np.sin(theta[0])], atol=1e-12)  # x axis along the heading
    viewer.show_mobile(path[:3], name="cart")  # redrawn without a centre: the old marker goes
    assert viewer.window.node("/meshcat/mobile/cart/center") is None


def test_static_html_is_self_contained_and_inline_html_embeds_it():
    viewer = Viewer(kin.load(str(ROBOTS / "planar_2r.toml")), serve=False)
    page = viewer.static_html()
    assert "<script src" not in page and "MeshCat.Viewer" in page and "handle_command_bytearray" in page
    assert len(page) < 1_500_000
    inline = viewer.inline_html(300)
    assert inline.startswith("<iframe srcdoc=") and "&quot;" in inline and '"' not in inline.split('"', 2)[1]
    assert viewer._repr_html_() == viewer.inline_html()


def test_display_needs_a_robot_and_checks_q():
    with pytest.raises(kin.KinematicsError, match="robot"):
        Viewer(serve=False).display([0.0])
    viewer = Viewer(kin.load(str(ROBOTS / "planar_2r.toml")), serve=False)
    with pytest.raises(kin.KinematicsError):
        viewer.display([0.0, np.nan])


def test_a_frame_added_after_the_viewer_was_built_gets_its_triad_on_display():
    robot = kin.load(str(ROBOTS / "planar_2r.toml"))
    viewer = Viewer(robot, serve=False)
    robot.add_frame("tcp", robot.ee_frame, kin.make_transform(kin.rot_z(0.5), [0.1, 0.0, 0.0]))
    q = [0.3, -0.2]
    viewer.display(q)
    colours = scene_object(viewer, "frames/user/tcp")["geometries"][0]["data"]["attributes"]["color"]
    assert colours["itemSize"] == 3  # a triad, as the frames there at the build get
    np.testing.assert_allclose(transform(viewer, "frames/user/tcp"), robot.fk(q, "tcp"), atol=1e-12)


def test_scene_names_must_be_non_empty_strings():
    viewer = Viewer(kin.load(str(ROBOTS / "planar_2r.toml")), serve=False)
    for bad in ("", "/", 3, None):  # "" and "/" would address the scene's root (or the group's node)
        with pytest.raises(kin.KinematicsError, match="name must be a non-empty string"):
            viewer.show_line(bad, [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
        with pytest.raises(kin.KinematicsError, match="name must be a non-empty string"):
            viewer.show_points([[0.0, 0.0, 0.0]], name=bad)
        with pytest.raises(kin.KinematicsError, match="name must be a non-empty string"):
            viewer.show_mobile([[0.0, 0.0, 0.0]], name=bad)
    assert viewer.window.node("/meshcat").object is None and viewer.window.node("/meshcat/points") is None


def test_save_html_needs_a_path(tmp_path):
    viewer = Viewer(serve=False)
    for bad in (None, 1.5):
        with pytest.raises(kin.KinematicsError, match=r"path must be a file path \(str or os\.PathLike\)"):
            viewer.save_html(bad)
    viewer.save_html(tmp_path / "scene.html")
    assert "MeshCat.Viewer" in (tmp_path / "scene.html").read_text(encoding="utf-8")


def test_show_frames_takes_true_false_or_none_and_changes_nothing_on_a_bad_one():
    viewer = Viewer(kin.load(str(ROBOTS / "planar_2r.toml")), serve=False)
    with pytest.raises(kin.KinematicsError, match="world must be True, False or None; got 'no'"):
        viewer.show_frames(world="no")
    with pytest.raises(kin.KinematicsError, match="ee must be True, False or None; got 0"):
        viewer.show_frames(joints=False, ee=0)
    assert visible(viewer, "frames/joints") is True  # joints=False was not applied either
    viewer.show_frames(joints=np.False_)
    assert visible(viewer, "frames/joints") is False


def test_point_colours_out_of_range_are_told_the_range():
    viewer = Viewer(serve=False)
    points = np.zeros((2, 3))
    with pytest.raises(kin.KinematicsError, match=r"color must lie in \[0, 1\]; got 2\.0"):
        viewer.show_points(points, color=(2.0, 0.0, 0.0))
    with pytest.raises(kin.KinematicsError, match=r"color must lie in \[0, 1\]; got -0\.5"):
        viewer.show_points(points, color=[[0.0, 0.0, 0.0], [0.0, -0.5, 0.0]])
    with pytest.raises(kin.KinematicsError, match=r"color must have shape \(3,\) or \(2, 3\)"):
        viewer.show_points(points, color=np.zeros((3, 3)))


def colors(viewer, link):
    """The last colour property sent to each visual of ``link`` (None where none was)."""
    out = []
    for _, node in sorted(viewer.window.node(f"/meshcat/robot/{link}").items()):
        sent = [unpack(p)["value"] for p in node.properties if unpack(p)["property"] == "color"]
        out.append(sent[-1] if sent else None)
    return out


def test_show_collisions_paints_the_colliding_links_and_restores_them():
    robot = kin.load(str(ROBOTS / "planar_3r.toml"))
    viewer = Viewer(robot, serve=False)
    folded = [0.0, 2.8, -np.pi / 2 - 2.8]  # link 3 down through link 1
    pairs = viewer.show_collisions(folded)
    assert [(a, b) for a, b, _ in pairs] == [("link_1", "link_3")]
    assert pairs == robot.collision_pairs(folded)
    red = list(map(float, kin.viewer.viewer.COLLISION_COLOR))
    assert all(c == red for c in colors(viewer, "link_1") + colors(viewer, "link_3"))
    assert all(c is None for c in colors(viewer, "link_2"))  # never painted
    np.testing.assert_allclose(transform(viewer, "robot/link_3"), robot.fk(folded, "link_3"), atol=1e-12)
    blue = [0.1, 0.2, 0.9, 1.0]  # the same pairs in another colour: repainted
    viewer.show_collisions(folded, color=blue)
    assert all(c == blue for c in colors(viewer, "link_1") + colors(viewer, "link_3"))
    assert viewer.show_collisions([0.0, 0.0, 0.0]) == []
    own = [0.75, 0.75, 0.75, 1.0]  # the DH rods' material colour in the URDF
    assert all(np.allclose(c, own, atol=1 / 255) for c in colors(viewer, "link_1") + colors(viewer, "link_3"))
    with pytest.raises(kin.KinematicsError, match="color"):
        viewer.show_collisions(folded, color=(1.0, 0.0, 0.0))
    with pytest.raises(kin.KinematicsError, match="robot"):
        Viewer(serve=False).show_collisions([0.0])
    with pytest.raises(kin.KinematicsError, match="robot"):
        Viewer(serve=False).collision_paint([])


# -- server -------------------------------------------------------------------------------------
def listening(port: int) -> set[str]:
    """Local addresses (hex, as in /proc/net/tcp) with a listening TCP socket on ``port``."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if os.path.exists(table):
            for line in Path(table).read_text().splitlines()[1:]:
                local, state = line.split()[1], line.split()[3]
                address, hex_port = local.split(":")
                if state == "0A" and int(hex_port, 16) == port:
                    found.add(address)
    return found


def running(pid: int) -> bool:
    """True if process ``pid`` exists and is not a zombie."""
    try:
        return open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def group_members(pgid: int) -> list[int]:
    members = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            except (FileNotFoundError, ProcessLookupError):
                continue
            if int(fields[2]) == pgid and fields[0] != "Z":
                members.append(int(entry))
    return members


def wait_until(condition, timeout=10.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.05)
    return condition()


def port_of(url: str) -> int:
    return int(url.rsplit(":", 1)[1].split("/")[0])


def test_server_binds_localhost_falls_back_from_7000_prints_url_and_ends_on_close(capsys):
    blocker = socket.socket()
    blocker.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as tornado does: a port in TIME_WAIT is free
    try:
        blocker.bind(("127.0.0.1", 7000))
        blocker.listen()
    except OSError:
        pass  # 7000 is taken already, which is what this test needs
    try:
        with Viewer(kin.load(str(ROBOTS / "planar_2r.toml"))) as viewer:
            port, pid = port_of(viewer.url), viewer.server.pid
            assert viewer.url == f"http://127.0.0.1:{port}/static/" and port != 7000
            assert f"kinematics viewer: {viewer.url}" in capsys.readouterr().out
            assert listening(port) == {"0100007F"}  # 127.0.0.1 only, no 0.0.0.0 nor ::
            with urllib.request.urlopen(viewer.url, timeout=10) as page:
                assert "MeshCat.Viewer" in page.read().decode()
            with pytest.raises(kin.KinematicsError, match=f"port {port}"):
                Viewer(port=port)  # a port asked for and taken is an error, not a silent fallback
        assert not running(pid) and group_members(pid) == []
        assert listening(port) == set()
    finally:
        blocker.close()


def _script(body: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(body)], stdout=subprocess.PIPE, text=True, cwd=ROOT)


def test_no_server_left_after_a_script_exits_without_closing():
    script = _script("""
        from kinematics.viewer import Viewer
        viewer = Viewer()
        print("pid", viewer.server.pid, flush=True)
    """)
    out, _ = script.communicate(timeout=60)
    pid = int(out.split("pid")[1])
    assert script.returncode == 0
    assert not running(pid) and group_members(pid) == []


def test_no_server_left_after_its_owner_is_killed():
    script = _script("""
        import time
        from kinematics.viewer import Viewer
        viewer = Viewer()
        print("pid", viewer.server.pid, flush=True)
        time.sleep(60)
    """)
    try:
        pid = int(next(line for line in script.stdout if line.startswith("pid")).split()[1])
        assert running(pid)
        script.send_signal(signal.SIGKILL)  # no atexit, no close(): the server notices by itself
        script.wait(10)
        assert wait_until(lambda: not running(pid), timeout=10)
        assert group_members(pid) == []
    finally:
        script.kill()
        script.wait()
