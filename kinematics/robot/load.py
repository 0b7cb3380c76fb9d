"""``load``: a Robot from whatever names or holds a robot description.

Sources, tried in this order: an example-robot-data name (``"panda"``); a description file
(``.toml``, :mod:`kinematics.descriptions`); URDF XML text; a URDF file.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..descriptions import MobileManipulator, load_description
from ..dh import DHTable
from ..errors import URDFError
from .example_robot_data import ROBOTS, share_dir, urdf_path
from .robot import Robot

DESCRIPTION_SUFFIXES = (".toml",)


def load(source: str | os.PathLike[str] | bytes) -> Robot:
    """A Robot from an example-robot-data name, a URDF path or text, or a ``robots/`` description file."""
    if isinstance(source, str) and source in ROBOTS:
        return Robot.from_urdf(urdf_path(source), package_dirs=[share_dir()])
    if isinstance(source, (str, Path)) and str(source).endswith(DESCRIPTION_SUFFIXES):
        description = load_description(source)
        if isinstance(description, DHTable):
            return Robot.from_dh(description)
        # a mobile base or manipulator; an arm's meshes resolve from the arm's URDF file
        arm_path = description.arm_path if isinstance(description, MobileManipulator) else None
        return Robot(description.to_urdf(), ee_frame=description.ee_frame, urdf_path=arm_path)
    if isinstance(source, str) and not source.lstrip("\ufeff \t\r\n").startswith("<") and not _exists(source):
        raise URDFError(
            f"source must be an example-robot-data name ({', '.join(sorted(ROBOTS))}), "
            f"a URDF or description file, or URDF text; got {source!r:.80}"
        )
    return Robot.from_urdf(source)


def _exists(path: str) -> bool:
    """Whether ``path`` names an existing file or folder (False for names the system cannot look up)."""
    try:
        return Path(path).exists()
    except (OSError, ValueError):  # a name too long, a NUL byte
        return False
