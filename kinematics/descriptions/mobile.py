"""Mobile bases and mobile manipulators in ``robots/*.toml`` (``kind = "mobile_base"`` / ``"mobile_manipulator"``).

The format is documented in ``robots/README.md``. A mobile base lists its chassis footprint
and its wheels (contact point, rolling direction, radius, fixed/steered/caster/omni) and
names its drive; the loader checks that the wheels make that drive and finds its parameter b
(:attr:`MobileBase.drive_length`: the track of a differential drive, the wheelbase of an
Ackermann one), from which :func:`kinematics.mobile.drive_model` makes the kinematic model. Its
URDF puts the whole base on one planar joint ``base`` (user coordinates ``base_x, base_y, base_theta``
in world axes); wheels are fixed links, drawn for the eye, whose frames are the chapter's wheel
frames (x rolling, y along the axle). A mobile manipulator mounts an arm — a DH description in
``robots/`` or a URDF file — on such a base.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, TypeVar, overload

import numpy as np
from numpy.typing import NDArray

from ..dh import DHTable
from ..errors import KinematicsError
from ..files import is_inside
from ..urdf import parse_urdf, read_urdf
from ..validation import check_name
from .dh import table_from_description
from .fields import ToRadians, angle_unit, check_keys, describe, number, pose, read_toml, string
from .mobile_urdf import BASE_JOINT, BASE_LINK, WORLD_LINK, base_to_urdf, manipulator_to_urdf

WHEEL_TYPES = ("fixed", "steered", "caster", "omni")
DRIVES = ("differential", "ackermann", "omnidirectional")
RESERVED = (WORLD_LINK, BASE_JOINT, BASE_LINK)

GEOMETRY_TOL = 1e-9
"""Tolerance [m, rad] on the wheel layout a drive requires (angles given in degrees round to ~1e-16)."""

BASE_REQUIRED = ("kind", "name", "drive", "footprint", "wheels")
BASE_OPTIONAL = ("description", "angle_unit")
WHEEL_REQUIRED = ("name", "type", "position", "radius")
WHEEL_OPTIONAL = ("yaw", "width")
FOOTPRINT_REQUIRED = ("size",)
FOOTPRINT_OPTIONAL = ("xyz",)
MANIPULATOR_REQUIRED = ("kind", "name", "base", "arm")
MANIPULATOR_OPTIONAL = ("description", "angle_unit")
ARM_REQUIRED = ("description",)
ARM_OPTIONAL = ("prefix", "xyz", "rpy")

_Description = TypeVar("_Description")


@dataclass(frozen=True)
class Wheel:
    """One wheel of a mobile base, in the base frame.

    Parameters
    ----------
    name : str
        The wheel's name (its URDF link).
    type : {"fixed", "steered", "caster", "omni"}
        The kind of wheel.
    position : tuple of float
        ``(x, y)`` [m] of its ground contact.
    yaw : float
        Direction [rad] of its rolling direction (its x axis).
    radius : float
        Wheel radius [m].
    width : float
        Wheel width [m].
    """

    name: str
    type: str
    position: tuple[float, float]
    yaw: float
    radius: float
    width: float

    @property
    def x_axis(self) -> NDArray[np.float64]:
        """Rolling direction ``(2,)`` in the base frame."""
        return np.array([math.cos(self.yaw), math.sin(self.yaw)])

    @property
    def y_axis(self) -> NDArray[np.float64]:
        """Axle direction ``(2,)`` in the base frame: the line of possible rotation centres (chapter figure 3.6a)."""
        return np.array([-math.sin(self.yaw), math.cos(self.yaw)])


@dataclass(frozen=True)
class MobileBase:
    """A wheeled base, checked to make its drive.

    Parameters
    ----------
    name : str
        The base's name.
    drive : {"differential", "ackermann", "omnidirectional"}
        The drive its wheels make.
    wheels : tuple of Wheel
        The wheels, in file order.
    footprint_size : tuple of float
        ``(l, w, h)`` [m] of the chassis box.
    footprint_xyz : tuple of float
        Centre [m] of the chassis box in the base frame.
    description : str, default ""
        Free text.

    Raises
    ------
    KinematicsError
        If the wheels do not make the drive (see :attr:`drive_length`).
    """

    name: str
    drive: str
    wheels: tuple[Wheel, ...]
    footprint_size: tuple[float, float, float]
    footprint_xyz: tuple[float, float, float]
    description: str = ""

    ee_frame = BASE_LINK

    def __post_init__(self) -> None:
        _ = self.drive_length  # the wheels must make the drive

    def wheels_of(self, *types: str) -> tuple[Wheel, ...]:
        """The wheels of the given types, in file order.

        Parameters
        ----------
        *types : str
            Wheel types (``"fixed"``, ``"steered"``, ``"caster"``, ``"omni"``).

        Returns
        -------
        tuple of Wheel
            The wheels of those types.
        """
        return tuple(w for w in self.wheels if w.type in types)

    @property
    def drive_length(self) -> float | None:
        """The drive's parameter b [m]; None for an omnidirectional base.

        The distance between the two fixed wheels of a differential drive (chapter Eq. 3.25), or the
        wheelbase from the rear axle to the steered axle of an Ackermann drive (Fig. 3.8). Raises
        KinematicsError if the wheels do not make the drive.
        """
        if self.drive not in DRIVES:
            raise KinematicsError(f"drive must be one of {', '.join(DRIVES)}; got {self.drive!r:.80}")
        fixed, steered = self.wheels_of("fixed"), self.wheels_of("steered")
        if self.drive == "omnidirectional":
            if fixed or steered:
                raise KinematicsError("an omnidirectional drive has only omni and caster wheels; "
                                      f"got {', '.join(w.name + ' (' + w.type + ')' for w in fixed + steered)}")
            return None
        if self.drive == "differential":
            if len(fixed) != 2 or steered:
                raise KinematicsError(f"a differential drive has exactly 2 fixed wheels and no steered one; "
                                      f"got {len(fixed)} fixed and {len(steered)} steered")
            _on_rear_axle(fixed, "differential drive")
            return abs(fixed[0].position[1] - fixed[1].position[1])
        # ackermann: fixed wheels on the rear axle through the origin, steered wheels on a front axle b ahead
        if not fixed or not steered:
            raise KinematicsError(f"an ackermann drive has fixed rear and steered front wheels; "
                                  f"got {len(fixed)} fixed and {len(steered)} steered")
        _on_rear_axle(fixed, "ackermann drive")
        b = steered[0].position[0]
        if (
            b <= GEOMETRY_TOL
            or any(abs(w.position[0] - b) > GEOMETRY_TOL or abs(math.sin(w.yaw)) > GEOMETRY_TOL for w in steered)
            or abs(sum(w.position[1] for w in steered)) > GEOMETRY_TOL
        ):
            raise KinematicsError("the steered wheels of an ackermann drive stand straight (yaw 0) on one front axle "
                                  "x = b > 0, symmetric about the base x-axis")
        return b

    def to_urdf(self) -> str:
        """URDF text of the base: ``world`` —``base`` (planar)→ ``base_footprint``, the chassis and the wheels.

        Returns
        -------
        str
            The URDF document; one fixed link per wheel, whose frame is the chapter's wheel frame.
        """
        return base_to_urdf(self)


@dataclass(frozen=True)
class MobileManipulator:
    """An arm mounted on a mobile base.

    Parameters
    ----------
    name : str
        The robot's name.
    base : MobileBase
        The base.
    arm_urdf : str
        URDF text of the arm (from a DH table or a URDF file).
    mount : ndarray, shape (4, 4)
        Pose of the arm's root link in ``base_footprint``.
    prefix : str, default ""
        Prepended to the arm's link and joint names.
    arm_table : DHTable, optional
        The arm's DH table, when it is one.
    description : str, default ""
        Free text.
    arm_path : pathlib.Path, optional
        The arm's URDF file, when it is one: its relative and ``package://`` mesh paths resolve from there.
    """

    name: str
    base: MobileBase
    arm_urdf: str
    mount: NDArray[np.float64]
    prefix: str = ""
    arm_table: DHTable | None = None
    description: str = ""
    arm_path: Path | None = None
    """The arm's URDF file, when the arm is one: its relative and ``package://`` mesh paths resolve from there."""

    @property
    def ee_frame(self) -> str | None:
        """The arm's end-effector link (prefixed) for a DH arm; None lets the Robot pick the tip of a URDF arm."""
        return self.prefix + self.arm_table.ee_frame if self.arm_table is not None else None

    @property
    def drive(self) -> str:
        """The base's drive (see :class:`MobileBase`)."""
        return self.base.drive

    @property
    def drive_length(self) -> float | None:
        """The base's drive parameter b [m] (see :attr:`MobileBase.drive_length`)."""
        return self.base.drive_length

    def to_urdf(self) -> str:
        """URDF text of the robot: the base, a fixed joint ``<prefix>mount`` from ``base_footprint``, the arm.

        Returns
        -------
        str
            The URDF document.

        Raises
        ------
        KinematicsError
            If the arm's names clash with the base's.
        """
        return manipulator_to_urdf(self)


