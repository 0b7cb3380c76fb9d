"""Mesh files for the viewer, read as untrusted input: bounded in size, checked, decoded defensively.

A URDF names its meshes; the files can be anything. Each is read through
:func:`kinematics.files.read_bounded` (a regular file of at most :data:`MAX_MESH_BYTES`, never
blocking), and the meshes of one scene together hold at most :data:`MAX_SCENE_MESH_BYTES`.
The contents must be what the suffix says: an STL is binary (84 + 50·n bytes for n triangles) or
ASCII (``solid`` …); DAE (COLLADA, XML) is decoded as its XML declaration or byte-order mark says
(UTF-8 by default, so a Latin-1 file that declares itself loads); OBJ is text — UTF-8, or Latin-1
for the odd accented comment — and a file with binary bytes is refused. Anything else is an
:class:`~kinematics.errors.URDFError` naming the file and the reason; the viewer raises it, or,
with ``bad_mesh="warn"``, warns (:class:`MeshWarning`) and draws a stand-in box.
"""

from __future__ import annotations

import codecs
import re
from pathlib import Path

import meshcat.geometry as g
import numpy as np
import umsgpack
from meshcat.geometry import threejs_type

from ..errors import URDFError
from ..files import read_bounded

MAX_MESH_BYTES = 64 * 2**20
"""Largest mesh file read [bytes]; example-robot-data's largest (go1's trunk.dae) has 27 MiB."""
MAX_SCENE_MESH_BYTES = 256 * 2**20
"""Most bytes of mesh files in one scene (each is held twice: the geometry and the recorded command)."""
FORMATS = (".stl", ".dae", ".obj")
BAD_MESH = ("raise", "warn")
"""What the viewer does with a mesh it cannot read: raise URDFError, or warn and draw a stand-in box."""
STAND_IN_SIZE = 0.05
"""[m] Edge of the box drawn in place of an unreadable mesh (``bad_mesh="warn"``)."""

_XML_ENCODING = re.compile(rb"""^<\?xml[^>]*?\sencoding\s*=\s*["']([A-Za-z][A-Za-z0-9._\-]{0,39})["']""")
_BOMS = ((codecs.BOM_UTF8, "utf-8-sig"), (codecs.BOM_UTF16_LE, "utf-16"), (codecs.BOM_UTF16_BE, "utf-16"))
_BINARY = re.compile(rb"[\x00-\x08\x0e-\x1f\x7f]")
"""Bytes no text file holds (controls other than tab, line feed, vertical tab, form feed, carriage return)."""


class MeshWarning(UserWarning):
    """A mesh the viewer could not read and drew as a stand-in box (``Viewer(..., bad_mesh="warn")``)."""


class MeshBudget:
    """The bytes of mesh files one scene has read so far, counted against a limit.

    Parameters
    ----------
    limit : int, optional
        The most bytes the scene's mesh files may hold together; None takes ``MAX_SCENE_MESH_BYTES``
        (256 MiB).
    """

    def __init__(self, limit: int | None = None) -> None:
        self.limit, self.used = MAX_SCENE_MESH_BYTES if limit is None else limit, 0

    def take(self, size: int, shown: str) -> None:
        """Count ``size`` more bytes against the limit.

        Parameters
        ----------
        size : int
            The size of the mesh file just read [bytes].
        shown : str
            The file's name in the error message.

        Raises
        ------
        URDFError
            If the scene's meshes would then hold more than ``limit`` bytes; nothing is counted then.
        """
        if self.used + size > self.limit:
            raise URDFError(f"mesh {shown}: the scene's meshes would hold more than {self.limit} bytes "
                            f"({self.used} read before its {size})")
        self.used += size


def mesh_geometry(path: Path, shown: str, budget: MeshBudget) -> g.MeshGeometry:
    """Read the mesh file at ``path`` as a meshcat geometry, checked against what its suffix says.

    Parameters
    ----------
    path : pathlib.Path
        The mesh file: ``.stl``, ``.dae`` or ``.obj`` (the suffix in any case).
    shown : str
        The file's name in error messages.
    budget : MeshBudget
        The scene's byte count, charged with the file's size.

    Returns
    -------
    meshcat.geometry.MeshGeometry
        The file's contents in meshcat's form: an STL's bytes as they are, a DAE's or an OBJ's decoded text.

    Raises
    ------
    URDFError
        If the suffix is another; the file is missing, not a regular file, larger than ``MAX_MESH_BYTES``
        (64 MiB) or unreadable; it is empty or only white space; it would take the scene past ``budget``;
        or its contents are not what the suffix says (see the module docstring).
    """
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise URDFError(f"mesh {shown}: the viewer reads {', '.join(FORMATS)} files")
    data = read_bounded(path, MAX_MESH_BYTES, f"mesh {shown}", URDFError)
    if not data.strip():
        raise URDFError(f"mesh {shown} is empty")
    budget.take(len(data), shown)
    if suffix == ".stl":
        _check_stl(data, shown)
        _, code = threejs_type(np.uint8)  # the uint8-array extension meshcat's StlMeshGeometry sends
        return g.MeshGeometry(umsgpack.Ext(code, data), "stl")
    if suffix == ".dae":
        return g.MeshGeometry(_xml_text(data, shown), "dae")
    return g.MeshGeometry(_obj_text(data, shown), "obj")


def _check_stl(data: bytes, shown: str) -> None:
    """A binary STL (80-byte header, triangle count n, 50 bytes per triangle) or an ASCII one (``solid`` …)."""
    if len(data) >= 84 and len(data) == 84 + 50 * int.from_bytes(data[80:84], "little"):
        return
    head = data[:1024].lstrip()
    if head[:5].lower() == b"solid" and not _BINARY.search(data):
        return
    raise URDFError(f"mesh {shown} is neither a binary STL (84 + 50 n bytes for n triangles; it has {len(data)}) "
                    "nor an ASCII one (text that starts with 'solid')")


def _xml_text(data: bytes, shown: str) -> str:
    """The text of an XML file: as its byte-order mark or XML declaration says, UTF-8 by default."""
    encoding = next((name for bom, name in _BOMS if data.startswith(bom)), None)
    said = "as its byte-order mark says"
    if encoding is None:
        declared = _XML_ENCODING.match(data.lstrip()[:200])
        encoding = declared[1].decode("ascii") if declared else "utf-8"
        said = "as its XML declaration says" if declared else "(XML's default; it declares no other encoding)"
    try:
        codecs.lookup(encoding)
        text = data.decode(encoding)
    except LookupError:
        raise URDFError(f"mesh {shown} declares the unknown encoding {encoding!r}") from None
    except UnicodeDecodeError as error:
        raise URDFError(f"mesh {shown} is not {encoding} text {said}: {error}") from None
    if "\x00" in text or not text.lstrip("\ufeff \t\r\n").startswith("<"):
        raise URDFError(f"mesh {shown} is not a COLLADA (XML) file")
    return text


def _obj_text(data: bytes, shown: str) -> str:
    """The text of a Wavefront OBJ file: UTF-8, else Latin-1; a file holding binary bytes is refused."""
    found = _BINARY.search(data)
    if found:
        raise URDFError(f"mesh {shown} is not an OBJ text file (binary byte 0x{data[found.start()]:02x} at offset "
                        f"{found.start()})")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")  # every byte is a Latin-1 character; comments are what holds them
