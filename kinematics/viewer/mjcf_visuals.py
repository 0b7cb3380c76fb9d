"""The shapes of a robot loaded from MJCF, for the viewer: its geoms as Pinocchio's MJCF parser reads them
(``pin.buildGeomFromMJCF``, default classes, ``fromto`` and materials included), as meshcat geometries
posed in their body's frame.

Boxes, spheres, cylinders, capsules (a cylinder and two spheres) and ellipsoids are drawn; planes are not
(they are infinite); meshes are drawn where their files are found inside the model file's folder
(:func:`kinematics.urdf.mjcf.visual_mjcf`), and a missing one is left out without stopping the viewer. A mesh
file found is read as the URDF viewer reads one (:func:`~kinematics.viewer.meshes.mesh_geometry`: bounded in
size, checked against its suffix); colours are clipped to [0, 1].
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import meshcat.geometry as g
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..errors import URDFError
from ..robot import Robot
from ..robot.model import captured_stderr
from ..urdf.mjcf import parse_mjcf, visual_mjcf
from .meshes import FORMATS, MeshBudget, mesh_geometry

Shape = tuple[g.Geometry, g.Material, NDArray[np.float64]]
# meshcat's cylinders stand on their y axis, MJCF's on z: turn y onto z
_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])


def mjcf_visuals(robot: Robot) -> dict[str, list[Shape]]:
    """The geoms of a robot loaded from MJCF as meshcat shapes, grouped by the body that carries them.

    Parameters
    ----------
    robot : Robot
        A robot loaded from MJCF (``robot.source.kind == "mjcf"``). Its mesh files are looked for inside the
        model file's folder; a robot made from MJCF text shows none.

    Returns
    -------
    dict of str to list of tuple
        Body name → ``[(geometry, material, H)]``: a meshcat geometry, a Phong material of the geom's colour
        and opacity, and the 4×4 transform ``H`` of the shape in the body's frame (scaled for ellipsoids and
        scaled meshes). Planes, height fields and meshes that are missing or in another format than STL,
        DAE or OBJ are left out.

    Raises
    ------
    URDFError
        If the MJCF text does not pass ``kinematics.urdf.mjcf.parse_mjcf``'s checks, Pinocchio cannot
        read its geoms, or a mesh file found is too large or not what its suffix says.
    """
    folder = None if robot.source.path is None else Path(robot.source.path).resolve().parent
    text, _ = visual_mjcf(parse_mjcf(robot.source.text), folder)
    with tempfile.TemporaryDirectory(prefix="kinematics-mjcf-") as tmp:
        path = os.path.join(tmp, "model.xml")
        with open(path, "w", encoding="utf-8") as file:
            file.write(text)
        with captured_stderr() as captured:
            try:
                model = pin.buildModelFromMJCF(path)
                geometry = pin.buildGeomFromMJCF(model, path, pin.GeometryType.VISUAL)
            except Exception as error:  # Pinocchio's parser errors arrive as several Python types
                detail = " ".join(captured.read().split()) or str(error)
                raise URDFError(f"the geoms of robot {robot.name!r} cannot be read: {detail[:500]}") from None
    out: dict[str, list[Shape]] = {}
    meshes: dict[str, g.MeshGeometry] = {}
    budget = MeshBudget()
    for item in geometry.geometryObjects:
        frame = model.frames[item.parentFrame]
        H = (frame.placement.inverse() * item.placement).homogeneous  # both in the parent joint's axes
        r, gr, b, a = (float(v) for v in np.clip(item.meshColor, 0.0, 1.0))
        color = (round(255 * r) << 16) + (round(255 * gr) << 8) + round(255 * b)
        material = g.MeshPhongMaterial(color=color, opacity=a, transparent=a < 1.0)
        shapes = _shapes(item, meshes, budget)
        out.setdefault(frame.name, []).extend((shape, material, H @ pose) for shape, pose in shapes)
    return out


def _shapes(item: Any, meshes: dict[str, g.MeshGeometry],
            budget: MeshBudget) -> list[tuple[g.Geometry, NDArray[np.float64]]]:
    """meshcat geometries (with their poses in the geom's frame) for one Pinocchio GeometryObject; the mesh
    files read are kept in ``meshes`` (one read per file) and charged to ``budget``."""
    shape, kind = item.geometry, type(item.geometry).__name__
    if kind == "Box":
        return [(g.Box(list(2.0 * np.asarray(shape.halfSide))), np.eye(4))]
    if kind == "Sphere":
        return [(g.Sphere(float(shape.radius)), np.eye(4))]
    if kind == "Ellipsoid":
        return [(g.Sphere(1.0), np.diag([*np.asarray(shape.radii, dtype=float), 1.0]))]  # a unit sphere, scaled
    if kind in ("Cylinder", "Capsule"):
        out = [(g.Cylinder(2.0 * float(shape.halfLength), float(shape.radius)), _Y_TO_Z)]
        if kind == "Capsule":
            for end in (-1.0, 1.0):
                H = np.eye(4)
                H[2, 3] = end * float(shape.halfLength)
                out.append((g.Sphere(float(shape.radius)), H))
        return out
    path = Path(item.meshPath) if kind.startswith("BVH") or kind == "Convex" else None
    if path is not None and path.suffix.lower() in FORMATS and path.is_file():
        if str(path) not in meshes:
            meshes[str(path)] = mesh_geometry(path, path.name, budget)
        scale = np.broadcast_to(np.asarray(item.meshScale, dtype=float), (3,))
        mesh = meshes[str(path)]
        return [(g.MeshGeometry(mesh.contents, mesh.mesh_format), np.diag([*scale, 1.0]))]  # one object per node
    return []  # a plane (infinite), a height field, or a mesh in a format meshcat does not read
