"""The robots shipped with the package: the description files of the repository's top-level ``robots/``.

The wheel installs that folder as the package data ``kinematics/_robots`` (``pyproject.toml`` maps
the package ``kinematics._robots`` onto ``robots/``), so a shipped robot loads by its name from any
folder once the package is installed; in a checkout (editable install, or tests run from the
repository) the same files are read from ``robots/`` itself. A shipped name is the file's stem, which
is also the description's ``name``.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from ..errors import KinematicsError

SUFFIX = ".toml"


@lru_cache(maxsize=1)
def shipped_dir() -> Path | None:
    """The folder of the shipped description files, or None.

    The installed ``kinematics/_robots``, else a checkout's ``robots/`` (beside the package folder, with the
    project's ``pyproject.toml``).

    Returns
    -------
    pathlib.Path or None
        The folder; None if neither exists.
    """
    package = Path(__file__).resolve().parents[1]
    installed, checkout = package / "_robots", package.parent / "robots"
    if installed.is_dir():
        return installed
    if checkout.is_dir() and (package.parent / "pyproject.toml").is_file():
        return checkout
    return None


def shipped_names() -> list[str]:
    """Names of the shipped robots, sorted (``"planar_2r"``, ``"puma560"`` …).

    Returns
    -------
    list of str
        The file stems of the shipped descriptions.
    """
    folder = shipped_dir()
    return [] if folder is None else sorted(path.stem for path in folder.glob(f"*{SUFFIX}"))


def shipped_path(name: str) -> Path:
    """The description file of a shipped robot.

    Parameters
    ----------
    name : str
        A name of :func:`shipped_names`.

    Returns
    -------
    pathlib.Path
        The file.

    Raises
    ------
    KinematicsError
        If ``name`` is not a shipped robot (listing the shipped ones).
    """
    folder = shipped_dir()
    if folder is not None and name in shipped_names():
        return folder / f"{name}{SUFFIX}"
    raise KinematicsError(
        f"robot name must be one of the shipped robots {', '.join(shipped_names())}; got {name!r:.80}"
    )
