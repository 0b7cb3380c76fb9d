"""The browser 3D preview (meshcat) of a robot, and the teach page that drives one from the browser.

:class:`~kinematics.viewer.Viewer` draws a Robot, its frames, animations, point clouds and planar paths
(``viewer``); ``scene`` records the scene so it exports to static HTML; ``server`` runs meshcat's server
bound to 127.0.0.1, in a process that never outlives its owner, answering only loopback Host names and
same-origin requests (``security``); ``meshes`` reads mesh files as untrusted input (bounded, decoded
defensively). :func:`~kinematics.viewer.teach` serves the teach page (``teach_page``), whose kinematics
``teach_session`` computes.
"""

from .meshes import MeshWarning
from .teach_page import TeachServer, teach
from .viewer import Viewer

__all__ = ["MeshWarning", "TeachServer", "Viewer", "teach"]
