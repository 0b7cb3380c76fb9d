"""The browser 3D preview (meshcat): :class:`Viewer` draws a Robot, its frames, animations, point
clouds and planar paths (:mod:`.viewer`); :mod:`.scene` records the scene so it exports to static HTML;
:mod:`.server` runs meshcat's server bound to 127.0.0.1, in a process that never outlives its owner, answering
only loopback Host names and same-origin requests (:mod:`.security`); :mod:`.meshes` reads mesh files as untrusted
input (bounded, decoded defensively)."""

from .meshes import MeshWarning
from .teach_page import TeachServer, teach
from .viewer import Viewer

__all__ = ["MeshWarning", "TeachServer", "Viewer", "teach"]