def _on_rear_axle(wheels: Sequence[Wheel], what: str) -> None:
    """Fixed wheels rolling along ±x with their contacts on the y-axis, symmetric about the origin (Fig. 3.8)."""
    for w in wheels:
        if abs(w.position[0]) > GEOMETRY_TOL or abs(math.sin(w.yaw)) > GEOMETRY_TOL:
            raise KinematicsError(f"the fixed wheels of a {what} sit on the base y-axis (x = 0) and roll along x "
                                  f"(yaw 0 or 180 degrees); wheel {w.name!r} has position {list(w.position)}, "
                                  f"yaw {math.degrees(w.yaw):.6g} degrees")
    if abs(sum(w.position[1] for w in wheels)) > GEOMETRY_TOL or len({w.position[1] for w in wheels}) < len(wheels):
        raise KinematicsError(f"the fixed wheels of a {what} are distinct and symmetric about the base origin; "
                              f"got y = {[w.position[1] for w in wheels]}")


def base_from_description(data: dict[str, Any]) -> MobileBase:
    """The mobile base of a parsed ``kind = "mobile_base"`` description.

    Parameters
    ----------
    data : dict
        The description as TOML parses it.

    Returns
    -------
    MobileBase
        The base, angles in radians.

    Raises
    ------
    KinematicsError
        If a key is unknown or missing, a value is invalid, wheel names repeat, or the wheels do not make the
        drive.
    """
    check_keys(data, BASE_REQUIRED, BASE_OPTIONAL, "the top level")
    to_rad = angle_unit(data)
    drive = string(data["drive"], "drive")
    if drive not in DRIVES:
        raise KinematicsError(f"drive must be one of {', '.join(DRIVES)}; got {drive!r:.80}")
    footprint = data["footprint"]
    if not isinstance(footprint, dict):
        raise KinematicsError(f"footprint must be a table with keys size and xyz; got {describe(footprint)}")
    check_keys(footprint, FOOTPRINT_REQUIRED, FOOTPRINT_OPTIONAL, "footprint")
    size = _numbers(footprint["size"], 3, "footprint.size", positive=True)
    xyz = _numbers(footprint.get("xyz", [0.0, 0.0, size[2] / 2]), 3, "footprint.xyz")
    rows = data["wheels"]
    if not isinstance(rows, list) or not rows or not all(isinstance(row, dict) for row in rows):
        raise KinematicsError(
            f"wheels must be a non-empty array of tables ([[wheels]] sections); got {describe(rows)}"
        )
    wheels = tuple(_wheel(row, f"wheels[{i}]", to_rad) for i, row in enumerate(rows))
    names = [w.name for w in wheels]
    clashes = sorted({n for n in names if names.count(n) > 1 or n in RESERVED})
    if clashes:
        raise KinematicsError(
            f"wheel names must be unique and not one of {', '.join(RESERVED)}; got {', '.join(clashes)}"
        )
    return MobileBase(check_name(string(data["name"], "name"), "name"), drive, wheels, size, xyz,
                      string(data.get("description", ""), "description"))


