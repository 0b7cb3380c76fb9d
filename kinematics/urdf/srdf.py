"""SRDF as untrusted input: the collision pairs a robot never checks and its named group states.

The Semantic Robot Description Format (MoveIt's companion to URDF) names groups of joints,
configurations of them (``<group_state>``, e.g. the Panda's ``default``), and the link pairs
that need no collision check (``<disable_collisions link1= link2= reason=/>``: adjacent links,
pairs that never or always touch). Only those two are read here; every other element is ignored.

The text is parsed as the URDF is (:mod:`.read`): no DOCTYPE or ENTITY declaration (so no entity
is expanded and no external file is read), bounded size, element count, nesting and attributes,
every number finite. Every problem is a :class:`~kinematics.errors.URDFError` naming it.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

from ..errors import URDFError
from .read import _CHUNK, _DECLARATION, MAX_ATTRIBUTES, MAX_DEPTH, MAX_ELEMENTS, MAX_MAGNITUDE, _short

MAX_SRDF_BYTES = 4 * 2**20
"""Largest SRDF accepted [bytes]; the biggest in example-robot-data (talos) has 60 kB."""
MAX_STATE_VALUES = 7
"""Most values one joint takes in a group state: a floating joint's x y z qx qy qz qw."""


@dataclass(frozen=True)
class SRDF:
    """What the package reads of an SRDF: disabled collision pairs and named group states.

    Parameters
    ----------
    name : str
        The robot's name in the SRDF.
    disabled : frozenset of tuple of str, default frozenset()
        The link pairs never checked for collision, each a sorted ``(link_a, link_b)``.
    states : dict, default {}
        Group-state name → {joint name: its values}: one value [rad or m] for a revolute, continuous or
        prismatic joint, ``x y θ`` for a planar one, ``x y z qx qy qz qw`` for a floating one.
    groups : dict, default {}
        Group-state name → the groups that define it.
    """

    name: str
    disabled: frozenset[tuple[str, str]] = frozenset()
    states: dict[str, dict[str, tuple[float, ...]]] = field(default_factory=dict)
    groups: dict[str, tuple[str, ...]] = field(default_factory=dict)


def read_srdf(source: str | os.PathLike[str] | bytes) -> SRDF:
    """Read an SRDF from a file path, from SRDF XML text or from UTF-8 bytes.

    Parameters
    ----------
    source : str, os.PathLike or bytes
        A file path, XML text (starting with ``<``) or its UTF-8 bytes.

    Returns
    -------
    SRDF
        The disabled pairs and group states.

    Raises
    ------
    URDFError
        If the file is missing, unreadable or larger than ``MAX_SRDF_BYTES``, or the text is invalid
        (see :func:`parse_srdf`).
    """
    if isinstance(source, bytes):
        data = source
    elif isinstance(source, str) and source.lstrip("\ufeff \t\r\n").startswith("<"):
        data = source.encode("utf-8", errors="surrogatepass")
    elif isinstance(source, (str, os.PathLike)):
        path = Path(source)
        shown = _short(str(source))
        try:
            size = path.stat().st_size if path.is_file() else -1
            data = path.read_bytes() if 0 <= size <= MAX_SRDF_BYTES else b""
        except (OSError, ValueError) as error:  # a name too long, a NUL byte, no permission
            reason = getattr(error, "strerror", None) or error
            raise URDFError(f"srdf: cannot read SRDF file {shown}: {reason}") from None
        if size < 0:
            raise URDFError(f"srdf: SRDF file {shown} does not exist (or is not a file)")
        if size > MAX_SRDF_BYTES:
            raise URDFError(f"srdf: SRDF file {shown} is {size} bytes; at most {MAX_SRDF_BYTES} are accepted")
    else:
        raise URDFError(f"srdf must be an SRDF path or SRDF XML text; got {type(source).__name__}")
    return parse_srdf(data)


