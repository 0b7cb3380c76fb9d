"""URDF reading and writing, knowing nothing of robots' kinds: the hardened parser for untrusted
files (:mod:`.read`), the one writer that generated files share (:mod:`.write`), and the rules for
where mesh files are (:mod:`.meshes`); and the SRDF beside a URDF (:mod:`.srdf`: disabled collision
pairs, named group states)."""

from .meshes import resolve_mesh
from .read import parse_urdf, read_urdf
from .srdf import SRDF, read_srdf

__all__ = ["SRDF", "parse_urdf", "read_srdf", "read_urdf", "resolve_mesh"]