def _wheel(row: dict[str, Any], where: str, to_rad: ToRadians) -> Wheel:
    check_keys(row, WHEEL_REQUIRED, WHEEL_OPTIONAL, where)
    kind = string(row["type"], f"{where}.type")
    if kind not in WHEEL_TYPES:
        raise KinematicsError(f"{where}.type must be one of {', '.join(WHEEL_TYPES)}; got {kind!r:.80}")
    radius = _numbers([row["radius"]], 1, f"{where}.radius", positive=True)[0]
    width = _numbers([row.get("width", radius / 2)], 1, f"{where}.width", positive=True)[0]
    return Wheel(
        check_name(string(row["name"], f"{where}.name"), f"{where}.name"),
        kind,
        _numbers(row["position"], 2, f"{where}.position"),
        to_rad(number(row.get("yaw", 0.0), f"{where}.yaw")),
        radius,
        width,
    )


def manipulator_from_description(data: dict[str, Any], folder: Path) -> MobileManipulator:
    """The mobile manipulator of a parsed ``kind = "mobile_manipulator"`` description.

    Parameters
    ----------
    data : dict
        The description as TOML parses it.
    folder : pathlib.Path
        The description's folder, from which its base and arm files are read.

    Returns
    -------
    MobileManipulator
        The base with its arm.

    Raises
    ------
    KinematicsError
        If a key or a referenced file is invalid (naming it), or the arm's names clash with the base's.
    """
    check_keys(data, MANIPULATOR_REQUIRED, MANIPULATOR_OPTIONAL, "the top level")
    to_rad = angle_unit(data)
    base_path = referenced_path(folder, data["base"], "base")
    base = _referenced(base_path, "base", "mobile_base", base_from_description)
    arm = data["arm"]
    if not isinstance(arm, dict):
        raise KinematicsError(
            f"arm must be a table with keys {', '.join(ARM_REQUIRED + ARM_OPTIONAL)}; got {describe(arm)}"
        )
    check_keys(arm, ARM_REQUIRED, ARM_OPTIONAL, "arm")
    arm_path = referenced_path(folder, arm["description"], "arm.description")
    prefix = string(arm.get("prefix", ""), "arm.prefix")
    if prefix:
        check_name(prefix, "arm.prefix")
    mount = pose({k: arm[k] for k in ("xyz", "rpy") if k in arm}, "arm", to_rad)
    urdf_file = None
    if arm_path.suffix == ".urdf":
        text, urdf_file = read_urdf(arm_path)
        parse_urdf(text)
        table = None
    elif arm_path.suffix == ".toml":
        table = _referenced(arm_path, "arm.description", "dh", table_from_description)
        text = table.to_urdf()
    else:
        raise KinematicsError(
            f"arm.description must be a .toml (kind = \"dh\") description or a .urdf file; got {arm_path.name!r:.80}"
        )
    manipulator = MobileManipulator(check_name(string(data["name"], "name"), "name"), base, text, mount, prefix, table,
                                    string(data.get("description", ""), "description"), urdf_file)
    manipulator.to_urdf()  # name clashes between base and arm surface here, at load time
    return manipulator


