"""The viewer's scene kept on the Python side, so it exports to static HTML with or without a server.

:class:`Window` is what a ``meshcat.Visualizer`` sends its commands to: it files each command in
a scene tree exactly as meshcat's server does (last object, transform and animation per path,
properties in order, ``delete`` drops a subtree) and forwards it to the server when there is one.
:meth:`Window.static_html` replays the tree into one self-contained HTML page (meshcat's
JavaScript inlined), as meshcat's server does for ``static_html()``.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path
from typing import Any, Protocol

import meshcat
import umsgpack
import zmq
from meshcat.servers.tree import SceneTree, find_node, walk

from ..errors import KinematicsError

REPLY_TIMEOUT = 30.0
"""[s] Time the server may take to acknowledge one command."""
MESHCAT_JS = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"

PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>body {{ margin: 0; }} #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}</style></head>
<body>
<div id="meshcat-pane"></div>
<script>{javascript}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var commands = [{commands}];
for (const command of commands) {{
  viewer.handle_command_bytearray(Uint8Array.from(atob(command), c => c.charCodeAt(0)));
}}
</script>
</body>
</html>
"""


class _Command(Protocol):
    """A meshcat command (``meshcat.commands.SetObject``, ``SetTransform``, ``Delete`` …)."""

    def lower(self) -> dict[str, Any]: ...


class Window:
    """Stands in for meshcat's ``ViewerWindow``: records every command, forwards it over ``zmq_url`` if
    given."""

    def __init__(self, zmq_url: str | None = None) -> None:
        self.tree = SceneTree()
        self.socket: zmq.Socket[bytes] | None = None
        if zmq_url is not None:
            self.socket = zmq.Context.instance().socket(zmq.REQ)
            self.socket.setsockopt(zmq.LINGER, 0)
            self.socket.setsockopt(zmq.RCVTIMEO, int(REPLY_TIMEOUT * 1000))
            self.socket.connect(zmq_url)

    def send(self, command: _Command) -> None:
        data = command.lower()
        packed = umsgpack.packb(data)
        self.record(data["type"], data["path"], packed)
        if self.socket is not None:
            self.socket.send_multipart([data["type"].encode(), data["path"].encode(), packed])
            try:
                self.socket.recv()
            except zmq.Again:
                self.close()
                raise KinematicsError(f"the meshcat server did not answer within {REPLY_TIMEOUT:g} s") from None

    def record(self, kind: str, path: str, packed: bytes) -> None:
        keys = [key for key in path.split("/") if key]
        if kind == "delete":
            if keys:
                find_node(self.tree, keys[:-1]).pop(keys[-1], None)
            else:
                self.tree = SceneTree()
            return
        node = find_node(self.tree, keys)
        if kind == "set_object":
            node.object, node.properties = packed, []
        elif kind == "set_transform":
            node.transform = packed
        elif kind == "set_property":
            node.properties.append(packed)
        elif kind == "set_animation":
            node.animation = packed

    def node(self, path: str) -> SceneTree | None:
        """The recorded node at ``path`` (e.g. ``"/meshcat/robot"``), or None; for inspection."""
        node = self.tree
        for key in (key for key in path.split("/") if key):
            if key not in node:
                return None
            node = node[key]
        return node

    def commands(self) -> list[bytes]:
        """Every recorded command, packed, in the order that rebuilds the scene."""
        out: list[bytes] = []
        for node in walk(self.tree):
            out += [node.object] if node.object is not None else []
            out += node.properties
            out += [data for data in (node.transform, node.animation) if data is not None]
        return out

    def static_html(self, title: str = "kinematics viewer") -> str:
        commands = ",\n".join(f'"{base64.b64encode(data).decode()}"' for data in self.commands())
        javascript = MESHCAT_JS.read_text(encoding="utf-8")
        return PAGE.format(title=html.escape(title), javascript=javascript, commands=commands)

    def close(self) -> None:
        if self.socket is not None:
            self.socket.close()
            self.socket = None


def unpack(packed: bytes) -> dict[str, Any]:
    """A recorded command as the dict meshcat sent (for tests and inspection)."""
    return umsgpack.unpackb(packed)
