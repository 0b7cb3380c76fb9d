"""URDF as untrusted input: read, parse with a hardened XML parser, validate.

Pinocchio's parser (urdfdom) prints errors to stderr and accepts some broken files; here
every problem becomes a :class:`~kinematics.errors.URDFError` before Pinocchio sees the text
(:func:`kinematics.robot.model.build_model` then builds the model): DOCTYPE/ENTITY declarations
(so no entity expansion and no external entity is ever read), unexpanded xacro and XInclude
elements, malformed XML, documents beyond the size limits below, missing/duplicate links and
joints, unknown joint types, several roots, cycles, zero axes, non-finite or absurdly large
numbers and inverted limits.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import cast

from ..errors import URDFError
from ..files import read_bounded
from .depth import stack_bytes, tree_depth_limit

MAX_URDF_BYTES = 16 * 2**20
"""Largest URDF accepted [bytes]; the biggest robot in example-robot-data (tiago_dual) has 0.2 MiB."""
MAX_ELEMENTS = 100_000
"""Most XML elements accepted (tiago_dual has 3,851); counted while parsing, so memory stays bounded."""
MAX_DEPTH = 64
"""Deepest element nesting accepted (URDF needs 5, robot/link/visual/geometry/mesh; gazebo tags a few more)."""
MAX_ATTRIBUTES = 64
"""Most attributes on one element (URDF uses at most 12); urdfdom's XML parser is quadratic in them."""
MAX_LINKS = 10_000
"""Most links (and so joints) accepted; Pinocchio's frame lookup is quadratic in their number. How deep the
tree may be is :func:`kinematics.urdf.depth.tree_depth_limit` (Pinocchio's parser recurses per joint)."""
MAX_DOF = 128
"""Most degrees of freedom accepted: Pinocchio's Data holds tensors of nv³ numbers (128 DOF ≈ 130 MB)."""
MAX_MAGNITUDE = 1e9
"""Largest |value| of a length [m] or angle [rad] of the tree (origins, axes, geometry); keeps FK finite."""

RESERVED_NAME = "universe"
"""Pinocchio's name for its root frame; a link or joint of that name corrupts the frame tree."""
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
JOINT_DOF = {"revolute": 1, "continuous": 1, "prismatic": 1, "fixed": 0, "floating": 6, "planar": 3}
# element -> {numeric attribute: number of values}; "bounded" attributes must also stay within MAX_MAGNITUDE
_NUMBERS = {
    "origin": {"xyz": 3, "rpy": 3},
    "axis": {"xyz": 3},
    "limit": {"lower": 1, "upper": 1, "effort": 1, "velocity": 1},
    "mass": {"value": 1},
    "inertia": dict.fromkeys(("ixx", "ixy", "ixz", "iyy", "iyz", "izz"), 1),
    "box": {"size": 3},
    "cylinder": {"radius": 1, "length": 1},
    "capsule": {"radius": 1, "length": 1},
    "sphere": {"radius": 1},
    "mesh": {"scale": 3},
    "color": {"rgba": 4},
    "dynamics": {"damping": 1, "friction": 1},
    "mimic": {"multiplier": 1, "offset": 1},
    "calibration": {"rising": 1, "falling": 1},
    "safety_controller": {"soft_lower_limit": 1, "soft_upper_limit": 1, "k_position": 1, "k_velocity": 1},
}
_BOUNDED = {"origin", "axis", "box", "cylinder", "capsule", "sphere", "mesh"}
_DECLARATION = re.compile(rb"<!\s*(DOCTYPE|ENTITY)", re.IGNORECASE)
_INCLUDE_NAMESPACES = {"http://www.w3.org/2001/XInclude": "an XInclude"}
_CHUNK = 1 << 16


def read_urdf(source: str | os.PathLike[str] | bytes) -> tuple[str, Path | None]:
    """URDF text and its file path, from a path, from XML text or from UTF-8 bytes.

    Parameters
    ----------
    source : str, os.PathLike or bytes
        A URDF file path, URDF XML text (starting with ``<``), or UTF-8 bytes of it.

    Returns
    -------
    text : str
        The URDF text (a byte-order mark removed), not yet validated.
    path : pathlib.Path or None
        The file it was read from; None for text.

    Raises
    ------
    URDFError
        If the file is missing, not a regular file, larger than ``MAX_URDF_BYTES`` or not UTF-8, or
        ``source`` is of another type.
    """
    if isinstance(source, bytes):
        source = _decoded(_checked_size(source, "URDF bytes"), "URDF bytes")
    if isinstance(source, str) and source.lstrip("\ufeff \t\r\n").startswith("<"):
        _checked_size(_encoded(source), "URDF text")
        return source.lstrip("\ufeff"), None
    if not isinstance(source, (str, os.PathLike)):
        raise URDFError(f"source must be a URDF path or URDF XML text; got {type(source).__name__}")
    path, shown = Path(source), _short(str(source))
    data = read_bounded(path, MAX_URDF_BYTES, f"URDF file {shown}", URDFError)  # regular files only, never blocking
    return _decoded(data, f"URDF file {shown}").lstrip("\ufeff"), path


