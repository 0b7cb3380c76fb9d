"""The one URDF writer: numbers, origins, joints, links and visuals as URDF text lines.

The DH-table layout (:mod:`kinematics.dh.urdf`) and the mobile-base layout
(:mod:`kinematics.descriptions.mobile_urdf`) build their trees from these pieces, so every
generated file writes numbers, rotations and names the same way. Numbers are written as the
shortest text that reads back as the same double, rotations as URDF ``rpy`` (R = Rz(yaw) Ry(pitch)
Rx(roll)), and comments never contain ``--`` (which XML forbids there).
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Iterable
from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

from ..errors import GimbalLockWarning
from ..spatial.euler import matrix_to_euler

NO_LIMIT = sys.float_info.max
"""The limit written for "no bound": URDF has no way to say unbounded and urdfdom rejects ``inf``.
Pinocchio stores the same value for unbounded coordinates; readers map ``|limit| >= NO_LIMIT_READ``
(:data:`kinematics.robot.coordinates.NO_LIMIT_READ`) back to ±inf."""

ZERO_SNAP = 1e-15
"""Numbers smaller than this in magnitude (rounding noise such as cos(π/2)) are written as 0."""

RPY: TypeAlias = tuple[float, float, float]
"""URDF ``(roll, pitch, yaw)`` [rad] of R = Rz(yaw) Ry(pitch) Rx(roll)."""


def number(value: float) -> str:
    """Shortest text that reads back as the same double; rounding noise below ZERO_SNAP becomes 0."""
    value = float(value)
    if abs(value) < ZERO_SNAP:
        return "0"
    if value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def numbers(values: Iterable[float]) -> str:
    """Numbers separated by spaces, as URDF attributes hold them (``xyz``, ``rpy``, ``size``)."""
    return " ".join(number(v) for v in values)


def rpy(R: NDArray[np.float64]) -> RPY:
    """URDF ``(roll, pitch, yaw)`` of rotation R = Rz(yaw) Ry(pitch) Rx(roll); at gimbal lock one valid triple."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)  # one valid solution is returned, which reproduces R
        yaw, pitch, roll = matrix_to_euler(R, "ZYX", "current")
    return float(roll), float(pitch), float(yaw)


def origin(H: NDArray[np.float64], angles: RPY | None = None) -> str:
    """``<origin xyz=… rpy=…/>`` of the 4×4 pose H; ``angles``, when given, is H's (roll, pitch, yaw) already."""
    return f'<origin xyz="{numbers(H[:3, 3])}" rpy="{numbers(rpy(H[:3, :3]) if angles is None else angles)}"/>'


def joint(
    name: str,
    kind: str,
    parent: str,
    child: str,
    placement: str,
    axis: Iterable[float] | None = None,
    limit: tuple[float | None, float | None] | None = None,
) -> list[str]:
    """A ``<joint>`` element: ``placement`` is its ``<origin>``, ``axis`` (3,) and ``limit`` (lower, upper)
    [rad or m] are written when given (effort and velocity as :data:`NO_LIMIT`; a None bound too)."""
    lines = [f'  <joint name="{name}" type="{kind}">', f'    <parent link="{parent}"/>', f'    <child link="{child}"/>',
             f"    {placement}"]
    if axis is not None:
        lines.append(f'    <axis xyz="{numbers(axis)}"/>')
    if limit is not None:
        lower, upper = (-NO_LIMIT if limit[0] is None else limit[0]), (NO_LIMIT if limit[1] is None else limit[1])
        lines.append(f'    <limit lower="{number(lower)}" upper="{number(upper)}" effort="{number(NO_LIMIT)}" '
                     f'velocity="{number(NO_LIMIT)}"/>')
    return [*lines, "  </joint>"]


def link(name: str, visuals: list[str]) -> list[str]:
    """A ``<link>`` element holding ``visuals`` (lines from :func:`visual`, and from :func:`collision`)."""
    return [f'  <link name="{name}"/>'] if not visuals else [f'  <link name="{name}">', *visuals, "  </link>"]


def visual(geometry: str, placement: str, material: str, rgba: str) -> str:
    """A ``<visual>`` of ``geometry`` (e.g. ``<box size="…"/>``) at ``placement`` (an ``<origin>``),
    coloured ``rgba``."""
    return (f"    <visual>{placement}<geometry>{geometry}</geometry>"
            f'<material name="{material}"><color rgba="{rgba}"/></material></visual>')


def collision(geometry: str, placement: str) -> str:
    """A ``<collision>`` of ``geometry`` at ``placement`` (an ``<origin>``), for Pinocchio's collision model."""
    return f"    <collision>{placement}<geometry>{geometry}</geometry></collision>"


def comment(lines: list[str]) -> list[str]:
    """An XML comment of ``lines``; ``--`` (not allowed inside a comment) is written ``- -``."""
    safe = [line.replace("--", "- -").replace("--", "- -") for line in lines]
    return [f"<!-- {safe[0]}", *(f"     {line}" for line in safe[1:]), "-->"]


def document(name: str, header: list[str], body: list[str]) -> str:
    """A whole URDF file: the XML declaration, the ``header`` comment, ``<robot name=…>`` around ``body``."""
    return "\n".join(['<?xml version="1.0"?>', *comment(header), f'<robot name="{name}">', *body, "</robot>", ""])
