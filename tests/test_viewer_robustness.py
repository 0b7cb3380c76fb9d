"""The viewer with hostile or careless input: meshes that are huge, mis-encoded or not what their suffix says;
arguments of the wrong kind; a mobile manipulator whose arm has meshes.

Scenes are recorded without a server (``serve=False``) and decoded as meshcat's browser side would.
Each hostile mesh either raises URDFError naming the file (``bad_mesh="raise"``, the default) or gives a
MeshWarning and a stand-in box (``bad_mesh="warn"``); memory stays bounded (a subprocess measures it).
"""

import json
import shutil
import socket
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest
import tomllib

import kinematics as kin
from kinematics.viewer import MeshWarning, Viewer
from kinematics.viewer import meshes as viewer_meshes
from kinematics.viewer.scene import unpack

ROOT = Path(__file__).resolve().parent.parent
TRIANGLE_STL = (b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                b"endloop\nendfacet\nendsolid t\n")


def robot_with_mesh(folder: Path, name: str, data: bytes | None = None, size: int | None = None) -> kin.Robot:
    """A one-link robot whose visual is the mesh file ``folder/name`` (written from ``data``, or sparse of ``size``)."""
    path = folder / name
    if size is not None:
        with path.open("wb") as file:
            file.truncate(size)  # a sparse file: no disk used, yet it reads as ``size`` zero bytes
    elif data is not None:
        path.write_bytes(data)
    urdf = folder / "r.urdf"
    urdf.write_text(f'<robot name="r"><link name="a"><visual><geometry><mesh filename="{name}"/></geometry></visual>'
                    '</link></robot>')
    return kin.load(str(urdf))


def geometry(viewer: Viewer) -> dict:
    return unpack(viewer.window.node("/meshcat/robot/a/visual_0").object)["object"]["geometries"][0]


CORPUS = ROOT / "tests" / "data" / "hostile" / "meshes"
EXPECTED = tomllib.loads((CORPUS / "EXPECTED.toml").read_text(encoding="utf-8"))
GENERATED = {  # file name -> (a sparse size or None for no file, fragment of the error): too big to commit
    "huge.stl": (200 * 2**20, "is 209715200 bytes; at most 67108864"),  # used to take 780 MiB
    "sparse_3gib.stl": (3 * 2**30, "at most 67108864"),  # used to end in MemoryError
    "missing.stl": (None, "not found"),
}


def test_every_mesh_of_the_corpus_has_an_expectation():
    assert sorted(p.name for p in CORPUS.iterdir() if p.name != "EXPECTED.toml") == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED) + sorted(GENERATED))
def test_an_unreadable_mesh_raises_naming_it_or_warns_and_draws_a_box(tmp_path, name):
    if name in GENERATED:
        size, fragment = GENERATED[name]
        robot = robot_with_mesh(tmp_path, name, size=size) if size else robot_with_mesh(tmp_path, name)
    else:
        fragment = EXPECTED[name]["match"]
        robot = robot_with_mesh(tmp_path, name, (CORPUS / name).read_bytes())
    with pytest.raises(kin.URDFError, match=fragment) as error:
        Viewer(robot, serve=False)
    assert name in str(error.value) and len(str(error.value)) < 600
    with pytest.warns(MeshWarning, match=fragment):
        viewer = Viewer(robot, serve=False, bad_mesh="warn")
    box = geometry(viewer)
    assert box["type"] == "BoxGeometry" and box["width"] == viewer_meshes.STAND_IN_SIZE


def test_a_latin1_collada_file_that_declares_its_encoding_is_decoded_as_it_says(tmp_path):
    text = '<?xml version="1.0" encoding="ISO-8859-1"?><COLLADA><asset><contributor>Fran\xe7ois</contributor>' \
           "</asset></COLLADA>"
    viewer = Viewer(robot_with_mesh(tmp_path, "latin1.dae", text.encode("latin-1")), serve=False)
    assert geometry(viewer)["data"] == text  # "ç" arrives as the character, not as a byte that breaks UTF-8


