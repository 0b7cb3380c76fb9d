"""Reading description files (``robots/*.toml``) and checking their values, for every kind.

Every problem is a :class:`~kinematics.errors.KinematicsError` that names the key (``links[2].alpha``).
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any, TypeAlias, overload

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError
from ..files import read_bounded
from ..spatial.euler import euler_to_matrix
from ..spatial.transforms import make_transform
from .toml_limits import MAX_TOML_BYTES, check_numbers, check_structure

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib  # type: ignore[import-not-found]  # installed only on Python < 3.11 (mypy checks as 3.10)

ANGLE_UNITS = ("rad", "deg")
MAX_EXACT_INT = 2**53
"""Largest integer magnitude a number field takes: beyond it an integer does not become the same float."""
POSE_KEYS = ("xyz", "rpy")

ToRadians: TypeAlias = Callable[[float], float]
"""An angle in the file's ``angle_unit`` to radians (see :func:`angle_unit`)."""


def read_toml(path: str | os.PathLike[str], what: str = "description file") -> dict[str, Any]:
    """Read and parse a description file (TOML), within the limits of ``toml_limits``.

    The one reader of every description file and of the files a description refers to: a regular file of
    at most ``MAX_TOML_BYTES``, read without blocking (``kinematics.files.read_bounded``), nesting and key
    lengths checked before parsing and every integer after.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str, default "description file"
        The file's kind in messages.

    Returns
    -------
    dict
        The parsed TOML.

    Raises
    ------
    KinematicsError
        If the file is missing, unreadable, too large, not UTF-8 or not valid TOML, or breaks a limit.
    """
    if not _exists(path):
        raise KinematicsError(f"{what} not found: {os.fspath(path)!s:.200}")
    data = read_bounded(path, MAX_TOML_BYTES, f"{what} {str(path)!r:.200}")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise KinematicsError(f"cannot read {what} {path}: not UTF-8 text ({error})") from None
    check_structure(text, str(path))
    try:
        parsed = tomllib.loads(text)
    except (ValueError, RecursionError) as error:  # TOMLDecodeError is a ValueError; so is int()'s digit limit
        raise KinematicsError(f"{path}: not valid TOML: {' '.join(str(error).split())[:300]}") from None
    check_numbers(parsed, str(path))
    return parsed


def _exists(path: str | os.PathLike[str]) -> bool:
    try:
        return os.path.lexists(path)
    except (OSError, ValueError):  # a NUL byte: read_bounded says what is wrong
        return True


def angle_unit(data: dict[str, Any]) -> ToRadians:
    """The converter to radians of a description's ``angle_unit``.

    Parameters
    ----------
    data : dict
        The parsed description; its ``angle_unit`` is ``"rad"`` (the default) or ``"deg"``.

    Returns
    -------
    callable
        An angle in that unit → radians.

    Raises
    ------
    KinematicsError
        If ``angle_unit`` is not one of the units.
    """
    unit = string(data.get("angle_unit", "rad"), "angle_unit")
    if unit not in ANGLE_UNITS:
        raise KinematicsError(f"angle_unit must be one of {', '.join(ANGLE_UNITS)}; got {unit!r:.80}")
    return math.radians if unit == "deg" else float


