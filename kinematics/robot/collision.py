"""Self-collision through Pinocchio's collision geometry (coal), and an SRDF's named group states.

Which configurations can a robot really take (§3.8 chooses among several IK solutions)? The
robot's URDF ``<collision>`` shapes become a ``pinocchio.GeometryModel`` (``buildGeomFromUrdfString``
with ``pin.COLLISION``; DH robots get their rods as capsules, :mod:`kinematics.dh.urdf`), and a
configuration collides when two checked shapes overlap (``computeCollisions``). Checked are all
pairs of shapes on different links except

* shapes on one rigid body (links joined by fixed joints, which Pinocchio merges into one body),
* adjacent bodies — a body and its parent joint's body, skipping bodies that carry no collision
  geometry (as MoveIt's setup assistant does: a zero-length DH link or a massless link between two
  joints leaves its neighbours adjacent),
* the link pairs the robot's SRDF disables (``<disable_collisions>``, :mod:`kinematics.urdf.srdf`).

Meshes. Every mesh path resolves inside its package (:meth:`Robot.mesh_path`, the same rules as
the viewer's), and is loaded once per robot: the :class:`CollisionModel` is built on the first query
and kept in the robot's shared cache (:meth:`Robot.cache`); each thread gets its own
``pinocchio.GeometryData`` (:meth:`Robot.thread_cache`). A collision mesh that cannot be found or
read falls back, with a warning, to the link's visual geometry; a link left with nothing usable is
left out of the checks, with a warning too.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Callable, Hashable
from itertools import combinations
from pathlib import Path
from typing import Any, Protocol, TypeVar

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from pinocchio import computeCollisions, computeDistance

from ..errors import CollisionWarning, KinematicsError, URDFError
from ..spatial import quat_to_axis_angle
from ..urdf import SRDF, parse_urdf, read_srdf
from ..validation import check_array
from .coordinates import Coordinates
from .source import Source

CACHE_KEY = "collision"
"""Key of the :class:`CollisionModel` in the robot's shared cache and of its GeometryData in each thread's."""
SRDF_FOLDERS = (".", "../srdf")
"""Where the SRDF of ``DIR/NAME.urdf`` is looked for: ``DIR/NAME.srdf``, then ``DIR/../srdf/NAME.srdf``."""

LinkPair = tuple[str, str, float]
"""``(link_a, link_b, distance)``: two colliding links and their signed distance [m] (≤ 0: minus the depth
by which their shapes overlap)."""


_T = TypeVar("_T")


class Robot(Protocol):
    """What this module uses of a :class:`~kinematics.robot.Robot` (whose module imports this one)."""

    model: pin.Model
    coordinates: Coordinates
    srdf: SRDF | None
    source: Source
    _same_q: bool

    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def data(self) -> pin.Data: ...
    def mesh_path(self, filename: str) -> Path: ...
    def neutral(self) -> NDArray[np.float64]: ...
    def check_q(self, q: ArrayLike, name: str = ...) -> NDArray[np.float64]: ...
    def cache(self, key: Hashable, build: Callable[..., _T], *args: Any) -> _T: ...
    def thread_cache(self, key: Hashable, build: Callable[..., _T], *args: Any) -> _T: ...


class CollisionModel:
    """What every collision query of one robot shares, read-only: the geometry and the checked pairs.

    ``geometry``: the ``pinocchio.GeometryModel`` holding the checked ``collisionPairs``;
    ``links``: the URDF link of each geometry object; ``pair_links``: the (link_a, link_b) of each
    checked pair, in the order of the tree. Built once per robot (:meth:`Robot.cache`).
    """

    def __init__(self, robot: Robot) -> None:
        model, loader = robot.model, coal.CachedMeshLoader()  # each mesh file is read once
        text = collision_urdf(robot, loader)
        try:
            self.geometry = pin.buildGeomFromUrdfString(model, text, pin.COLLISION, mesh_loader=loader)
        except Exception as error:  # Pinocchio and coal raise assorted types
            raise URDFError(f"robot {robot.name!r}: Pinocchio could not build its collision geometry: {error}"
                            ) from None
        objects = self.geometry.geometryObjects
        self.links = [model.frames[g.parentFrame].name for g in objects]
        joints = [g.parentJoint for g in objects]
        carrier = _geometric_parents(model, set(joints))
        disabled = robot.srdf.disabled if robot.srdf is not None else frozenset()
        self.pair_links: list[tuple[str, str]] = []
        for i, j in combinations(range(len(objects)), 2):
            a, b = joints[i], joints[j]
            link_a, link_b = self.links[i], self.links[j]
            if a == b or carrier[a] == b or carrier[b] == a:
                continue
            if (min(link_a, link_b), max(link_a, link_b)) in disabled:
                continue
            self.geometry.addCollisionPair(pin.CollisionPair(i, j))
            self.pair_links.append((link_a, link_b))
        self.checked = bool(self.pair_links)

    def create_data(self) -> pin.GeometryData:
        """A fresh ``pinocchio.GeometryData`` for one thread, its requests without warm starts: GJK started from
        the last call's answer would make each answer depend on the calls before it."""
        data = pin.GeometryData(self.geometry)
        with warnings.catch_warnings():  # coal 3 deprecates the flag (for gjk_initial_guess, which it overrides)
            warnings.simplefilter("ignore", DeprecationWarning)
            for request in [*data.collisionRequests, *data.distanceRequests]:
                request.gjk_initial_guess = coal.GJKInitialGuess.DefaultGuess
                if hasattr(request, "enable_cached_gjk_guess"):
                    request.enable_cached_gjk_guess = False
        return data