def _checked_size(data: bytes, what: str) -> bytes:
    if len(data) > MAX_URDF_BYTES:
        raise URDFError(f"{what} is {len(data)} bytes; at most {MAX_URDF_BYTES} are accepted")
    return data


def _decoded(data: bytes, what: str) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise URDFError(f"{what} is not UTF-8 text: {error}") from None


def _encoded(text: str) -> bytes:
    try:
        return text.encode("utf-8")
    except UnicodeEncodeError as error:
        raise URDFError(f"URDF text is not valid Unicode (it cannot be written as UTF-8): {error}") from None


def _short(name: object, limit: int = 80) -> str:
    """``repr(name)``, cut to ``limit`` characters so that hostile names keep messages short."""
    text = repr(name)
    return text if len(text) <= limit else text[: limit - 4] + "...'"


def parse_urdf(text: str) -> ET.Element:
    """Parse and validate URDF text as untrusted input; the validated ``<robot>`` element.

    Parameters
    ----------
    text : str
        URDF XML text.

    Returns
    -------
    xml.etree.ElementTree.Element
        The ``<robot>`` root element.

    Raises
    ------
    URDFError
        Naming the first problem (see the module docstring): declarations, unexpanded xacro, malformed or
        oversized XML, missing or duplicate links and joints, unknown joint types, several roots, cycles,
        zero axes, non-finite numbers, inverted limits.
    """
    data = _checked_size(_encoded(text), "URDF text")
    if _DECLARATION.search(data):
        raise URDFError("URDF must not contain DOCTYPE or ENTITY declarations (they can expand or read files)")
    root = _parse_xml(data)
    if root.tag != "robot":
        raise URDFError(f"URDF root element must be <robot>; got <{_short(root.tag)[1:-1]}>")
    _check_numbers(root)
    links = _unique_names(root.findall("link"), "link")
    if not links:
        raise URDFError("URDF must contain at least one <link>")
    if len(links) > MAX_LINKS:
        raise URDFError(f"URDF has {len(links)} links; at most {MAX_LINKS} are accepted")
    joints = root.findall("joint")
    link_set, joint_set = set(links), set(_unique_names(joints, "joint"))
    parent_of: dict[str, tuple[str, str]] = {}
    for joint in joints:
        _check_joint(joint, link_set, joint_set, parent_of)
    dof = sum(JOINT_DOF[joint.attrib["type"]] for joint in joints)  # _check_joint has checked every type
    if dof > MAX_DOF:
        raise URDFError(f"URDF has {dof} degrees of freedom; at most {MAX_DOF} are accepted")
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        raise URDFError(
            f"URDF links must form one tree with a single root; got {len(roots)} roots"
            + (f": {', '.join(_short(r) for r in sorted(roots)[:10])}" if roots else " (the joints form a cycle)")
        )
    _check_acyclic(links, parent_of, roots[0])
    return root


def parse_xml(data: bytes, what: str = "URDF") -> ET.Element:
    """Parse XML with the limits of this module; the root element.

    No DOCTYPE or ENTITY declaration, no XInclude or xacro element; bounded size, element count, depth and
    attributes per element.

    Parameters
    ----------
    data : bytes
        The XML document.
    what : str, default "URDF"
        The format's name in messages.

    Returns
    -------
    xml.etree.ElementTree.Element
        The root element.

    Raises
    ------
    URDFError
        For any of the problems above, or malformed XML.
    """
    if len(data) > MAX_URDF_BYTES:
        raise URDFError(f"{what} text is {len(data)} bytes; at most {MAX_URDF_BYTES} are accepted")
    if _DECLARATION.search(data):
        raise URDFError(f"{what} must not contain DOCTYPE or ENTITY declarations (they can expand or read files)")
    return _parse_xml(data, what)