@overload
def pose(section: None, where: str, to_rad: ToRadians) -> None: ...
@overload
def pose(section: dict[str, Any], where: str, to_rad: ToRadians) -> NDArray[np.float64]: ...
@overload
def pose(section: object, where: str, to_rad: ToRadians) -> NDArray[np.float64] | None: ...
def pose(section: object, where: str, to_rad: ToRadians) -> NDArray[np.float64] | None:
    """The pose of a ``[base]`` or ``[tool]`` section: ``xyz`` [m] and URDF ``rpy``, ``R = Rz(y) Ry(p) Rx(r)``.

    Parameters
    ----------
    section : dict or None
        The TOML table, with the optional keys ``xyz`` and ``rpy`` (zeros by default).
    where : str
        The section's name in messages.
    to_rad : callable
        The file's angle unit → radians (:func:`angle_unit`).

    Returns
    -------
    ndarray, shape (4, 4) or None
        The homogeneous transform; None when ``section`` is None.

    Raises
    ------
    KinematicsError
        If ``section`` is not a table, has unknown keys, or a value is not 3 numbers.
    """
    if section is None:
        return None
    if not isinstance(section, dict):
        raise KinematicsError(f"{where} must be a table with keys xyz and rpy; got {describe(section)}")
    check_keys(section, (), POSE_KEYS, where)
    xyz = vector(section.get("xyz", [0.0, 0.0, 0.0]), f"{where}.xyz")
    roll, pitch, yaw = (to_rad(v) for v in vector(section.get("rpy", [0.0, 0.0, 0.0]), f"{where}.rpy"))
    return make_transform(euler_to_matrix([yaw, pitch, roll], "ZYX", "current"), xyz)


def check_keys(table: dict[str, Any], required: Sequence[str], optional: Sequence[str], where: str) -> None:
    """Check the keys of a TOML table: every required one present, no unknown one.

    Parameters
    ----------
    table : dict
        The TOML table.
    required : sequence of str
        The keys it must have.
    optional : sequence of str
        The other keys it may have.
    where : str
        The table's name in messages.

    Raises
    ------
    KinematicsError
        Listing the unknown keys (and the valid ones) or the missing ones.
    """
    unknown = sorted(set(table) - set(required) - set(optional))
    if unknown:
        valid = ", ".join((*required, *optional))
        raise KinematicsError(f"unknown key(s) {', '.join(unknown)} in {where}; valid keys are {valid}")
    missing = [key for key in required if key not in table]
    if missing:
        raise KinematicsError(f"missing key(s) {', '.join(missing)} in {where}")


def describe(value: object) -> str:
    """The type and value of ``value``, for messages, cut to 100 characters.

    Parameters
    ----------
    value : object
        Any value (a hostile one stays short).

    Returns
    -------
    str
        ``"<type> <repr>"``.
    """
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 100 else text[:96] + ' ...'}"


def number(value: object, where: str) -> float:
    """A finite TOML integer or float (not a bool) as a float.

    Parameters
    ----------
    value : object
        The TOML value.
    where : str
        Its key in messages.

    Returns
    -------
    float
        The number.

    Raises
    ------
    KinematicsError
        If ``value`` is not a number, not finite, or an integer beyond ±2**53.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise KinematicsError(f"{where} must be a number; got {describe(value)}")
    if isinstance(value, int) and not -MAX_EXACT_INT <= value <= MAX_EXACT_INT:
        raise KinematicsError(f"{where} must be a number within ±2**53 if an integer; got one of "
                              f"{value.bit_length()} bits")
    if not math.isfinite(value):
        raise KinematicsError(f"{where} must be finite; got {value}")
    return float(value)


def string(value: object, where: str) -> str:
    """A TOML value that must be a string.

    Parameters
    ----------
    value : object
        The TOML value.
    where : str
        Its key in messages.

    Returns
    -------
    str
        ``value``.

    Raises
    ------
    KinematicsError
        If ``value`` is not a string.
    """
    if not isinstance(value, str):
        raise KinematicsError(f"{where} must be a string; got {describe(value)}")
    return value


def vector(value: object, where: str) -> list[float]:
    """A TOML array of 3 numbers as floats.

    Parameters
    ----------
    value : object
        The TOML value.
    where : str
        Its key in messages.

    Returns
    -------
    list of float
        The 3 numbers.

    Raises
    ------
    KinematicsError
        If ``value`` is not an array of 3 finite numbers.
    """
    if not isinstance(value, list) or len(value) != 3:
        raise KinematicsError(f"{where} must be an array of 3 numbers; got {describe(value)}")
    return [number(v, f"{where}[{i}]") for i, v in enumerate(value)]
