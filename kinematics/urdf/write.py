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
    """The shortest text that reads back as the same double; rounding noise below ``ZERO_SNAP`` becomes 0.

    Parameters
    ----------
    value : float
        The number.

    Returns
    -------
    str
        Its text (integers without a decimal point).
    """
    value = float(value)
    if abs(value) < ZERO_SNAP:
        return "0"
    if value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def numbers(values: Iterable[float]) -> str:
    """Numbers separated by spaces, as URDF attributes hold them (``xyz``, ``rpy``, ``size``).

    Parameters
    ----------
    values : iterable of float
        The numbers.

    Returns
    -------
    str
        Their texts (see :func:`number`), space-separated.
    """
    return " ".join(number(v) for v in values)


def rpy(R: NDArray[np.float64]) -> RPY:
    """URDF ``(roll, pitch, yaw)`` of a rotation ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Parameters
    ----------
    R : ndarray, shape (3, 3)
        The rotation matrix.

    Returns
    -------
    tuple of float
        ``(roll, pitch, yaw)`` [rad]; at gimbal lock one valid triple (no warning).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)  # one valid solution is returned, which reproduces R
        yaw, pitch, roll = matrix_to_euler(R, "ZYX", "current")
    return float(roll), float(pitch), float(yaw)


def origin(H: NDArray[np.float64], angles: RPY | None = None) -> str:
    """An ``<origin xyz=… rpy=…/>`` element of a 4×4 pose.

    Parameters
    ----------
    H : ndarray, shape (4, 4)
        The pose.
    angles : tuple of float, optional
        ``H``'s ``(roll, pitch, yaw)`` [rad] when already known (exact); None computes them.

    Returns
    -------
    str
        The element.
    """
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
    """The lines of a ``<joint>`` element.

    Parameters
    ----------
    name : str
        The joint's name.
    kind : str
        Its URDF type (``revolute``, ``continuous``, ``prismatic``, ``fixed``, ``planar`` …).
    parent : str
        The parent link.
    child : str
        The child link.
    placement : str
        Its ``<origin>`` element.
    axis : iterable of float, optional
        The axis ``(3,)``, written when given.
    limit : tuple of (float or None), optional
        ``(lower, upper)`` [rad or m], written when given; effort and velocity as ``NO_LIMIT``, and a None
        bound as ``∓NO_LIMIT``.

    Returns
    -------
    list of str
        The element's lines.
    """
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
    """The lines of a ``<link>`` element.

    Parameters
    ----------
    name : str
        The link's name.
    visuals : list of str
        Its ``<visual>`` and ``<collision>`` lines (from :func:`visual` and :func:`collision`).

    Returns
    -------
    list of str
        The element's lines (an empty element without visuals).
    """
    return [f'  <link name="{name}"/>'] if not visuals else [f'  <link name="{name}">', *visuals, "  </link>"]


def visual(geometry: str, placement: str, material: str, rgba: str) -> str:
    """A ``<visual>`` element of ``geometry`` at ``placement``, coloured ``rgba``.

    Parameters
    ----------
    geometry : str
        The geometry element (``<box size="…"/>``).
    placement : str
        Its ``<origin>`` element.
    material : str
        The material's name.
    rgba : str
        The colour, four numbers in [0, 1].

    Returns
    -------
    str
        The element, on one line.
    """
    return (f"    <visual>{placement}<geometry>{geometry}</geometry>"
            f'<material name="{material}"><color rgba="{rgba}"/></material></visual>')


def collision(geometry: str, placement: str) -> str:
    """A ``<collision>`` element of ``geometry`` at ``placement``, for Pinocchio's collision model.

    Parameters
    ----------
    geometry : str
        The geometry element.
    placement : str
        Its ``<origin>`` element.

    Returns
    -------
    str
        The element, on one line.
    """
    return f"    <collision>{placement}<geometry>{geometry}</geometry></collision>"


def comment(lines: list[str]) -> list[str]:
    """An XML comment of ``lines``; ``--`` (not allowed inside a comment) is written ``- -``.

    Parameters
    ----------
    lines : list of str
        The comment's lines.

    Returns
    -------
    list of str
        The comment's lines, opening and closing included.
    """
    safe = [line.replace("--", "- -").replace("--", "- -") for line in lines]
    return [f"<!-- {safe[0]}", *(f"     {line}" for line in safe[1:]), "-->"]


def document(name: str, header: list[str], body: list[str]) -> str:
    """A whole URDF file: the XML declaration, the ``header`` comment, ``<robot name=…>`` around ``body``.

    Parameters
    ----------
    name : str
        The robot's name.
    header : list of str
        The lines of the leading comment.
    body : list of str
        The lines of the links and joints.

    Returns
    -------
    str
        The URDF text, ending with a newline.
    """
    return "\n".join(['<?xml version="1.0"?>', *comment(header), f'<robot name="{name}">', *body, "</robot>", ""])
