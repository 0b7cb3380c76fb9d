"""Angle units on the command line: ``--degrees``.

Without it every angle is in radians (the package's convention). With it the angles the user types
(``--q`` and ``--q0`` of revolute and continuous joints, a planar base's θ, a floating base's rotation
vector, ``--rpy``) and the joint values printed back (``q``, joint limits, DH angles) are in degrees;
lengths stay in metres, and derived quantities (Jacobian columns, IK orientation errors) stay per
radian / in radians. ``--json`` output says which unit its joint values use: ``"angle_unit"``.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

DEGREES_HELP = ("angles in degrees: --q/--q0 of revolute and continuous joints (and a planar base's θ), --rpy, "
                "and the joint values printed (JSON says \"angle_unit\"); default radians")


def add_degrees_argument(sub: argparse.ArgumentParser) -> None:
    """The ``--degrees`` flag of a command that reads or prints angles."""
    sub.add_argument("--degrees", action="store_true", help=DEGREES_HELP)


def angle_unit(degrees: bool) -> str:
    """``"deg"`` or ``"rad"``: the value of the JSON key ``"angle_unit"``."""
    return "deg" if degrees else "rad"


def angular(robot: Any) -> NDArray[np.bool_]:
    """Which of the robot's coordinates (dof,) are angles: revolute and continuous joints, a planar
    joint's θ, a floating joint's rotation vector (the 𝕊 and SO(3) factors of its configuration space)."""
    return np.array([space != "R" for joint in robot.coordinates.joints for space in joint.spaces], dtype=bool)


def to_radians(robot: Any, q: ArrayLike, degrees: bool) -> NDArray[np.float64]:
    """Joint values as typed → the package's units (the angular entries converted when ``degrees``)."""
    q = np.asarray(q, dtype=float)
    return np.where(angular(robot), np.radians(q), q) if degrees else q


def for_display(robot: Any, q: ArrayLike, degrees: bool) -> NDArray[np.float64]:
    """Joint values in the package's units → as printed (the angular entries in degrees when ``degrees``)."""
    q = np.asarray(q, dtype=float)
    return np.where(angular(robot), np.degrees(q), q) if degrees else q
