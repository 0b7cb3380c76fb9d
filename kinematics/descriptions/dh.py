"""DH-table descriptions (``kind = "dh"``): TOML rows → :class:`~kinematics.dh.DHTable`.

The format is documented in ``robots/README.md``: lengths in metres; angles (alpha, theta, the
offset and limits of revolute links, base/tool rpy) in the file's ``angle_unit``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..dh import DHLink, DHTable
from ..errors import KinematicsError
from .fields import ToRadians, angle_unit, check_keys, describe, number, pose, string

TOP_REQUIRED = ("kind", "name", "convention", "links")
TOP_OPTIONAL = ("description", "angle_unit", "base", "tool")
LINK_REQUIRED = ("a", "alpha", "d", "theta")
LINK_OPTIONAL = ("joint", "offset", "lower", "upper", "name")


def table_from_description(data: dict[str, Any]) -> DHTable:
    """The DH table of a parsed ``kind = "dh"`` description.

    Parameters
    ----------
    data : dict
        The description as TOML parses it; lengths in metres, angles in its ``angle_unit``.

    Returns
    -------
    DHTable
        The table, angles in radians.

    Raises
    ------
    KinematicsError
        If a key is unknown or missing or a value is invalid, naming the key (``links[2].alpha``).
    """
    check_keys(data, TOP_REQUIRED, TOP_OPTIONAL, "the top level")
    string(data.get("description", ""), "description")
    to_rad = angle_unit(data)
    rows = data["links"]
    if not isinstance(rows, list) or not all(isinstance(row, dict) for row in rows):
        raise KinematicsError(f"links must be an array of tables ([[links]] sections); got {describe(rows)}")
    links = [_link(row, f"links[{i}]", to_rad) for i, row in enumerate(rows)]
    return DHTable(
        links,
        convention=string(data["convention"], "convention"),
        name=string(data["name"], "name"),
        base=pose(data.get("base"), "base", to_rad),
        tool=pose(data.get("tool"), "tool", to_rad),
    )


def _link(row: dict[str, Any], where: str, to_rad: ToRadians) -> DHLink:
    check_keys(row, LINK_REQUIRED, LINK_OPTIONAL, where)
    values = {key: number(row[key], f"{where}.{key}") for key in ("a", "d")}
    values.update({key: to_rad(number(row[key], f"{where}.{key}")) for key in ("alpha", "theta")})
    joint = string(row.get("joint", "revolute"), f"{where}.joint")
    # prismatic offsets and limits are lengths
    angular: Callable[[float], float] = to_rad if joint == "revolute" else float
    for key in ("offset", "lower", "upper"):
        if key in row:
            values[key] = angular(number(row[key], f"{where}.{key}"))
    name = string(row["name"], f"{where}.name") if "name" in row else None
    try:
        return DHLink(joint=joint, name=name, **values)
    except KinematicsError as error:
        raise KinematicsError(f"{where}: {error}") from None