def collision_model(robot: Robot) -> CollisionModel:
    """The robot's :class:`CollisionModel`, built on first use and cached."""
    return robot.cache(CACHE_KEY, CollisionModel, robot)


def in_collision(robot: Robot, q: ArrayLike) -> bool:
    """Whether configuration ``q`` (dof,) puts two checked shapes of the robot into contact."""
    q = robot.check_q(q)
    model = robot.cache(CACHE_KEY, CollisionModel, robot)
    if not model.checked:
        return False
    data = robot.thread_cache(CACHE_KEY, model.create_data)
    q_pin = q if robot._same_q else robot.coordinates.to_pinocchio(q)
    return computeCollisions(robot.model, robot.data, model.geometry, data, q_pin, True)


def in_collision_batch(robot: Robot, Q: ArrayLike) -> NDArray[np.bool_]:
    """:func:`in_collision` of every row of ``Q`` (N, dof): (N,) bool."""
    Q = check_array(Q, "Q", (None, robot.dof), batch=False)
    model = robot.cache(CACHE_KEY, CollisionModel, robot)
    out = np.zeros(len(Q), dtype=bool)
    if not model.checked or not len(Q):
        return out
    data, pin_data = robot.thread_cache(CACHE_KEY, model.create_data), robot.data
    Q_pin = Q if robot._same_q else robot.coordinates.to_pinocchio(Q)
    geometry, pin_model = model.geometry, robot.model
    for k, q in enumerate(Q_pin):
        if computeCollisions(pin_model, pin_data, geometry, data, q, True):
            out[k] = True
    return out


def collision_pairs(robot: Robot, q: ArrayLike) -> list[LinkPair]:
    """The colliding link pairs at ``q``: ``(link_a, link_b, distance)``, link_a before link_b in the tree.

    ``distance`` [m] ≤ 0, the deepest over the two links' shapes, is minus their penetration depth: the
    signed distance of ``computeDistance`` for primitives (coal's EPA: exact for the DH capsules while
    their axes do not cross), and for meshes, whose distance is 0 once they overlap, the depth of the
    contact ``computeCollisions`` reports (an estimate from the overlapping triangles; 0 when they only
    touch). Adjacent links, shapes on one body and SRDF-disabled pairs are never checked (module docstring).
    """
    q = robot.check_q(q)
    model = robot.cache(CACHE_KEY, CollisionModel, robot)
    if not model.checked:
        return []
    data = robot.thread_cache(CACHE_KEY, model.create_data)
    q_pin = q if robot._same_q else robot.coordinates.to_pinocchio(q)
    computeCollisions(robot.model, robot.data, model.geometry, data, q_pin, False)  # also places the shapes
    found: dict[tuple[str, str], float] = {}
    for k, (key, result) in enumerate(zip(model.pair_links, data.collisionResults, strict=True)):
        if result.isCollision():
            distance = computeDistance(model.geometry, data, k).min_distance  # signed (EPA) for primitives
            if distance >= 0.0:  # meshes overlap at distance 0: their contact's penetration depth instead
                distance = min((result.getContact(c).penetration_depth for c in range(result.numContacts())),
                               default=0.0)
            found[key] = min(found.get(key, 0.0), distance, 0.0)
    return [(a, b, d) for (a, b), d in found.items()]


