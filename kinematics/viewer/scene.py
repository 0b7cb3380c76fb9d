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
    """Stands in for meshcat's ``ViewerWindow``: records every command, and forwards it to a server if given one.

    Parameters
    ----------
    zmq_url : str, optional
        The command socket of a running meshcat server (``Server.zmq_url``); None records only.
    """

    def __init__(self, zmq_url: str | None = None) -> None:
        self.tree = SceneTree()
        self.socket: zmq.Socket[bytes] | None = None
        if zmq_url is not None:
            self.socket = zmq.Context.instance().socket(zmq.REQ)
            self.socket.setsockopt(zmq.LINGER, 0)
            self.socket.setsockopt(zmq.RCVTIMEO, int(REPLY_TIMEOUT * 1000))
            self.socket.connect(zmq_url)

    def send(self, command: _Command) -> None:
        """Record one meshcat command and, with a server, send it and wait for the server's acknowledgement.

        Parameters
        ----------
        command : object
            A meshcat command (``meshcat.commands.SetObject``, ``SetTransform``, ``Delete`` …), as
            ``meshcat.Visualizer`` sends it: its ``lower()`` gives the command's dict.

        Raises
        ------
        KinematicsError
            If the server does not acknowledge within ``REPLY_TIMEOUT`` seconds (30 s); the socket is closed
            then, and later commands are only recorded.
        """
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
        """File one packed command in the scene tree, as meshcat's server does.

        Parameters
        ----------
        kind : str
            The command's type: ``"set_object"`` (the node's object, its properties cleared),
            ``"set_transform"``, ``"set_animation"`` (each replacing the last), ``"set_property"``
            (appended to the node's properties) or ``"delete"`` (drops the subtree at ``path``, the whole tree
            at the root). Other types are not stored.
        path : str
            The scene path, ``/``-separated (``"/meshcat/robot"``).
        packed : bytes
            The command as msgpack bytes.
        """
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
        """The recorded node at a scene path, for inspection.

        Parameters
        ----------
        path : str
            The scene path, ``/``-separated (``"/meshcat/robot"``).

        Returns
        -------
        meshcat.servers.tree.SceneTree or None
            The node (its ``object``, ``transform``, ``properties`` and ``animation``, and its children by
            name), or None if nothing was recorded at ``path``.
        """
        node = self.tree
        for key in (key for key in path.split("/") if key):
            if key not in node:
                return None
            node = node[key]
        return node

    def commands(self) -> list[bytes]:
        """Every recorded command, packed, in the order that rebuilds the scene.

        Returns
        -------
        list of bytes
            The msgpack commands node by node, each node before its children: its object, its properties in
            order, its transform, its animation.
        """
        out: list[bytes] = []
        for node in walk(self.tree):
            out += [node.object] if node.object is not None else []
            out += node.properties
            out += [data for data in (node.transform, node.animation) if data is not None]
        return out

    def static_html(self, title: str = "kinematics viewer") -> str:
        """The recorded scene as one self-contained HTML page, with meshcat's JavaScript inlined.

        Parameters
        ----------
        title : str, default "kinematics viewer"
            The page's title (HTML-escaped).

        Returns
        -------
        str
            The page: opened in a browser, it replays ``commands()`` into meshcat's viewer.
        """
        commands = ",\n".join(f'"{base64.b64encode(data).decode()}"' for data in self.commands())
        javascript = MESHCAT_JS.read_text(encoding="utf-8")
        return PAGE.format(title=html.escape(title), javascript=javascript, commands=commands)

    def close(self) -> None:
        """Close the socket to the server, if any; safe to call twice, and later commands are only recorded."""
        if self.socket is not None:
            self.socket.close()
            self.socket = None


def unpack(packed: bytes) -> dict[str, Any]:
    """Decode a recorded command into the dict meshcat sent, for tests and inspection.

    Parameters
    ----------
    packed : bytes
        One command as ``Window.commands`` returns them (msgpack).

    Returns
    -------
    dict
        The command: its ``type``, its ``path`` and the fields of its type (``object``, ``matrix``,
        ``property`` and ``value`` …).
    """
    return umsgpack.unpackb(packed)
