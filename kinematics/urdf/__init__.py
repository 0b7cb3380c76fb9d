"""URDF reading and writing, knowing nothing of robots' kinds: the hardened parser for untrusted
files (:mod:`.read`), the one writer that generated files share (:mod:`.write`), and the rules for
where mesh files are (:mod:`.meshes`)."""

from .meshes import resolve_mesh
from .read import parse_urdf, read_urdf

__all__ = ["parse_urdf", "read_urdf", "resolve_mesh"]