# -- the collision URDF: meshes resolved inside their packages, fallbacks for missing ones ----------
def _urdf_text(robot: Robot) -> str:
    """The URDF the robot was made from (also for a reduced robot: Pinocchio places the geometry on the
    links of the model it is given); an MJCF robot has none."""
    if robot.source.kind != "urdf":
        raise KinematicsError(f"robot {robot.name!r} was loaded from {robot.source.kind.upper()}: self-collision "
                              "checks need a URDF-based robot (URDF, xacro, DH or mobile descriptions)")
    return robot.source.text


def collision_urdf(robot: Robot, loader: coal.MeshLoader | None = None) -> str:
    """The robot's URDF with every collision mesh as an absolute path that resolved inside its package and
    loads (with ``loader``, which keeps it); a collision mesh that does not is replaced by the link's usable
    visual geometry (warning)."""
    root = parse_urdf(_urdf_text(robot))
    loader = coal.CachedMeshLoader() if loader is None else loader
    for link in root.findall("link"):
        replaced = False
        for element in link.findall("collision"):
            mesh = element.find("geometry/mesh")
            if mesh is None:
                continue  # a box, cylinder or sphere needs no file
            problem = _use_mesh(robot, mesh, loader)
            if problem is None:
                continue
            link.remove(element)
            if replaced:
                continue
            replaced = True
            fallback = _visual_collisions(robot, link, loader)
            for shape in fallback:
                link.append(shape)
            outcome = ("uses its visual geometry instead" if fallback else
                       "has no usable visual geometry either and is left out of collision checks")
            warnings.warn(f"robot {robot.name!r}, link {link.get('name')!r}: {problem}; the link {outcome}",
                          CollisionWarning, stacklevel=4)
    return ET.tostring(root, encoding="unicode")


def _use_mesh(robot: Robot, mesh: ET.Element, loader: coal.MeshLoader) -> str | None:
    """Point ``mesh`` at its resolved file if it loads; else what is wrong with it (and ``mesh`` unchanged)."""
    filename = mesh.get("filename", "")
    try:
        path = robot.mesh_path(filename)
    except URDFError as error:
        return str(error)
    scale = np.array([float(v) for v in mesh.get("scale", "1 1 1").split()])
    try:
        loader.load(str(path), scale)
    except Exception as error:  # coal's assimp loader raises ValueError or RuntimeError
        first = next((line for line in str(error).splitlines() if line.startswith("message:")), str(error))
        return f"mesh {filename!r:.80} cannot be read ({first.removeprefix('message:').strip():.120})"
    mesh.set("filename", str(path))
    return None


def _visual_collisions(robot: Robot, link: ET.Element, loader: coal.MeshLoader) -> list[ET.Element]:
    """The link's visuals as ``<collision>`` elements: primitives as they are, meshes that resolve and load."""
    out = []
    for visual in link.findall("visual"):
        geometry = visual.find("geometry")
        if geometry is None or len(geometry) == 0:
            continue
        mesh = geometry.find("mesh")
        if mesh is not None and _use_mesh(robot, mesh, loader) is not None:
            continue
        collision = ET.Element("collision")
        collision.extend(child for child in visual if child.tag in ("origin", "geometry"))
        out.append(collision)
    return out


def _geometric_parents(model: pin.Model, carriers: set[int]) -> list[int]:
    """For each joint, the nearest joint above it whose body carries collision geometry (0, the world, at the
    root): the body it counts as adjacent to."""
    parents = list(model.parents)
    out = [0] * model.njoints
    for j in range(1, model.njoints):
        p = parents[j]
        out[j] = p if p in carriers or p == 0 else out[p]
    return out