def referenced_path(folder: Path, value: object, key: str) -> Path:
    """The file that a description names under ``key``, kept inside the description's folder.

    Parameters
    ----------
    folder : pathlib.Path
        The description's folder.
    value : object
        The TOML value: a path relative to ``folder``.
    key : str
        Its key in messages.

    Returns
    -------
    pathlib.Path
        The file's path (``folder / value``).

    Raises
    ------
    KinematicsError
        If ``value`` is not a relative path, or leads outside ``folder`` once every symbolic link is followed.
    """
    name = string(value, key)
    if not name or "\x00" in name or os.path.isabs(name) or name.startswith("~"):
        raise KinematicsError(f"{key} must be a path relative to the description's folder; got {name!r:.80}")
    path = folder / name
    if not is_inside(path, folder):
        raise KinematicsError(
            f"{key} must name a file inside the description's folder {str(folder)!r:.200}; {name!r:.80} lies outside it"
        )
    return path


def _referenced(path: Path, key: str, kind: str, build: Callable[[dict[str, Any]], _Description]) -> _Description:
    """The description at ``path`` (named by ``key``), which must be of ``kind``, built by ``build(data)``."""
    try:
        data = read_toml(path)
    except KinematicsError as error:
        raise KinematicsError(f"{key}: {error}") from None
    if data.get("kind") != kind:
        raise KinematicsError(
            f"{key} must name a kind = \"{kind}\" description; {path} has kind {data.get('kind')!r:.80}"
        )
    try:
        return build(data)
    except KinematicsError as error:
        raise KinematicsError(f"{path}: {error}") from None


@overload
def _numbers(value: object, n: Literal[1], where: str, positive: bool = False) -> tuple[float]: ...
@overload
def _numbers(value: object, n: Literal[2], where: str, positive: bool = False) -> tuple[float, float]: ...
@overload
def _numbers(value: object, n: Literal[3], where: str, positive: bool = False) -> tuple[float, float, float]: ...
def _numbers(value: object, n: int, where: str, positive: bool = False) -> tuple[float, ...]:
    """``value``: a TOML array of ``n`` numbers (each > 0 if ``positive``)."""
    if not isinstance(value, list) or len(value) != n:
        raise KinematicsError(f"{where} must be an array of {n} numbers; got {describe(value)}")
    numbers = tuple(number(v, where if n == 1 else f"{where}[{i}]") for i, v in enumerate(value))
    if positive and any(v <= 0 for v in numbers):
        raise KinematicsError(f"{where} must be > 0; got {numbers[0] if n == 1 else list(numbers)}")
    return numbers
