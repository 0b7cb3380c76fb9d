"""Robot description files (``robots/*.toml``, format in ``robots/README.md``): the one place that
dispatches on a file's ``kind``.

* ``kind = "dh"`` → a :class:`~kinematics.dh.DHTable` (:mod:`.dh`);
* ``kind = "mobile_base"`` → a :class:`~kinematics.descriptions.mobile.MobileBase`, and
  ``kind = "mobile_manipulator"`` → a :class:`~kinematics.descriptions.mobile.MobileManipulator`
  (:mod:`.mobile`): wheeled bases, alone or carrying an arm.

Each has ``to_urdf()``, which is how a description becomes a Pinocchio model. Every problem is a
:class:`~kinematics.errors.KinematicsError` that starts with the file name.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..dh import DHTable
from ..errors import KinematicsError
from .dh import table_from_description
from .fields import read_toml, string
from .mobile import MobileBase, MobileManipulator, base_from_description, manipulator_from_description
from .shipped import shipped_names, shipped_path

KINDS = ("dh", "mobile_base", "mobile_manipulator")


def load_description(path: str | os.PathLike[str]) -> DHTable | MobileBase | MobileManipulator:
    """Load a robot description file (a TOML file of ``robots/``), dispatching on its ``kind``.

    Files a description refers to (a manipulator's base and arm) are read relative to its folder.

    Parameters
    ----------
    path : str or os.PathLike
        The description file (format in ``robots/README.md``), or a shipped robot's name (``"puma560"``,
        ``kin.robot_names()``) where no file of that name exists.

    Returns
    -------
    DHTable, MobileBase or MobileManipulator
        The description, by its ``kind`` (``"dh"``, ``"mobile_base"``, ``"mobile_manipulator"``); each has
        ``to_urdf()``.

    Raises
    ------
    KinematicsError
        For any problem of the file or of the files it refers to, the message starting with the file name.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise KinematicsError(f"path must be a file path or a shipped robot's name; got {type(path).__name__}")
    if isinstance(path, str) and not os.path.exists(path) and path in shipped_names():
        path = shipped_path(path)
    path = Path(path)
    data = read_toml(path)
    try:
        kind = string(data.get("kind"), "kind")
        if kind == "dh":
            return table_from_description(data)
        if kind == "mobile_base":
            return base_from_description(data)
        if kind == "mobile_manipulator":
            return manipulator_from_description(data, path.parent)
        raise KinematicsError(f"kind must be one of {', '.join(KINDS)}; got {kind!r:.80}")
    except KinematicsError as error:
        raise KinematicsError(f"{path}: {error}") from None


__all__ = ["KINDS", "MobileBase", "MobileManipulator", "load_description"]