def parse_srdf(data: bytes | str) -> SRDF:
    """Parse SRDF text as untrusted input.

    Parameters
    ----------
    data : bytes or str
        The SRDF document (bytes are UTF-8).

    Returns
    -------
    SRDF
        The disabled pairs and group states.

    Raises
    ------
    URDFError
        Naming the first problem: a DOCTYPE/ENTITY, malformed or oversized XML, a missing name, a joint
        value that is not 1 to 7 finite numbers, or one joint given two values in a state.
    """
    if isinstance(data, str):
        data = data.encode("utf-8", errors="surrogatepass")
    if len(data) > MAX_SRDF_BYTES:
        raise URDFError(f"SRDF is {len(data)} bytes; at most {MAX_SRDF_BYTES} are accepted")
    if _DECLARATION.search(data):
        raise URDFError("SRDF must not contain DOCTYPE or ENTITY declarations (they can expand or read files)")
    root = _parse_xml(data)
    if root.tag != "robot":
        raise URDFError(f"SRDF root element must be <robot>; got <{_short(root.tag)[1:-1]}>")
    disabled: set[tuple[str, str]] = set()
    for kind in ("disable_collisions", "enable_collisions"):  # enable_collisions re-enables a pair
        for element in root.iter(kind):
            a, b = (_name(element, attribute) for attribute in ("link1", "link2"))
            pair = (a, b) if a <= b else (b, a)
            if kind == "disable_collisions":
                disabled.add(pair)
            else:
                disabled.discard(pair)
    states: dict[str, dict[str, tuple[float, ...]]] = {}
    groups: dict[str, tuple[str, ...]] = {}
    for element in root.iter("group_state"):
        name, group = _name(element, "name"), element.get("group", "")  # some SRDFs (z1, kinova) name no group
        values = states.setdefault(name, {})
        groups[name] = (*groups.get(name, ()), group)
        for joint in element.iter("joint"):
            joint_name, value = _name(joint, "name"), _values(joint)
            if values.get(joint_name, value) != value:
                raise URDFError(
                    f"SRDF group state {_short(name)} gives joint {_short(joint_name)} two values "
                    f"({values[joint_name]} and {value})"
                )
            values[joint_name] = value
    return SRDF(root.get("name", ""), frozenset(disabled), states, groups)


def _name(element: ET.Element, attribute: str) -> str:
    value = element.get(attribute)
    if not value:
        raise URDFError(f"SRDF <{element.tag}> must have a non-empty {attribute} attribute")
    return value


def _values(joint: ET.Element) -> tuple[float, ...]:
    text = joint.get("value")
    try:
        values = tuple(float(v) for v in (text or "").split())
    except ValueError:
        values = ()
    if not 1 <= len(values) <= MAX_STATE_VALUES:
        raise URDFError(
            f"SRDF group state joint {_short(joint.get('name'))} value must be 1 to {MAX_STATE_VALUES} numbers; "
            f"got {_short(text)}"
        )
    if not all(math.isfinite(v) and abs(v) <= MAX_MAGNITUDE for v in values):
        raise URDFError(
            f"SRDF group state joint {_short(joint.get('name'))} value must be finite, within ±{MAX_MAGNITUDE:g}; "
            f"got {_short(text)}"
        )
    return values


def _parse_xml(data: bytes) -> ET.Element:
    """Parse ``data`` incrementally, stopping at the first element beyond the limits (as the URDF reader does)."""
    parser: ET.XMLPullParser[ET.Element] = ET.XMLPullParser(events=("start", "end"))
    root, depth, count = None, 0, 0
    try:
        for start in range(0, len(data) + _CHUNK, _CHUNK):
            if start < len(data):
                parser.feed(data[start : start + _CHUNK])
            else:
                parser.close()
            for event, element in cast("Iterator[tuple[str, ET.Element]]", parser.read_events()):
                if event == "end":
                    depth -= 1
                    continue
                root = element if root is None else root
                depth, count = depth + 1, count + 1
                if count > MAX_ELEMENTS:
                    raise URDFError(f"SRDF has more than {MAX_ELEMENTS} XML elements")
                if depth > MAX_DEPTH:
                    raise URDFError(f"SRDF elements nest more than {MAX_DEPTH} deep")
                if len(element.attrib) > MAX_ATTRIBUTES:
                    raise URDFError(f"SRDF element <{_short(element.tag)[1:-1]}> has more than {MAX_ATTRIBUTES} "
                                    "attributes")
    except ET.ParseError as error:
        raise URDFError(f"SRDF is not well-formed XML: {error}") from None
    assert root is not None, "close() raises on a document without elements"
    return root