def _parse_xml(data: bytes, what: str = "URDF") -> ET.Element:
    """Parse ``data`` incrementally, stopping at the first element beyond the limits on count, depth and attributes.

    Namespace prefixes that the document uses without declaring them (``<sensor:camera>`` in old Gazebo
    tags, ``<xacro:include>`` in a file that forgot ``xmlns:xacro``) are declared on the root for the parse,
    each as ``urn:kinematics:undeclared:PREFIX``: urdfdom, which knows no namespaces, reads such files, and
    so must this check (an undeclared ``xacro:`` element is still refused as unexpanded xacro).
    """
    try:
        return _parse_events(data, what)
    except URDFError as error:
        if "unbound prefix" not in str(error):
            raise
        declared = _declare_prefixes(data)
        if declared is None:
            raise
        return _parse_events(declared, what)


_PREFIXED = re.compile(rb"(?:</?|\s)([A-Za-z_][A-Za-z0-9_.\-]*):[A-Za-z_]")
_PROLOG = re.compile(rb"(?:\s+|<\?.*?\?>|<!--.*?-->)*", re.DOTALL)
_ROOT_NAME = re.compile(rb"<[A-Za-z_][A-Za-z0-9_.:\-]*")


def _declare_prefixes(data: bytes) -> bytes | None:
    """``data`` with ``xmlns:P="urn:kinematics:undeclared:P"`` on its root element for every prefix P used in it
    (a later declaration in the document still wins where it applies); None if no root start tag is found."""
    prefixes = sorted({p for p in _PREFIXED.findall(data) if p.lower() not in (b"xml", b"xmlns")})
    prolog = _PROLOG.match(data)  # it matches the empty prolog too
    root = _ROOT_NAME.match(data, prolog.end()) if prolog else None
    if root is None or not prefixes:
        return None
    declarations = b"".join(b' xmlns:%s="urn:kinematics:undeclared:%s"' % (p, p) for p in prefixes[:MAX_ATTRIBUTES])
    return data[: root.end()] + declarations + data[root.end():]


def _parse_events(data: bytes, what: str = "URDF") -> ET.Element:
    """Parse ``data`` incrementally, stopping at the first element beyond the limits on count, depth and attributes."""
    parser: ET.XMLPullParser[ET.Element] = ET.XMLPullParser(events=("start", "end"))
    root, depth, count = None, 0, 0
    try:
        for start in range(0, len(data) + _CHUNK, _CHUNK):
            if start < len(data):
                parser.feed(data[start : start + _CHUNK])
            else:
                parser.close()  # raises on a truncated document
            # "start" and "end" events (the only ones asked for) carry the element
            for event, element in cast("Iterator[tuple[str, ET.Element]]", parser.read_events()):
                if event == "end":
                    depth -= 1
                    continue
                root = element if root is None else root
                depth, count = depth + 1, count + 1
                _check_element(element, depth, count, what)
    except ET.ParseError as error:
        raise URDFError(f"{what} is not well-formed XML: {error}") from None
    assert root is not None, "close() raises on a document without elements"
    return root


def _check_element(element: ET.Element, depth: int, count: int, what: str = "URDF") -> None:
    if count > MAX_ELEMENTS:
        raise URDFError(f"{what} has more than {MAX_ELEMENTS} XML elements")
    if depth > MAX_DEPTH:
        raise URDFError(f"{what} elements nest more than {MAX_DEPTH} deep")
    if len(element.attrib) > MAX_ATTRIBUTES:
        raise URDFError(
            f"{what} element <{_short(element.tag)[1:-1]}> has {len(element.attrib)} attributes; "
            f"at most {MAX_ATTRIBUTES} are accepted"
        )
    namespace = element.tag[1:].partition("}")[0] if element.tag.startswith("{") else ""
    if namespace in _INCLUDE_NAMESPACES or "xacro" in namespace:
        kind = _INCLUDE_NAMESPACES.get(namespace, "a xacro")
        raise URDFError(
            f"{what} contains {kind} element <{_short(element.tag.partition('}')[2])[1:-1]}>, which is not expanded "
            "here (nothing is ever included or read); expand the file first, e.g. with `xacro`"
        )


def _unique_names(elements: Iterable[ET.Element], kind: str) -> list[str]:
    names: list[str] = []
    seen: set[str] = set()
    for element in elements:
        name = element.get("name")
        if not name:
            raise URDFError(f"every <{kind}> must have a non-empty name attribute")
        if name in seen:
            raise URDFError(f"URDF has two {kind}s named {_short(name)}")
        if name == RESERVED_NAME:
            raise URDFError(
                f"URDF {kind} name {name!r} is reserved (Pinocchio names its root frame so); rename the {kind}"
            )
        names.append(name)
        seen.add(name)
    return names


