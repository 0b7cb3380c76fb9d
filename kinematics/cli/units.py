"""Angle units on the command line: ``--degrees``.

Without it every angle is in radians (the package's convention). With it the angles the user types
(``--q`` and ``--q0`` of revolute and continuous joints, a planar base's θ, a floating base's rotation
vector, ``--rpy``) and the joint values printed back (``q``, joint limits, DH angles) are in degrees;
lengths stay in metres, and derived quantities (Jacobian columns, IK orientation errors) stay per
radian / in radians. ``--json`` output says which unit its joint values use: ``"angle_unit"``.

Without ``--degrees``, an angle typed beyond a turn (|value| > 2π) gets one warning line on stderr: it is
legal (a continuous joint may turn further), but more likely degrees typed without the flag.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

TURN = 2 * np.pi
"""[rad] An angle typed without ``--degrees`` beyond this magnitude gets a warning (:func:`typed_angles`)."""
DEGREES_HELP = ("angles in degrees: --q/--q0 of revolute and continuous joints (and a planar base's θ), --rpy, "
                "and the joint values printed (JSON says \"angle_unit\"); default radians (beyond 2π: a warning)")


def add_degrees_argument(sub: argparse.ArgumentParser) -> None:
    """Add the ``--degrees`` flag to a command that reads or prints angles.

    Parameters
    ----------
    sub : argparse.ArgumentParser
        The command's parser.
    """
    sub.add_argument("--degrees", action="store_true", help=DEGREES_HELP)


def angle_unit(degrees: bool) -> str:
    """The value of the JSON key ``"angle_unit"``: ``"deg"`` or ``"rad"``.

    Parameters
    ----------
    degrees : bool
        Whether ``--degrees`` was given.

    Returns
    -------
    str
        ``"deg"`` if ``degrees``, else ``"rad"``.
    """
    return "deg" if degrees else "rad"


def angular(robot: Any) -> NDArray[np.bool_]:
    """Which of the robot's coordinates are angles.

    The angles are the coordinates of revolute and continuous joints, a planar joint's θ and a floating
    joint's rotation vector: the 𝕊 and SO(3) factors of the configuration space.

    Parameters
    ----------
    robot : Robot
        The robot (its ``coordinates`` are read).

    Returns
    -------
    ndarray of bool, shape (dof,)
        True where the coordinate is an angle.
    """
    return np.array([space != "R" for joint in robot.coordinates.joints for space in joint.spaces], dtype=bool)


def typed_angles(values: ArrayLike, is_angle: ArrayLike, degrees: bool, option: str) -> NDArray[np.float64]:
    """Numbers as typed → the package's units, with a warning when radians look like degrees.

    With ``degrees`` the angular entries are converted. Without it they are radians already; if any has a
    magnitude beyond :data:`TURN`, one line on stderr names them and suggests ``--degrees``, and the values
    are used as typed.

    Parameters
    ----------
    values : array_like, shape (n,)
        The numbers as typed [rad or m, or deg for the angles with ``degrees``].
    is_angle : array_like of bool, shape (n,) or ()
        Which entries are angles (a scalar applies to all).
    degrees : bool
        Whether the angles are in degrees.
    option : str
        The option the numbers were given to (``"--q"``, ``"--rpy"``), as the warning names it.

    Returns
    -------
    ndarray, shape (n,)
        The values [rad or m].
    """
    values = np.asarray(values, dtype=float)
    is_angle = np.broadcast_to(np.asarray(is_angle, dtype=bool), values.shape)
    if degrees:
        return np.where(is_angle, np.radians(values), values)
    large = [f"{v:g}" for v in values[is_angle & (np.abs(values) > TURN)]]
    if large:
        listed = large[0] if len(large) == 1 else ", ".join(large[:-1]) + " and " + large[-1]
        verb = "is" if len(large) == 1 else "are"
        print(f"kinematics: warning: {option} {listed} {verb} more than a turn in radians; "
              "add --degrees if these are degrees", file=sys.stderr)
    return values


def to_radians(robot: Any, q: ArrayLike, degrees: bool, option: str = "--q") -> NDArray[np.float64]:
    """Joint values as typed → the package's units (:func:`typed_angles` on the robot's angular coordinates).

    Parameters
    ----------
    robot : Robot
        The robot (which coordinates are angles, by ``angular``).
    q : array_like, shape (dof,)
        Joint values as typed [rad or m, or deg for the angles with ``degrees``].
    degrees : bool
        Whether the angles are in degrees.
    option : str, optional
        The option ``q`` was given to, as a warning names it.

    Returns
    -------
    ndarray, shape (dof,)
        The values [rad or m].
    """
    return typed_angles(q, angular(robot), degrees, option)


def for_display(robot: Any, q: ArrayLike, degrees: bool) -> NDArray[np.float64]:
    """Joint values in the package's units → as printed (the angular entries in degrees when ``degrees``).

    Parameters
    ----------
    robot : Robot
        The robot (which coordinates are angles, by ``angular``).
    q : array_like, shape (dof,)
        Joint values [rad or m].
    degrees : bool
        Whether to print the angles in degrees.

    Returns
    -------
    ndarray, shape (dof,)
        The values as printed [rad or m, or deg for the angles with ``degrees``].
    """
    q = np.asarray(q, dtype=float)
    return np.where(angular(robot), np.degrees(q), q) if degrees else q
