"""MJCF (MuJoCo's XML format) as untrusted input: read, check, and prepare it for Pinocchio's MJCF parser.

The checks are those of URDF (:func:`kinematics.urdf.read.parse_xml`: no DOCTYPE/ENTITY, bounded size,
element count, depth and attributes) plus MJCF's own: finite, bounded numbers, non-zero joint axes,
ordered ranges, joint types Pinocchio represents in user coordinates (``hinge``, ``slide``, ``free``;
one joint per body), no ``<frame>``/``<replicate>``/``<attach>`` (which Pinocchio 4.1 silently drops).
``<include file>`` is expanded only when the model is read from a file, and only from the file's folder.

The prepared text differs from the file where Pinocchio 4.1 reads MJCF differently from MuJoCo:

* Pinocchio drops the pose of the first body under ``<worldbody>`` when it has no joint (MuJoCo
  Menagerie's UR5e starts with ``<body name="base" quat="1 0 0 1">``) and reads only the first body
  there: the children of ``<worldbody>`` are wrapped in one body named ``world`` (MuJoCo's own name
  for its world body, which no other body may take), at the identity.
* Pinocchio does not normalise an ``axisangle`` axis and ignores upper-case (extrinsic) ``eulerseq``
  letters: every orientation (``quat``, ``axisangle``, ``euler``, ``xyaxes``, ``zaxis``) of a body,
  site, geom, camera, light or inertial is rewritten as the unit ``quat`` MuJoCo computes from it.
* Pinocchio 4.1 offsets a free-floating body that gives both ``pos`` and ``quat``; in MuJoCo a free joint's
  coordinates are the body's pose in the world (its ``pos``/``quat`` only give the initial ``qpos0``), so
  they are left out of such a body.
* Pinocchio scales slide ranges by the degree factor and reads ranges of unlimited joints: the joint
  limits are taken from the file here (:attr:`MJCF.limits`, MuJoCo's rules for ``limited``,
  ``autolimits`` and default classes) and set on the model after it is built.

Unnamed bodies, joints and sites are named (``body_3``, ``joint_2``, ``site_1``), since frames are
found by name.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import URDFError
from ..files import read_bounded
from ..spatial.axis_angle import axis_angle_to_matrix
from ..spatial.quaternions import matrix_to_quat
from .read import MAX_DOF, MAX_LINKS, MAX_MAGNITUDE, MAX_URDF_BYTES, parse_xml

WORLD = "world"
"""The name of the body that holds everything under ``<worldbody>`` (MuJoCo's name for its world body)."""
MAX_INCLUDES = 100
"""Most files an MJCF model may include (MuJoCo Menagerie's scenes include one or two)."""
ORIENTATIONS = ("quat", "axisangle", "euler", "xyaxes", "zaxis")
_FRAMED = ("body", "site", "geom", "camera", "light", "inertial")
_SIZES = {"pos": 3, "quat": 4, "axisangle": 4, "euler": 3, "xyaxes": 6, "zaxis": 3, "axis": 3, "range": 2}
_UNSUPPORTED = ("frame", "replicate", "attach", "composite", "flexcomp")
JOINT_TYPES = ("hinge", "slide", "free")


@dataclass(frozen=True)
class MJCF:
    """An MJCF model checked and prepared for Pinocchio (see the module docstring).

    Parameters
    ----------
    name : str
        The model's name (``<mujoco model>``).
    text : str
        The prepared XML.
    limits : dict of str to tuple of float
        Joint name → ``(lower, upper)`` [rad or m] of every hinge and slide joint, ±inf where the joint is not
        limited.
    angle : {"degree", "radian"}
        The file's angle unit (``<compiler angle>``).
    """

    name: str
    text: str
    limits: dict[str, tuple[float, float]]
    angle: str


def read_mjcf(path: str | os.PathLike[str]) -> str:
    """The MJCF text of a file, its ``<include file>`` elements expanded.

    Parameters
    ----------
    path : str or os.PathLike
        The MJCF file; included files must lie within its folder.

    Returns
    -------
    str
        The XML text with the includes in place.

    Raises
    ------
    URDFError
        If a file is missing, unreadable or malformed, or an include leaves the folder or nests too deep.
    """
    path = Path(path)
    root = _read_file(path, path.parent.resolve(), 0, [0])
    return ET.tostring(root, encoding="unicode")


def is_mjcf(text: str) -> bool:
    """Test whether XML text has the root element ``<mujoco>`` (a quick look at its first tag).

    Parameters
    ----------
    text : str
        XML text (or its first bytes, decoded).

    Returns
    -------
    bool
        True for MJCF.
    """
    start = text.lstrip("\ufeff \t\r\n")
    while start.startswith(("<?", "<!--")):
        end = start.find("?>" if start.startswith("<?") else "-->")
        if end < 0:
            return False
        start = start[end + 2 + (start[1] == "!"):].lstrip()
    return start.startswith("<mujoco") and (len(start) == 7 or not (start[7].isalnum() or start[7] in "_-.:"))


def _read_file(path: Path, folder: Path, depth: int, count: list[int]) -> ET.Element:
    shown = repr(str(path))[:80]
    data = read_bounded(path, MAX_URDF_BYTES, f"MJCF file {shown}", URDFError)
    root = parse_xml(data, "MJCF")
    if root.tag != "mujoco":
        raise URDFError(f"MJCF root element must be <mujoco>; got <{root.tag[:40]}> in {shown}")
    for parent in list(root.iter()):
        for k, child in enumerate(list(parent)):
            if child.tag != "include":
                continue
            count[0] += 1
            if depth >= 8 or count[0] > MAX_INCLUDES:
                raise URDFError(f"MJCF includes nest more than 8 deep or exceed {MAX_INCLUDES} files")
            name = child.get("file", "")
            target = (path.parent / name).resolve()
            if not name or os.path.isabs(name) or not target.is_relative_to(folder):
                raise URDFError(f"MJCF <include file={name!r:.80}> must name a file inside {str(folder)!r}")
            included = _read_file(target, folder, depth + 1, count)
            parent.remove(child)
            for i, element in enumerate(list(included)):
                parent.insert(k + i, element)
    return root


def parse_mjcf(text: str) -> MJCF:
    """Check MJCF text and prepare it for Pinocchio's parser (see the module docstring).

    Parameters
    ----------
    text : str
        MJCF XML text, untrusted; includes must already be expanded (:func:`read_mjcf`).

    Returns
    -------
    MJCF
        The prepared model and its joint limits.

    Raises
    ------
    URDFError
        Naming the first problem: malformed or oversized XML, a DOCTYPE/ENTITY, an include, an unsupported
        element or joint type, a non-finite or out-of-range number, a zero axis, an inverted range.
    """
    try:
        data = text.encode("utf-8")
    except UnicodeEncodeError as error:
        raise URDFError(f"MJCF text is not valid Unicode: {error}") from None
    root = parse_xml(data, "MJCF")
    if root.tag != "mujoco":
        raise URDFError(f"MJCF root element must be <mujoco>; got <{root.tag[:40]}>")
    for element in root.iter():
        if element.tag == "include":
            raise URDFError("MJCF text contains <include>: includes are read only from a file (give its path)")
        if element.tag in _UNSUPPORTED:
            raise URDFError(f"MJCF element <{element.tag}> is not supported (Pinocchio's parser drops it); "
                            "write its bodies out")
        _check_numbers(element)
    compiler: dict[str, str] = {}
    for element in root.iter("compiler"):
        compiler.update(element.attrib)
    angle = compiler.get("angle", "degree")
    if angle not in ("degree", "radian"):
        raise URDFError(f"MJCF <compiler angle> must be degree or radian; got {angle!r:.40}")
    eulerseq = compiler.get("eulerseq", "xyz")
    if len(eulerseq) != 3 or any(c not in "xyzXYZ" for c in eulerseq):
        raise URDFError(f"MJCF <compiler eulerseq> must be 3 of x, y, z, X, Y, Z; got {eulerseq!r:.40}")
    autolimits = compiler.get("autolimits", "true") == "true"
    to_rad = math.pi / 180.0 if angle == "degree" else 1.0
    worldbody = root.find("worldbody")
    if worldbody is None:
        raise URDFError("MJCF must contain a <worldbody>")
    for element in root.iter():
        if element.tag in _FRAMED:
            _rewrite_orientation(element, to_rad, eulerseq)
    defaults = _defaults(root)
    limits: dict[str, tuple[float, float]] = {}
    counts = {"body": 0, "joint": 0, "site": 0, "dof": 0}
    names: set[str] = {WORLD}
    for body in worldbody.iter("body"):
        counts["body"] += 1
        if counts["body"] > MAX_LINKS:
            raise URDFError(f"MJCF has more than {MAX_LINKS} bodies")
        name = body.get("name")
        if name is None:
            name = f"body_{counts['body']}"
            body.set("name", name)
        if name in names:
            raise URDFError(f"MJCF body name {name!r:.80} is used twice (or is MuJoCo's world body)")
        names.add(name)
    classes = _classes(worldbody, defaults)
    for body in worldbody.iter("body"):
        joints = [child for child in body if child.tag in ("joint", "freejoint")]
        if len(joints) > 1:
            raise URDFError(f"MJCF body {body.get('name')!r:.80} has {len(joints)} joints; one joint per body is "
                            "supported (Pinocchio would merge them into one composite joint)")
        for joint in joints:
            counts["joint"] += 1
            if joint.get("name") is None:
                joint.set("name", f"joint_{counts['joint']}")
            dof = _joint(joint, defaults.get(classes[joint], {}).get("joint", {}), to_rad, autolimits, limits)
            if dof == 6:  # a free joint's coordinates are the body's pose in the world; pos and quat only give qpos0
                body.attrib.pop("pos", None)
                body.attrib.pop("quat", None)
            counts["dof"] += dof
        for site in body.iter("site"):
            counts["site"] += 1
            if site.get("name") is None:
                site.set("name", f"site_{counts['site']}")
    if counts["dof"] > MAX_DOF:
        raise URDFError(f"MJCF has {counts['dof']} degrees of freedom; at most {MAX_DOF} are accepted")
    wrapper = ET.Element("body", {"name": WORLD})
    wrapper.extend(list(worldbody))
    for child in list(worldbody):
        worldbody.remove(child)
    worldbody.append(wrapper)
    return MJCF(root.get("model", "mjcf_robot"), ET.tostring(root, encoding="unicode"), limits, angle)


def _check_numbers(element: ET.Element) -> None:
    for attribute, count in _SIZES.items():
        text = element.get(attribute)
        if text is None or element.tag in ("compiler", "option"):
            continue
        try:
            values = [float(v) for v in text.split()]
        except ValueError:
            values = []
        if len(values) != count:
            raise URDFError(f"MJCF <{element.tag}> attribute {attribute} must be {count} numbers; got {text!r:.80}")
        if not all(math.isfinite(v) and abs(v) <= MAX_MAGNITUDE for v in values):
            raise URDFError(
                f"MJCF <{element.tag}> attribute {attribute} must be finite, within ±{MAX_MAGNITUDE:g}; "
                f"got {text!r:.80}"
            )


def _numbers(element: ET.Element, attribute: str) -> list[float]:
    return [float(v) for v in element.attrib[attribute].split()]


def _rewrite_orientation(element: ET.Element, to_rad: float, eulerseq: str) -> None:
    """Replace the element's orientation, however given, by the unit quaternion MuJoCo computes from it."""
    given = [key for key in ORIENTATIONS if key in element.attrib]
    if not given:
        return
    if len(given) > 1:
        raise URDFError(f"MJCF <{element.tag}> gives its orientation twice ({', '.join(given)}); give one")
    key = given[0]
    values = _numbers(element, key)
    where = f"MJCF <{element.tag} name={element.get('name', '')!r:.40}> {key}"
    if key == "quat":
        w, x, y, z = values
        norm = math.sqrt(w * w + x * x + y * y + z * z)
        if norm < 1e-12:
            raise URDFError(f"{where} must be a non-zero quaternion; got {element.get(key)!r:.80}")
        quat = [w / norm, x / norm, y / norm, z / norm]
    else:
        quat = matrix_to_quat(_rotation(key, values, to_rad, eulerseq, where)).tolist()
    del element.attrib[key]
    element.set("quat", " ".join(repr(float(v)) for v in quat))


def _rotation(key: str, values: list[float], to_rad: float, eulerseq: str, where: str) -> NDArray[np.float64]:
    if key == "axisangle":
        axis = np.array(values[:3])
        if np.linalg.norm(axis) < 1e-12:
            raise URDFError(f"{where} must have a non-zero axis; got {values}")
        return axis_angle_to_matrix(axis, values[3] * to_rad)
    if key == "euler":
        R = np.eye(3)
        for letter, value in zip(eulerseq, values, strict=True):
            turn = axis_angle_to_matrix(np.eye(3)["xyz".index(letter.lower())], value * to_rad)
            R = R @ turn if letter.islower() else turn @ R  # lower case: moving axes; upper case: fixed axes
        return R
    if key == "xyaxes":
        x, y = np.array(values[:3]), np.array(values[3:])
        if np.linalg.norm(x) < 1e-12:
            raise URDFError(f"{where} must have a non-zero x axis; got {values}")
        x = x / np.linalg.norm(x)
        y = y - x * (x @ y)
        if np.linalg.norm(y) < 1e-12:
            raise URDFError(f"{where} must have a y axis not parallel to x; got {values}")
        y = y / np.linalg.norm(y)
        return np.column_stack([x, y, np.cross(x, y)])
    z = np.array(values)  # zaxis: the shortest turn that takes the z axis to this one
    norm = np.linalg.norm(z)
    if norm < 1e-12:
        raise URDFError(f"{where} must be a non-zero vector; got {values}")
    z = z / norm
    axis = np.cross([0.0, 0.0, 1.0], z)
    s = float(np.linalg.norm(axis))
    if s < 1e-14:
        return np.eye(3) if z[2] > 0 else axis_angle_to_matrix([1.0, 0.0, 0.0], math.pi)
    return axis_angle_to_matrix(axis / s, math.atan2(s, z[2]))


def _defaults(root: ET.Element) -> dict[str, dict[str, dict[str, str]]]:
    """Default class → element tag → attributes, each class holding what it inherits ("main" at the top)."""
    classes: dict[str, dict[str, dict[str, str]]] = {}

    def visit(default: ET.Element, inherited: dict[str, dict[str, str]], name: str) -> None:
        own = {tag: dict(attrib) for tag, attrib in inherited.items()}
        for child in default:
            if child.tag != "default":
                own[child.tag] = {**own.get(child.tag, {}), **child.attrib}
        classes[name] = own
        for child in default:
            if child.tag == "default":
                visit(child, own, child.get("class", "main"))

    for default in root.findall("default"):
        visit(default, classes.get("main", {}), default.get("class", "main"))
    return classes


def _classes(worldbody: ET.Element, defaults: dict[str, dict[str, dict[str, str]]]) -> dict[ET.Element, str]:
    """Each joint's default class: its own ``class``, else the nearest enclosing body's ``childclass``, else main."""
    out: dict[ET.Element, str] = {}

    def visit(element: ET.Element, childclass: str) -> None:
        for child in element:
            if child.tag in ("joint", "freejoint"):
                name = child.get("class", childclass)
                if name not in defaults and name != "main":
                    raise URDFError(f"MJCF joint {child.get('name')!r:.80} names default class {name!r:.80}, "
                                    "which is not defined")
                out[child] = name
            elif child.tag == "body":
                visit(child, child.get("childclass", childclass))

    visit(worldbody, "main")
    return out


def _joint(joint: ET.Element, default: dict[str, str], to_rad: float, autolimits: bool,
           limits: dict[str, tuple[float, float]]) -> int:
    """Check one joint and record its limits; the number of its degrees of freedom."""
    name = joint.attrib["name"]
    if joint.tag == "freejoint":
        return 6
    attrib = {**default, **joint.attrib}
    kind = attrib.get("type", "hinge")
    if kind not in JOINT_TYPES:
        raise URDFError(f"MJCF joint {name!r:.80} has type {kind!r:.40}; supported: {', '.join(JOINT_TYPES)} "
                        "(a ball joint has no one-number-per-degree-of-freedom coordinates)")
    if kind == "free":
        return 6
    for key in ("axis", "pos", "type"):  # written out, so that Pinocchio reads them without the classes
        if key in attrib:
            joint.set(key, attrib[key])
    axis = [float(v) for v in attrib.get("axis", "0 0 1").split()]
    if math.hypot(*axis) < 1e-12:
        raise URDFError(f"MJCF joint {name!r:.80} axis must be a non-zero 3-vector; got {attrib.get('axis')!r:.80}")
    if float(attrib.get("ref", "0")) != 0.0:
        raise URDFError(f"MJCF joint {name!r:.80} has ref={attrib['ref']!r:.40}; only ref 0 is supported")
    limited = attrib.get("limited", "auto")
    if limited not in ("true", "false", "auto"):
        raise URDFError(f"MJCF joint {name!r:.80} limited must be true, false or auto; got {limited!r:.40}")
    lower, upper = -math.inf, math.inf
    if limited == "true" or (limited == "auto" and autolimits and "range" in attrib):
        lo, hi = (float(v) for v in attrib.get("range", "0 0").split())
        if lo > hi:
            raise URDFError(f"MJCF joint {name!r:.80} range lower={lo} must not exceed upper={hi}")
        scale = to_rad if kind == "hinge" else 1.0
        lower, upper = lo * scale, hi * scale
    limits[name] = (lower, upper)
    return 1


def visual_mjcf(mjcf: MJCF, folder: Path | None) -> tuple[str, list[str]]:
    """The prepared text of an MJCF model for reading its geoms (the viewer), with resolved mesh paths.

    Mesh files found inside ``folder`` (the model file's folder, where ``meshdir``/``assetdir`` point) get
    absolute paths; meshes that are missing or lie outside it are left out, with every geom that shows them.

    Parameters
    ----------
    mjcf : MJCF
        The prepared model (:func:`parse_mjcf`).
    folder : pathlib.Path or None
        The model file's folder; None for text (every mesh is left out).

    Returns
    -------
    text : str
        The XML text for the viewer.
    left_out : list of str
        The mesh files left out.
    """
    root = parse_xml(mjcf.text.encode("utf-8"), "MJCF")
    compiler: dict[str, str] = {}
    for element in root.iter("compiler"):
        compiler.update(element.attrib)
        for key in ("meshdir", "assetdir", "texturedir"):
            element.attrib.pop(key, None)
    mesh_dir = compiler.get("meshdir", compiler.get("assetdir", ""))
    dropped_meshes, left_out = set(), []
    for asset in root.iter("asset"):
        for mesh in list(asset):
            if mesh.tag in ("texture", "hfield", "skin"):  # never needed for the shapes
                asset.remove(mesh)
                continue
            if mesh.tag != "mesh":
                continue
            name = mesh.get("name") or Path(mesh.get("file", "")).stem
            file = mesh.get("file", "")
            found = None
            if folder is not None and file and not os.path.isabs(file):
                target = (folder / mesh_dir / file).resolve()
                found = target if target.is_relative_to(folder.resolve()) and target.is_file() else None
            if found is None:
                asset.remove(mesh)
                dropped_meshes.add(name)
                left_out.append(file)
            else:
                mesh.set("file", str(found))
    for material in root.iter("material"):
        material.attrib.pop("texture", None)
    for parent in list(root.iter()):
        for child in list(parent):
            if child.tag == "geom" and child.get("mesh") in dropped_meshes:
                parent.remove(child)
    return ET.tostring(root, encoding="unicode"), left_out