def _check_numbers(root: ET.Element) -> None:
    for element in root.iter():
        expected = _NUMBERS.get(element.tag)
        if expected is None:
            continue
        for attribute, count in expected.items():
            text = element.get(attribute)
            if text is None:
                continue
            try:
                values = [float(v) for v in text.split()]
            except ValueError:
                values = None
            if values is None or len(values) != count:
                numbers = "a number" if count == 1 else f"{count} numbers"
                raise URDFError(f"<{element.tag}> attribute {attribute} must be {numbers}; got {_short(text)}")
            if not all(math.isfinite(v) for v in values):
                raise URDFError(f"<{element.tag}> attribute {attribute} must be finite; got {_short(text)}")
            if element.tag in _BOUNDED and max(map(abs, values)) > MAX_MAGNITUDE:
                raise URDFError(
                    f"<{element.tag}> attribute {attribute} must lie within ±{MAX_MAGNITUDE:g}; got {_short(text)}"
                )


def _check_joint(joint: ET.Element, links: set[str], joints: set[str], parent_of: dict[str, tuple[str, str]]) -> None:
    name, kind = joint.attrib["name"], joint.get("type")  # _unique_names has checked every joint's name
    if kind not in JOINT_TYPES:
        raise URDFError(f"joint {_short(name)} has type {_short(kind)}; valid types: {', '.join(JOINT_TYPES)}")
    ends: dict[str, str] = {}
    for end in ("parent", "child"):
        element = joint.find(end)
        link = None if element is None else element.get("link")
        if link is None:
            raise URDFError(f"joint {_short(name)} must name a {end} link")
        if link not in links:
            raise URDFError(f"joint {_short(name)} names {end} link {_short(link)}, which is not defined")
        ends[end] = link
    if ends["child"] in parent_of:
        first = parent_of[ends["child"]][1]
        raise URDFError(f"link {_short(ends['child'])} is the child of two joints ({_short(first)} and {_short(name)})")
    parent_of[ends["child"]] = (ends["parent"], name)
    axis = joint.find("axis")
    xyz = None if axis is None else axis.get("xyz")
    if xyz is not None and kind not in ("fixed", "floating"):
        x, y, z = (float(v) for v in xyz.split())
        if math.hypot(x, y, z) < 1e-12:
            raise URDFError(f"joint {_short(name)} axis must be a non-zero 3-vector; got {_short(xyz)}")
    limit = joint.find("limit")
    if kind in ("revolute", "prismatic") and limit is None:
        raise URDFError(f"joint {_short(name)} of type {kind} must have a <limit> element")
    if limit is not None:
        lower, upper = float(limit.get("lower", 0.0)), float(limit.get("upper", 0.0))
        if lower > upper:
            raise URDFError(f"joint {_short(name)} limit lower={lower} must not exceed upper={upper}")
    mimic = joint.find("mimic")
    if mimic is not None:
        target = mimic.get("joint")
        if target not in joints or target == name:
            raise URDFError(
                f"joint {_short(name)} mimics joint {_short(target)}, which must be another joint of the URDF"
            )


def _check_acyclic(links: list[str], parent_of: dict[str, tuple[str, str]], root: str) -> None:
    """Every link must hang from ``root`` (a link that does not lies on, or below, a cycle), and no path
    from the root may be deeper than :func:`~kinematics.urdf.depth.tree_depth_limit` joints."""
    children: dict[str, list[str]] = {}
    for child, (parent, _) in parent_of.items():
        children.setdefault(parent, []).append(child)
    depth, stack = {root: 0}, [root]
    while stack:
        parent = stack.pop()
        for child in children.get(parent, ()):
            depth[child] = depth[parent] + 1
            stack.append(child)
    if len(depth) < len(links):
        link, path = next(name for name in links if name not in depth), set()
        while link not in path:
            path.add(link)
            link = parent_of[link][0]
        raise URDFError(f"URDF joints form a cycle through link {_short(link)}")
    deepest = max(depth, key=depth.__getitem__)
    limit = tree_depth_limit()
    if depth[deepest] > limit:
        raise URDFError(
            f"URDF tree is {depth[deepest]} joints deep (from link {_short(root)} to {_short(deepest)}); at most "
            f"{limit} are accepted: Pinocchio's parser recurses once per joint, fixed ones included, and overflows "
            f"the stack on deep trees (this thread's is {stack_bytes() / 2**20:.3g} MiB; see kinematics.urdf.depth)"
        )