def test_a_binary_stl_and_an_obj_with_a_latin1_comment_load(tmp_path):
    triangle = np.array([[0, 0, 1], [0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32).tobytes() + b"\x00\x00"
    binary = b"solid header that lies".ljust(80, b" ") + (1).to_bytes(4, "little") + triangle
    viewer = Viewer(robot_with_mesh(tmp_path, "tri.stl", binary), serve=False)
    assert geometry(viewer)["format"] == "stl" and geometry(viewer)["data"].data == binary
    obj = "# modelé par Zoë\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
    viewer = Viewer(robot_with_mesh(tmp_path, "tri.obj", obj.encode("latin-1")), serve=False)
    assert geometry(viewer)["data"] == obj


def test_the_meshes_of_one_scene_share_a_budget(tmp_path, monkeypatch):
    (tmp_path / "a.stl").write_bytes(TRIANGLE_STL)
    (tmp_path / "b.stl").write_bytes(TRIANGLE_STL + b" ")
    urdf = tmp_path / "two.urdf"
    urdf.write_text('<robot name="two"><link name="a"><visual><geometry><mesh filename="a.stl"/></geometry></visual>'
                    '<visual><geometry><mesh filename="a.stl"/></geometry></visual>'
                    '<visual><geometry><mesh filename="b.stl"/></geometry></visual></link></robot>')
    robot = kin.load(str(urdf))
    monkeypatch.setattr(viewer_meshes, "MAX_SCENE_MESH_BYTES", 2 * len(TRIANGLE_STL) + 1)  # a.stl counts once
    Viewer(robot, serve=False)
    (tmp_path / "b.stl").write_bytes(TRIANGLE_STL + b"  ")
    with pytest.raises(kin.URDFError, match=f"would hold more than {2 * len(TRIANGLE_STL) + 1} bytes"):
        Viewer(robot, serve=False)


def test_a_huge_mesh_is_refused_with_bounded_memory(tmp_path):
    """The issue's 200 MiB STL took 780 MiB: now it is refused before a byte is read, and a 60 MiB one (under the
    cap) is drawn in at most ~5 times its size."""
    script = textwrap.dedent(f"""
        import json, resource, sys, warnings
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        import kinematics as kin
        from kinematics.viewer import Viewer
        from test_viewer_robustness import robot_with_mesh
        from pathlib import Path
        folder = Path({str(tmp_path)!r})
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        try:
            Viewer(robot_with_mesh(folder, "huge.stl", size=200 * 2**20), serve=False)
        except kin.URDFError as error:
            refused = str(error)
        after_huge = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        n = (60 * 2**20 - 84) // 50
        Viewer(robot_with_mesh(folder, "big.stl", b"x" * 80 + n.to_bytes(4, "little") + bytes(50 * n)), serve=False)
        after_big = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(json.dumps([refused, before, after_huge, after_big]))
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    refused, before, after_huge, after_big = json.loads(done.stdout.splitlines()[-1])
    assert "at most" in refused and after_huge - before < 20
    assert after_big - before < 5 * 60, f"a 60 MiB mesh took {after_big - before:.0f} MiB"


def test_viewer_arguments_of_the_wrong_kind_name_the_argument(tmp_path):
    robot = kin.load(str(ROOT / "robots" / "planar_2r.toml"))
    viewer = Viewer(robot, serve=False)
    cases = {
        "repetitions": lambda: viewer.animate(np.zeros((2, 2)), repetitions=10**30),
        "color": lambda: viewer.show_line("x", np.zeros((2, 3)), color=2**70),
        "height": lambda: viewer.inline_html(height="100px"),
        "port": lambda: Viewer(robot, port=True),
        "bad_mesh": lambda: Viewer(robot, serve=False, bad_mesh="ignore"),
        "robot": lambda: Viewer(3, serve=False),
    }
    for argument, call in cases.items():
        with pytest.raises(kin.KinematicsError, match=rf"^{argument}\b"):
            call()
    for color in (-1, True, 1.5, "red"):
        with pytest.raises(kin.KinematicsError, match="color"):
            viewer.show_line("x", np.zeros((2, 3)), color=color)
    viewer.show_line("x", np.zeros((2, 3)), color=np.int64(0xFFFFFF))  # the largest colour, as a numpy integer
    assert "height: 250px" in viewer.inline_html(height=250.0)


def test_a_robot_name_or_path_is_loaded_and_a_numpy_port_is_a_port():
    path = str(ROOT / "robots" / "planar_2r.toml")
    viewer = Viewer(path, serve=False)
    assert viewer.robot is not None and viewer.robot.dof == 2
    with socket.socket() as probe:  # a port free right now
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    with Viewer(path, port=np.int64(port)) as served:  # np.int64 used to be rejected
        assert served.url == f"http://127.0.0.1:{port}/static/"


def test_a_mobile_manipulator_whose_arm_urdf_has_meshes_can_be_viewed(tmp_path):
    """The combined URDF used to lose the arm's folder, so its relative mesh paths could not resolve."""
    folder = tmp_path / "robot"
    (folder / "meshes").mkdir(parents=True)
    (folder / "meshes" / "tri.stl").write_bytes(TRIANGLE_STL)
    shutil.copy(ROOT / "robots" / "diff_drive_base.toml", folder / "base.toml")
    (folder / "arm.urdf").write_text(
        '<robot name="arm"><link name="a"><visual><geometry><mesh filename="meshes/tri.stl"/></geometry></visual>'
        '</link><link name="tip"/><joint name="hinge" type="revolute"><parent link="a"/><child link="tip"/>'
        '<origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        "</robot>")
    (folder / "mm.toml").write_text('kind = "mobile_manipulator"\nname = "mm"\nbase = "base.toml"\n'
                                    '[arm]\ndescription = "arm.urdf"\nprefix = "arm_"\nxyz = [0.1, 0, 0.2]\n')
    robot = kin.load(str(folder / "mm.toml"))
    viewer = Viewer(robot, serve=False)
    mesh = unpack(viewer.window.node("/meshcat/robot/arm_a/visual_0").object)["object"]["geometries"][0]
    assert mesh["format"] == "stl" and mesh["data"].data == TRIANGLE_STL
    np.testing.assert_allclose(robot.fk(np.zeros(4), "arm_a")[:3, 3], [0.1, 0, 0.2])


def test_warn_mode_keeps_the_package_boundary(tmp_path):
    """A mesh outside its package is never read, with either choice: the stand-in box is all that is drawn."""
    (tmp_path / "secret.stl").write_bytes(TRIANGLE_STL)
    folder = tmp_path / "pkg"
    folder.mkdir()
    robot = robot_with_mesh(folder, "../../secret.stl")
    with pytest.raises(kin.URDFError, match="escapes its package"):
        Viewer(robot, serve=False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        viewer = Viewer(robot, serve=False, bad_mesh="warn")
    assert [w.category for w in caught] == [MeshWarning]
    assert geometry(viewer)["type"] == "BoxGeometry"


def test_a_package_mesh_of_urdf_text_not_found_says_to_pass_package_dirs(tmp_path):
    urdf = ('<robot name="r"><link name="a"><visual><geometry><mesh filename="package://pkg/meshes/a.stl"/>'
            "</geometry></visual></link></robot>")
    with pytest.raises(kin.URDFError, match=r"not found; .*pass package_dirs="):
        Viewer(kin.load(urdf), serve=False)
    (tmp_path / "pkg" / "meshes").mkdir(parents=True)
    (tmp_path / "pkg" / "meshes" / "a.stl").write_bytes(TRIANGLE_STL)
    viewer = Viewer(kin.load(urdf, package_dirs=[tmp_path]), serve=False)  # the hint's fix
    assert geometry(viewer)["format"] == "stl"