# -- the SRDF: found beside the URDF, and its named group states ---------------------------------------
def find_srdf(urdf_path: Path | None) -> Path | None:
    """The SRDF beside URDF file ``urdf_path`` (:data:`SRDF_FOLDERS`), or None."""
    if urdf_path is None:
        return None
    for folder in SRDF_FOLDERS:
        candidate = urdf_path.parent / folder / f"{urdf_path.stem}.srdf"
        try:
            if candidate.is_file():
                return candidate
        except OSError:
            continue
    return None


def srdf_for(srdf: object, urdf_path: Path | None) -> SRDF | None:
    """The parsed SRDF of ``srdf`` (a path, SRDF text or bytes; an :class:`SRDF`; None: the file beside the
    URDF, if any; False: none). A given SRDF that cannot be read is an error; a found one, a warning."""
    if srdf is False:
        return None
    if isinstance(srdf, SRDF):
        return srdf
    if srdf is not None:
        if not isinstance(srdf, (str, bytes, Path)):
            raise URDFError(f"srdf must be a path, SRDF text, None or False; got {type(srdf).__name__}")
        return read_srdf(srdf)
    found = find_srdf(urdf_path)
    if found is None:
        return None
    try:
        return read_srdf(found)
    except URDFError as error:
        warnings.warn(f"the SRDF beside the URDF, {str(found)!r}, is ignored: {error}", CollisionWarning, stacklevel=4)
        return None


def named_q(robot: Robot, name: str) -> NDArray[np.float64]:
    """The configuration of the SRDF group state ``name`` (dof,): its joints as the SRDF gives them, joints
    that mimic one of them (URDF ``<mimic>``) following it, every other joint at ``robot.neutral()``.

    Joints of the state that the robot does not have are ignored. A floating joint's SRDF value
    ``x y z qx qy qz qw`` becomes the position and rotation vector of the user coordinates.
    """
    srdf = robot.srdf
    states = {} if srdf is None else srdf.states
    if not isinstance(name, str) or name not in states:
        choices = (f"one of the SRDF's group states {', '.join(sorted(states))}" if states else
                   "a group state of the robot's SRDF, but the robot has " +
                   ("no SRDF: pass srdf= to load or Robot.from_urdf" if srdf is None else "an SRDF without any"))
        raise KinematicsError(f"name must be {choices}; got {name!r:.80}")
    values = dict(states[name])
    for follower, (source, multiplier, offset) in _mimics(robot).items():
        if follower not in values and source in values and len(values[source]) == 1:
            values[follower] = (multiplier * values[source][0] + offset,)
    q = robot.neutral()
    for joint in robot.coordinates.joints:
        given = values.get(joint.name)
        if given is None:
            continue
        expected = {"planar": 3, "free": 7}.get(joint.kind, 1)
        if len(given) != expected:
            raise URDFError(f"SRDF group state {name!r} gives {joint.kind} joint {joint.name!r} {len(given)} values; "
                            f"it takes {expected}")
        u = joint.idx_user
        if joint.kind == "free":
            x, y, z, qx, qy, qz, qw = given
            norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
            if not norm > 0.0:
                raise URDFError(f"SRDF group state {name!r}: joint {joint.name!r} has a zero quaternion")
            axis, angle = quat_to_axis_angle(np.array([qw, qx, qy, qz]) / norm)
            q[u:u + 6] = [x, y, z, *(np.asarray(axis) * angle)]
        else:
            q[u:u + expected] = given
    return q


def _mimics(robot: Robot) -> dict[str, tuple[str, float, float]]:
    """joint → (the joint it mimics, multiplier, offset), from the robot's URDF."""
    out = {}
    if robot.source.kind != "urdf":
        return {}
    for joint in parse_urdf(robot.source.text).findall("joint"):
        mimic = joint.find("mimic")
        if mimic is not None:
            out[joint.attrib["name"]] = (mimic.attrib["joint"], float(mimic.get("multiplier", 1.0)),
                                         float(mimic.get("offset", 0.0)))
    return out
