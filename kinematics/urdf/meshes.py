"""Where a URDF's mesh files are: ``package://`` and relative paths, never outside their package.

Search order for ``package://PKG/rel``: the explicit ``package_dirs`` first, then the
folders around the URDF file, then ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``. A
directory ``D`` serves package ``PKG`` if it is named ``PKG`` or holds ``D/PKG`` (or
``D/share/PKG`` for an ament prefix). Around the URDF file, where the folders are chosen
by the file and not by the user, such a folder must also hold a ``package.xml`` (so that
``package://etc/passwd`` never turns the root folder into a package). ``PKG`` is one
folder name (not empty, ``.`` or ``..``). A relative path resolves against the URDF's folder
within the package that contains it (the nearest folder above with a ``package.xml``,
else the URDF folder's parent). Other URL schemes (``file://``, ``http://``) and absolute
paths are rejected.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
from pathlib import Path

from ..errors import URDFError

_SCHEME = re.compile(r"[A-Za-z][A-Za-z0-9+.\-]*:")


def resolve_mesh(
    filename: str, package_dirs: Iterable[str | os.PathLike[str]] | None = (), urdf_path: Path | None = None
) -> Path:
    """Absolute path of a mesh file named in a URDF, never outside its package.

    Search order for ``package://PKG/rel``: ``package_dirs``, then the folders around the URDF file (a
    package there must hold a ``package.xml``), then ``ROS_PACKAGE_PATH`` and ``AMENT_PREFIX_PATH``. A
    relative path resolves against the URDF's folder within the package that contains it.

    Parameters
    ----------
    filename : str
        The mesh's ``filename`` attribute: ``package://PKG/rel`` or a relative path.
    package_dirs : iterable of str or os.PathLike, optional
        Folders that contain packages (``package://pkg/x`` → ``DIR/pkg/x``), searched first.
    urdf_path : pathlib.Path, optional
        The URDF file, for relative paths and the folders around it; None for URDF text.

    Returns
    -------
    pathlib.Path
        The resolved path of the mesh file.

    Raises
    ------
    URDFError
        If ``filename`` is an absolute path or a URL, escapes its package, is relative without a URDF file,
        or is not found (listing the paths tried).
    """
    if not isinstance(filename, str):
        raise URDFError(f"mesh filename must be a string; got {type(filename).__name__} {filename!r:.60}")
    if "\x00" in filename:
        raise URDFError(f"mesh filename must not contain NUL characters; got {filename!r:.80}")
    if filename.startswith("package://"):
        package, _, relative = filename[len("package://"):].partition("/")
        if package in ("", ".", "..") or "\\" in package:
            raise URDFError(
                f"mesh {filename!r:.80}: package:// must be followed by a package name; got {package!r:.40}"
            )
        bases = _package_bases(package_dirs, urdf_path)
        roots = [root for base, trusted in bases for root in _roots(base, package, trusted)]
    elif _SCHEME.match(filename) or os.path.isabs(filename):
        raise URDFError(
            f"mesh {filename!r:.80}: absolute paths and URLs are not allowed; "
            "use package:// or a path relative to the URDF"
        )
    else:
        if urdf_path is None:
            raise URDFError(
                f"mesh {filename!r:.80} is relative, but the URDF was given as text, which has no folder to resolve "
                "it from: load the URDF from its file (kinematics.load(path)), or write the mesh as package://PKG/... "
                "and pass package_dirs"
            )
        relative = os.path.relpath(urdf_path.parent / filename, _package_root(urdf_path))
        roots = [_package_root(urdf_path)]
    if not relative or os.path.isabs(relative):
        raise URDFError(f"mesh {filename!r:.80} has no path inside its package")
    tried: list[str] = []
    for root in roots:
        try:
            root = root.resolve()
            candidate = (root / relative).resolve()
            if not candidate.is_relative_to(root):
                raise URDFError(f"mesh {filename!r:.80} escapes its package folder {str(root)!r}")
            tried.append(str(candidate))
            if candidate.is_file():
                return candidate
        except OSError as error:  # a name too long, a symlink loop
            raise URDFError(
                f"mesh {filename!r:.80}: cannot look it up in {str(root)!r}: {error.strerror or error}"
            ) from None
    hint = ("; pass package_dirs=[the folder that contains the package] (kin.load(..., package_dirs=...))"
            if filename.startswith("package://") else "")
    raise URDFError(f"mesh {filename!r:.80} not found; tried: {', '.join(tried) or 'no package folders'}{hint}")


def find_package(
    package: str, package_dirs: Iterable[str | os.PathLike[str]] | None = (), near: Path | None = None
) -> tuple[Path | None, list[Path]]:
    """The folder of a package, searched as for ``package://`` in :func:`resolve_mesh`.

    Parameters
    ----------
    package : str
        The package's name.
    package_dirs : iterable of str or os.PathLike, optional
        Folders that contain packages, searched first.
    near : pathlib.Path, optional
        The file whose surroundings count (``urdf_path`` of :func:`resolve_mesh`).

    Returns
    -------
    folder : pathlib.Path or None
        The package's folder, None if not found.
    searched : list of pathlib.Path
        The folders searched, in order.
    """
    bases = _package_bases(package_dirs, near)
    for base, trusted in bases:
        for root in _roots(base, package, trusted):
            return root.resolve(), [base for base, _ in bases]
    return None, [base for base, _ in bases]


def _package_bases(
    package_dirs: Iterable[str | os.PathLike[str]] | None, urdf_path: Path | None
) -> list[tuple[Path, bool]]:
    """Folders to search, each with whether the user chose it (True) or it merely lies above the URDF (False)."""
    bases = [(Path(d), True) for d in package_dirs or ()]
    if urdf_path is not None:
        bases += [(parent, False) for parent in Path(urdf_path).resolve().parents]
    for variable in ("ROS_PACKAGE_PATH", "AMENT_PREFIX_PATH"):
        bases += [(Path(p), True) for p in os.environ.get(variable, "").split(os.pathsep) if p]
    return bases


def _roots(base: Path, package: str, trusted: bool) -> list[Path]:
    candidates = [base] if base.name == package else [base / package, base / "share" / package]
    return [p for p in candidates if p.is_dir() and (trusted or (p / "package.xml").is_file())]


def _package_root(urdf_path: Path) -> Path:
    folder = Path(urdf_path).resolve().parent
    for candidate in (folder, *folder.parents):
        if (candidate / "package.xml").is_file():
            return candidate
    return folder.parent
