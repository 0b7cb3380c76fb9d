"""``load``: a Robot from whatever names or holds a robot description, and ``robot_names``.

Sources, tried in this order: an example-robot-data name (``"panda"``); the name of a robot shipped
with the package (``"puma560"``, :mod:`kinematics.descriptions.shipped`); a description file
(``.toml``, :mod:`kinematics.descriptions`); a xacro file (``.xacro``, expanded by
:mod:`kinematics.urdf.xacro`, then read as URDF); XML text or a file whose root element is
``<mujoco>`` (MJCF, :mod:`kinematics.robot.mjcf`); URDF XML text; a URDF file.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from difflib import get_close_matches
from pathlib import Path

from ..descriptions import MobileManipulator, load_description
from ..descriptions.shipped import shipped_names, shipped_path
from ..dh import DHTable
from ..errors import KinematicsError, URDFError
from ..files import read_bounded
from ..urdf import read_urdf
from ..urdf.mjcf import is_mjcf, read_mjcf
from ..urdf.read import MAX_URDF_BYTES
from .example_robot_data import ROBOTS, share_dir, srdf_path, urdf_path
from .robot import PackageDirs, Robot, _folders
from .source import Source

DESCRIPTION_SUFFIXES = (".toml",)
XACRO_SUFFIXES = (".xacro",)
MJCF_PEEK = 4096
"""Bytes read from the start of a file to see whether its root element is ``<mujoco>``."""


def load(source: str | os.PathLike[str] | bytes | DHTable, *, package_dirs: PackageDirs = None,
         ee_frame: str | None = None, xacro_args: Mapping[str, str] | None = None,
         srdf: str | os.PathLike[str] | bytes | bool | None = None) -> Robot:
    """Load a robot from whatever names or holds a robot description.

    Sources, tried in this order: an example-robot-data name (``"panda"``); the name of a robot shipped with
    the package (``"puma560"``); a description file (``.toml``); a xacro file (``.xacro``); MJCF text or a
    file whose root element is ``<mujoco>``; URDF XML text; a URDF file. URDF, MJCF and TOML are untrusted
    input; a xacro file is a program (it evaluates expressions and reads the files it includes), loaded only
    as trusted input with includes confined to the package folders. The base is as the file writes it
    (fixed), also for example-robot-data robots.

    Parameters
    ----------
    source : str, os.PathLike, bytes or DHTable
        A name of :func:`kinematics.robot_names`, a path, URDF/MJCF XML text, or a DH table
        (:meth:`kinematics.Robot.from_dh`).
    package_dirs : str, os.PathLike or iterable of them, optional
        Folders that contain packages (``package://pkg/x`` → ``DIR/pkg/x``), searched first, then the folders
        beside the file, then ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``.
    ee_frame : str, optional
        The end-effector frame; None picks the tip of the longest serial chain (an MJCF site on it if any).
    xacro_args : mapping of str to str, optional
        ``{name: value}`` for a xacro file's ``xacro:arg`` (a ``.xacro`` source only).
    srdf : str, os.PathLike, bytes or bool, optional
        An SRDF path or text for the disabled collision pairs and named states; None takes the one an
        example-robot-data robot ships, or ``NAME.srdf`` beside a URDF file; False, none.

    Returns
    -------
    Robot
        The robot.

    Raises
    ------
    URDFError
        If ``source`` names no robot, or its description does not give a valid model (see
        :meth:`kinematics.Robot.from_urdf`).
    KinematicsError
        If a description file is invalid, ``xacro_args`` is given for another source, or ``ee_frame`` is
        unknown.

    Examples
    --------
    >>> import kinematics as kin
    >>> robot = kin.load("planar_2r")
    >>> robot.dof, robot.joint_names
    (2, ['joint1', 'joint2'])
    """
    if isinstance(source, DHTable):
        robot = Robot.from_dh(source, srdf=srdf)
        if ee_frame is not None:
            robot.ee_frame = ee_frame
        return robot
    folders = _folders(package_dirs)
    if isinstance(source, (str, bytes)) and not source.strip():
        raise URDFError(f"source is empty ({source!r}): give a robot name (kin.robot_names()), a path or URDF text")
    text = isinstance(source, str) and source.lstrip("\ufeff \t\r\n").startswith("<")
    path = Path(source) if isinstance(source, (str, os.PathLike)) and not text else None
    if xacro_args is not None and (path is None or not path.name.endswith(XACRO_SUFFIXES)):
        raise KinematicsError(f"xacro_args apply to a .xacro file only; source is {str(source)!r:.80}")
    if isinstance(source, str) and source in ROBOTS:
        srdf = srdf_path(source) if srdf is None else srdf
        return Robot.from_urdf(urdf_path(source), package_dirs=[*folders, share_dir()], ee_frame=ee_frame, srdf=srdf)
    if isinstance(source, str) and source in shipped_names():
        path = shipped_path(source)
    if path is not None and isinstance(source, (str, os.PathLike)) and not _exists(path):
        raise URDFError(_not_found(path))
    if path is not None and path.name.endswith(DESCRIPTION_SUFFIXES):
        description = load_description(path)
        if isinstance(description, DHTable):
            robot = Robot.from_dh(description, srdf=srdf)
        else:  # a mobile base or manipulator; an arm's meshes resolve from the arm's URDF file
            arm_path = description.arm_path if isinstance(description, MobileManipulator) else None
            robot = Robot(description.to_urdf(), ee_frame=description.ee_frame, urdf_path=arm_path, srdf=srdf)
        if ee_frame is not None:
            robot.ee_frame = ee_frame
        return robot
    if path is not None and path.name.endswith(XACRO_SUFFIXES):
        from ..urdf.xacro import expand_xacro  # the xacro package: only for .xacro files

        expanded, searched = expand_xacro(path, xacro_args, folders)
        return Robot(Source("urdf", read_urdf(expanded)[0], path, searched), ee_frame=ee_frame, srdf=srdf)
    if isinstance(source, str) and text and is_mjcf(source):
        return Robot(Source("mjcf", source, None, folders), ee_frame=ee_frame, srdf=srdf)
    if path is not None and _mjcf_file(path):
        return Robot(Source("mjcf", read_mjcf(path), path, folders), ee_frame=ee_frame, srdf=srdf)
    return Robot.from_urdf(source, package_dirs=folders, ee_frame=ee_frame, srdf=srdf)


def robot_names() -> list[str]:
    """Every name :func:`load` accepts: the shipped robots' and example-robot-data's, sorted.

    Returns
    -------
    list of str
        The names; a shipped name never equals an example-robot-data name.
    """
    return sorted({*shipped_names(), *ROBOTS})


def robot_sources() -> dict[str, str]:
    """Where each name of :func:`robot_names` comes from.

    Returns
    -------
    dict of str to str
        Name → ``"shipped"`` or ``"example-robot-data"``, sorted by name.
    """
    sources = dict.fromkeys(ROBOTS, "example-robot-data")
    sources.update(dict.fromkeys(shipped_names(), "shipped"))
    return {name: sources[name] for name in sorted(sources)}


def _mjcf_file(path: str | os.PathLike[str]) -> bool:
    """Whether the file at ``path`` exists and its root element is ``<mujoco>``."""
    try:  # the one reader of untrusted files: regular files only, bounded, never blocking
        head = read_bounded(path, MAX_URDF_BYTES, "robot file")[:MJCF_PEEK]
    except KinematicsError:
        return False  # the URDF path says what is wrong with it
    return is_mjcf(head.decode("utf-8", errors="replace"))


def _exists(path: Path) -> bool:
    """Whether ``path`` names an existing file or folder (False for names the system cannot look up)."""
    try:
        return path.exists()
    except (OSError, ValueError):  # a name too long, a NUL byte
        return False


def _not_found(path: Path) -> str:
    """What to tell of a source that is neither a known name nor an existing file: a missing file if it looks
    like a path (a folder or a suffix), else the names, with the nearest ones first."""
    names = robot_names()
    if len(path.parts) > 1 or path.suffix:
        hint = f" (kin.load({path.stem!r}) loads the robot of that name)" if path.stem in names else ""
        return f"robot file not found: {os.fspath(path)!s:.200}{hint}"
    near = get_close_matches(str(path).lower(), names, n=3, cutoff=0.6)
    guess = f"did you mean {' or '.join(map(repr, near))}? " if near else ""
    return (f"{str(path)!r:.80} is no robot name and no file: {guess}source must be an example-robot-data name "
            f"({', '.join(sorted(ROBOTS))}), a shipped robot's name ({', '.join(shipped_names())}), a URDF, xacro, "
            "MJCF or description file, or URDF or MJCF text")
