"""The viewer on robots loaded from MJCF (its geoms, posed as MuJoCo poses them: ``geom_xpos``/``geom_xmat``)
and on frames added with ``robot.add_frame`` (posed by ``robot.fk``)."""

import numpy as np
import pytest

import kinematics as kin
from kinematics.viewer import Viewer
from kinematics.viewer.scene import unpack

mujoco = pytest.importorskip("mujoco")

STL = ("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
       "endsolid t\n")
MODEL = """<mujoco model="shapes">
  <compiler angle="radian" meshdir="meshes"/>
  <asset>
    {mesh_asset}
    {missing_asset}
  </asset>
  <worldbody>
    <body name="base" pos="0.1 0 0.2" quat="1 0 0 1">
      <geom name="base_box" type="box" size="0.1 0.2 0.05" pos="0 0 -0.05" rgba="0.2 0.4 0.6 1"/>
      {missing_geom}
      <body name="link" pos="0 0 0.1" euler="0.3 0.2 0.1">
        <joint name="j" axis="0 1 0"/>
        <geom name="link_sphere" type="sphere" size="0.04" pos="0.1 0 0"/>
        <geom name="link_capsule" type="capsule" fromto="0 0 0 0.3 0 0" size="0.02"/>
        <geom name="link_cylinder" type="cylinder" size="0.03 0.05" pos="0 0.1 0" euler="0.5 0 0"/>
        <geom name="link_ellipsoid" type="ellipsoid" size="0.03 0.04 0.05" pos="0 0 0.1"/>
        {mesh_geom}
      </body>
    </body>
  </worldbody>
</mujoco>"""
MESH = ('<mesh name="tri" file="tri.stl"/>', '<geom name="link_mesh" type="mesh" mesh="tri" pos="0.2 0 0"/>')
MISSING = ('<mesh name="gone" file="gone.stl"/>', '<geom type="mesh" mesh="gone"/>')


def transform(viewer, path):
    node = viewer.window.node(f"/meshcat/{path}")
    return np.array(unpack(node.transform)["matrix"]).reshape(4, 4).T  # meshcat sends column-major


def shapes(viewer, body):
    """[(geometry type, world pose)] of the body's scene nodes, in order."""
    out = []
    for key, node in viewer.window.node(f"/meshcat/robot/{body}").items():
        kind = unpack(node.object)["object"]["geometries"][0]["type"]
        out.append((kind, transform(viewer, f"robot/{body}") @ transform(viewer, f"robot/{body}/{key}")))
    return out


def test_mjcf_geoms_are_drawn_where_mujoco_puts_them_and_a_missing_mesh_is_left_out(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tri.stl").write_text(STL, encoding="utf-8")
    path = tmp_path / "shapes.xml"
    path.write_text(MODEL.format(mesh_asset=MESH[0], mesh_geom=MESH[1], missing_asset=MISSING[0],
                                 missing_geom=MISSING[1]), encoding="utf-8")
    robot = kin.load(path)
    q = np.array([0.7])
    viewer = Viewer(robot, q, serve=False)
    # MuJoCo's reference without the meshes (it reads binary STL only, and poses a mesh at its centre of mass)
    reference = mujoco.MjModel.from_xml_string(MODEL.format(mesh_asset="", mesh_geom="", missing_asset="",
                                                            missing_geom=""))
    data = mujoco.MjData(reference)
    data.qpos[:] = q
    mujoco.mj_kinematics(reference, data)

    def geom_pose(name, kind=mujoco.mjtObj.mjOBJ_GEOM):
        i = mujoco.mj_name2id(reference, kind, name)
        pos, mat = (data.geom_xpos, data.geom_xmat) if kind == mujoco.mjtObj.mjOBJ_GEOM else (data.xpos, data.xmat)
        H = np.eye(4)
        H[:3, :3], H[:3, 3] = mat[i].reshape(3, 3), pos[i]
        return H

    base = shapes(viewer, "base")
    assert [kind for kind, _ in base] == ["BoxGeometry"]  # the geom of the missing mesh is left out
    np.testing.assert_allclose(base[0][1], geom_pose("base_box"), atol=1e-9)
    link = shapes(viewer, "link")

    def drawn(kind, H):
        return any(k == kind and np.allclose(pose, H, atol=1e-9) for k, pose in link)

    assert drawn("SphereGeometry", geom_pose("link_sphere"))
    ellipsoid = next(pose for k, pose in link
                     if k == "SphereGeometry" and not np.allclose(pose[:3, :3].T @ pose[:3, :3], np.eye(3)))
    scale = np.sqrt(np.diag(ellipsoid[:3, :3].T @ ellipsoid[:3, :3]))  # meshcat's ellipsoid: a unit sphere, scaled
    np.testing.assert_allclose(scale, [0.03, 0.04, 0.05], atol=1e-12)
    np.testing.assert_allclose(ellipsoid @ np.diag([*1 / scale, 1]), geom_pose("link_ellipsoid"), atol=1e-9)
    mesh = next(H for kind, H in link if kind == "_meshfile")
    np.testing.assert_allclose(mesh, geom_pose("link", mujoco.mjtObj.mjOBJ_BODY) @ kin.make_transform(p=[0.2, 0, 0]),
                               atol=1e-9)
    Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
    cylinders = [H @ np.linalg.inv(Y_TO_Z) for kind, H in shapes(viewer, "link") if kind == "CylinderGeometry"]
    for name in ("link_cylinder", "link_capsule"):  # the capsule is a cylinder between two spheres
        G = geom_pose(name)  # symmetric shapes: the centre and the axis line (either direction, any turn about it)
        assert any(np.allclose(H[:3, 3], G[:3, 3], atol=1e-9) and abs(H[:3, 2] @ G[:3, 2]) > 1 - 1e-12
                   for H in cylinders), name
    assert "three.js" in viewer.static_html() or "MeshCat" in viewer.static_html()


def test_mjcf_meshes_are_read_within_the_scene_budget_and_colours_are_clipped(tmp_path, monkeypatch):
    import kinematics.viewer.meshes as meshes

    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tri.stl").write_text(STL, encoding="utf-8")
    path = tmp_path / "shapes.xml"
    text = MODEL.format(mesh_asset=MESH[0], mesh_geom=MESH[1], missing_asset="", missing_geom="")
    path.write_text(text.replace('rgba="0.2 0.4 0.6 1"', 'rgba="2 0.4 -1 1"'), encoding="utf-8")
    robot = kin.load(path)
    box = unpack(Viewer(robot, serve=False).window.node("/meshcat/robot/base/visual_0").object)
    assert box["object"]["materials"][0]["color"] == (255 << 16) + (round(255 * 0.4) << 8)  # red 2 → 1, blue −1 → 0
    monkeypatch.setattr(meshes, "MAX_SCENE_MESH_BYTES", len(STL) - 1)  # the scene may not hold tri.stl
    with pytest.raises(kin.URDFError, match=r"tri\.stl"):
        Viewer(robot, serve=False)


def test_added_frames_get_triads_that_follow_fk():
    robot = kin.load("ur5")
    robot.add_frame("camera", "wrist_2_link", kin.make_transform(kin.rot_y(0.4), [0.0, 0.05, 0.1]))
    q = robot.random_q(1)
    viewer = Viewer(robot, q, serve=False)
    np.testing.assert_allclose(transform(viewer, "frames/user/camera"), robot.fk(q, "camera"), atol=1e-12)
    q2 = robot.random_q(2)
    viewer.display(q2)
    np.testing.assert_allclose(transform(viewer, "frames/user/camera"), robot.fk(q2, "camera"), atol=1e-12)
