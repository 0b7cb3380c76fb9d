"""xacro files expanded to URDF text, without a ROS installation, by the ``xacro`` package from PyPI.

**Trusted input only.** xacro is a macro language: it evaluates Python expressions (``${...}``,
``$(eval ...)``), reads environment variables (``$(env ...)``) and reads every file it includes or
loads (``xacro:include``, ``xacro.load_yaml``). Load only xacro files you would run as code. What is
confined here: every file xacro opens must lie inside the folder of the file's own package (the
nearest folder above it with a ``package.xml``, else the file's folder) or of a package found for
``$(find pkg)``; anything else is a KinematicsError. The expanded text is then untrusted URDF like any
other (:func:`kinematics.urdf.read.parse_urdf`: no DOCTYPE, no leftover xacro element, limits …).

``$(find pkg)`` resolves as ``package://`` does (:func:`kinematics.urdf.meshes.find_package`): in
``package_dirs`` (folders that contain packages), then beside the file (a folder ``pkg`` with a
``package.xml`` in one of the folders above it), then ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``.

Why ``xacro`` (Robert Haschke's, the ROS ``xacro`` itself published to PyPI) and not ``xacrodoc``:
``xacrodoc`` wraps this same package, adds a dependency on ``rospkg`` (and ``catkin_pkg``) for its
package search and replaces ``$(find)`` process-wide; here only the package search is ours, the
expansion is upstream xacro's, and nothing stays patched after a call.
"""

from __future__ import annotations

import contextlib
import io
import os
import threading
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import IO, Any

from ..errors import KinematicsError, URDFError
from .meshes import find_package

_LOCK = threading.Lock()
"""xacro keeps its state in module globals (file stack, arguments): one expansion at a time."""


class _PackageNotFound(Exception):
    pass


def expand_xacro(
    path: str | os.PathLike[str], args: Mapping[str, str] | None = None,
    package_dirs: tuple[Path, ...] = (),
) -> tuple[str, tuple[Path, ...]]:
    """Expand a xacro file to URDF text; trusted input only (see the module docstring).

    Parameters
    ----------
    path : str or os.PathLike
        The xacro file.
    args : mapping of str to str, optional
        ``xacro:arg`` values, ``{name: value}``.
    package_dirs : tuple of pathlib.Path, default ()
        Folders that contain packages, searched first for ``$(find pkg)``.

    Returns
    -------
    text : str
        The expanded URDF text (then parsed as untrusted URDF by the caller).
    package_dirs : tuple of pathlib.Path
        The package folders for its meshes: ``package_dirs``, then the folders holding the packages that
        ``$(find)`` found.

    Raises
    ------
    KinematicsError
        If a package cannot be found (naming it and the folders searched), ``args`` is not a dict of
        strings, or the ``xacro`` package is missing.
    URDFError
        If the file does not exist, reads a file outside its package folders, or xacro fails (a missing
        argument, an expression error, malformed XML).
    """
    path = Path(path)
    shown = repr(str(path))[:80]
    try:
        is_file = path.is_file()
    except (OSError, ValueError):  # a name too long, a NUL byte
        is_file = False
    if not is_file:
        raise URDFError(f"xacro file {shown} does not exist (or is not a file)")
    mappings = _checked_args(args)
    try:
        import xacro
        from xacro import substitution_args
    except ImportError:  # pragma: no cover - xacro is a dependency
        raise KinematicsError("loading .xacro files needs the xacro package: pip install xacro") from None
    own = _own_package(path)
    allowed, found = [own], []
    missing: list[KinematicsError] = []

    def find(package: str) -> str:
        if not isinstance(package, str) or package in ("", ".", "..") or "/" in package or "\\" in package:
            missing.append(KinematicsError(f"$(find {package!r:.40}): not a package name"))
            raise _PackageNotFound(package)
        root, searched = find_package(package, package_dirs, path)
        if root is None:
            folders = ", ".join(str(folder) for folder in searched) or "none"
            missing.append(KinematicsError(f"xacro file {shown}: package {package!r} not found; searched {folders}"))
            raise _PackageNotFound(package)
        allowed.append(root)
        found.append(root.parent)
        return str(root)

    def confined_open(name: Any, mode: str = "r", *rest: Any, **kwargs: Any) -> IO[Any]:
        target = Path(name).resolve()
        if "r" not in mode or any(c in mode for c in "wax+"):
            raise URDFError(f"xacro file {shown} may only read files; tried to open {str(name)!r:.80} as {mode!r}")
        if not any(target.is_relative_to(folder) for folder in allowed):
            raise URDFError(
                f"xacro file {shown} reads {str(target)!r:.120}, outside its package folders "
                f"({', '.join(str(folder) for folder in allowed)}); includes are confined to the packages"
            )
        return open(target, mode, *rest, **kwargs)  # xacro closes it

    stderr = io.StringIO()
    with _LOCK, _patched(xacro, substitution_args, find, confined_open), contextlib.redirect_stderr(stderr):
        try:
            xacro.all_includes.clear()
            document = xacro.process_file(str(path), mappings=mappings, verbosity=0)
            text = document.toxml()
        except Exception as error:  # xacro's own, expat's, and whatever an expression raises
            if missing:
                raise missing[0] from None
            if isinstance(error, KinematicsError):
                raise
            detail = " ".join(str(error).split()) or type(error).__name__
            raise URDFError(f"xacro could not expand {shown}: {detail[:500]}") from None
    return text, (*package_dirs, *dict.fromkeys(found))


def _checked_args(args: Mapping[str, str] | None) -> dict[str, str]:
    if args is None:
        return {}
    if not isinstance(args, Mapping):
        raise KinematicsError(f"xacro_args must be a dict of str → str; got {type(args).__name__}")
    for key, value in args.items():
        if not isinstance(key, str) or not key.isidentifier() or not isinstance(value, str):
            raise KinematicsError(
                f"xacro_args must map argument names to strings; got {key!r:.40}: {value!r:.40}"
            )
    return dict(args)


def _own_package(path: Path) -> Path:
    """The folder of the package that holds ``path`` (nearest above with a package.xml), else its folder."""
    folder = path.resolve().parent
    for candidate in (folder, *folder.parents):
        if (candidate / "package.xml").is_file():
            return candidate
    return folder


@contextlib.contextmanager
def _patched(xacro: Any, substitution_args: Any, find: Any, confined_open: Any) -> Iterator[None]:
    """xacro with our ``$(find)`` and a confined ``open`` for the duration of one expansion."""
    saved = substitution_args._eval_find, substitution_args._eval_dict["find"], xacro.__dict__.get("open")
    substitution_args._eval_find = substitution_args._eval_dict["find"] = find
    xacro.open = confined_open
    try:
        yield
    finally:
        substitution_args._eval_find, substitution_args._eval_dict["find"] = saved[0], saved[1]
        if saved[2] is None:
            del xacro.open
        else:
            xacro.open = saved[2]
