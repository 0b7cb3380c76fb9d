"""The teach page: drive a robot from the browser, with live poses, Jacobian health and an IK target.

``teach(robot)`` serves one page at ``http://127.0.0.1:PORT/?token=…`` (port 7000 or the next
free one, or exactly the port given) and returns a :class:`TeachServer` at once; the server runs
on a thread of its own (a tornado application on its own asyncio loop) until :meth:`TeachServer.close`
or the end of the program, so it never outlives its owner — killing the process closes its socket.

The page (``teach.html``, ``teach.js``, ``teach.css`` beside this module) shows meshcat's 3D
view and a panel: one ``<input type="range" data-joint="NAME">`` per degree of freedom, the
pose read-outs (``#ee-position``: three numbers in metres), manipulability and the smallest
singular value of the Jacobian, the joint vector as text, and an IK target. It computes no
kinematics: each change goes over a websocket to :class:`~.teach_session.TeachSession`, which
answers with the new state (read-outs and the pose of every scene node), broadcast to every page
that is open. Routes::

    /?token=T        the page                      /ws?token=T   the websocket (JSON text; the scene as
    /teach.js, /teach.css, /meshcat.js  assets                   meshcat's msgpack commands, binary)

Security (:mod:`.security`): the server binds 127.0.0.1 only; it answers only requests whose
``Host`` is a loopback name (any port, so port forwarding works), refuses requests whose
``Origin`` is another site, and the page and the websocket need the per-session token printed in
the URL (as Jupyter's does), so other users of the machine cannot drive the robot.
"""

from __future__ import annotations

import asyncio
import atexit
import contextlib
import errno
import hmac
import html
import json
import logging
import os
import secrets
import socket
import threading
import webbrowser
from importlib import resources
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..robot import Robot, load
from .scene import MESHCAT_JS
from .security import is_same_origin, refusal
from .server import DEFAULT_PORT, HOST, check_port
from .teach_session import SINGULAR_BELOW, TeachSession

PORT_TRIES = 100
"""Ports tried from :data:`~.server.DEFAULT_PORT` upward when none is given."""
START_TIMEOUT = 30.0
STOP_TIMEOUT = 5.0
"""[s] Time the server thread may take to start, and to stop after :meth:`TeachServer.close`."""
MAX_MESSAGE = 64 * 1024
"""[bytes] Largest websocket message accepted from a page."""
ASSETS = {"teach.js": "application/javascript", "teach.css": "text/css"}
POLICY = ("default-src 'self'; script-src 'self' 'unsafe-eval'; style-src 'self' 'unsafe-inline'; "
          "img-src 'self' data: blob:; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'")
"""The page's Content-Security-Policy: its own scripts only (meshcat's controls use eval), its own websocket."""
log = logging.getLogger(__name__)


def teach(robot: Robot | str | os.PathLike[str], q: ArrayLike | None = None, port: int | None = None, *,
          open_browser: bool = False, singular_below: float = SINGULAR_BELOW, quiet: bool = False) -> TeachServer:
    """Serve the teach page of a robot at ``http://127.0.0.1:PORT/?token=…`` and return at once.

    The server runs on a thread of its own until its ``close()`` (or the end of a ``with`` block) or the end
    of the program; its ``wait()`` blocks until then. The page, its security and its messages are described
    in ``kinematics.viewer.teach_page``.

    Parameters
    ----------
    robot : Robot, str or os.PathLike
        The robot, or a robot name or file path that ``kinematics.load`` loads (``"panda"``).
    q : array_like, shape (dof,), optional
        The first configuration [rad or m], clamped into the limits; None takes the neutral one, with every
        coordinate outside its limits moved to their middle (to the finite one where only one is).
    port : int, optional
        The HTTP port, exactly; None takes the first free one from 7000 to 7099.
    open_browser : bool, default False
        Open the page in the default web browser.
    singular_below : float, default 0.01
        The smallest singular value of the Jacobian below which the page warns of a singularity (units of the
        rows measured).
    quiet : bool, default False
        Print nothing; otherwise the page's URL, and what was clamped of the first configuration, are printed.

    Returns
    -------
    TeachServer
        The running server; its ``url`` carries the session's token.

    Raises
    ------
    KinematicsError
        If ``robot`` is neither a Robot nor a str, ``q`` is not ``robot.dof`` finite numbers, ``singular_below``
        is negative, ``port`` is not an integer in 1..65535 or is taken, no port from 7000 to 7099 is free, or
        the server does not start; also from ``kinematics.load``, for an invalid description file.
    URDFError
        If ``robot`` names no robot or its description does not give a valid model (``kinematics.load``), or
        a mesh file of the robot cannot be read (see ``kinematics.viewer.meshes``).
    """
    if isinstance(robot, (str, os.PathLike)):
        robot = load(robot)
    return TeachServer(robot, q, port, open_browser=open_browser, singular_below=singular_below, quiet=quiet)


def _bind(port: int | None) -> list[socket.socket]:
    """Listening sockets on 127.0.0.1: ``port``, or the first free one from DEFAULT_PORT."""
    import tornado.netutil

    port = check_port(port)
    candidates = [port] if port is not None else range(DEFAULT_PORT, DEFAULT_PORT + PORT_TRIES)
    last: OSError | None = None
    for candidate in candidates:
        try:
            return tornado.netutil.bind_sockets(candidate, address=HOST, family=socket.AF_INET)
        except OSError as error:
            if error.errno not in (errno.EADDRINUSE, errno.EACCES):
                raise KinematicsError(f"port {candidate} on {HOST}: {error.strerror or error}") from None
            last = error
    if port is not None:
        raise KinematicsError(f"port {port} on {HOST} is not available ({last.strerror if last else 'in use'})")
    raise KinematicsError(f"no free port on {HOST} in {DEFAULT_PORT}..{DEFAULT_PORT + PORT_TRIES - 1}")


class TeachServer:
    """A running teach page: ``url`` (with its token), ``port``, the current configuration ``q``.

    Made by :func:`teach`. ``set_q(q)`` moves the robot on every open page; ``close()`` ends the
    server (also at the end of the program); ``wait()`` blocks until it is closed.

    Parameters
    ----------
    robot : Robot
        The robot the page drives.
    q : array_like, shape (dof,), optional
        The first configuration [rad or m], clamped into the limits; None takes the neutral one, with every
        coordinate outside its limits moved to their middle (to the finite one where only one is).
    port : int, optional
        The HTTP port, exactly; None takes the first free one from 7000 to 7099.
    open_browser : bool, default False
        Open the page in the default web browser.
    singular_below : float, default 0.01
        The smallest singular value of the Jacobian below which the page warns of a singularity (units of the
        rows measured).
    quiet : bool, default False
        Print nothing; otherwise the page's URL, and what was clamped of the first configuration, are printed.

    Raises
    ------
    KinematicsError
        If ``robot`` is not a Robot, ``q`` is not ``robot.dof`` finite numbers, ``singular_below`` is negative,
        ``port`` is not an integer in 1..65535 or is taken, no port from 7000 to 7099 is free, or the server
        does not start.
    URDFError
        If a mesh file of the robot cannot be read (see ``kinematics.viewer.meshes``).
    """

    def __init__(self, robot: Robot, q: ArrayLike | None = None, port: int | None = None, *,
                 open_browser: bool = False, singular_below: float = SINGULAR_BELOW, quiet: bool = False) -> None:
        self.session = TeachSession(robot, q, singular_below=singular_below)
        self.token = secrets.token_urlsafe(24)
        self._page = _render_page(self.session, self.token)
        self._assets = {name: (resources.files(__package__) / name).read_bytes() for name in ASSETS}
        self._assets["meshcat.js"] = MESHCAT_JS.read_bytes()
        self._pages: set[Any] = set()  # the open websocket handlers
        self._closed = threading.Event()
        self._started = threading.Event()
        self._error: BaseException | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._stop: asyncio.Event | None = None
        sockets = _bind(port)
        self.port: int = sockets[0].getsockname()[1]
        self._thread = threading.Thread(target=self._serve, args=(sockets,), name=f"kinematics-teach-{self.port}",
                                        daemon=True)
        self._thread.start()
        if not self._started.wait(START_TIMEOUT) or self._error is not None:
            for s in sockets:
                s.close()
            self.close()
            raise KinematicsError(f"the teach server did not start: {self._error or 'timed out'}")
        atexit.register(self.close)
        if not quiet:
            print(f"kinematics teach: {self.url}", flush=True)
            if self.session.notice:
                print(f"kinematics teach: {self.session.notice}", flush=True)
        if open_browser:
            webbrowser.open(self.url, new=2)

    @property
    def url(self) -> str:
        """The page's address, ``http://127.0.0.1:PORT/?token=…``."""
        return f"http://{HOST}:{self.port}/?token={self.token}"

    @property
    def robot(self) -> Robot:
        """The robot the page drives."""
        return self.session.robot

    @property
    def q(self) -> NDArray[np.float64]:
        """The configuration the pages show now (a copy)."""
        return self.session.q.copy()

    def __repr__(self) -> str:
        state = "closed" if self._closed.is_set() else self.url
        return f"TeachServer(robot={self.robot.name!r}, {state})"

    def _repr_html_(self) -> str:
        link = html.escape(self.url, quote=True)
        return f'<a href="{link}" target="_blank" rel="noopener">teach page of {html.escape(self.robot.name)}</a>'

    # -- the server thread -------------------------------------------------------------------
    def _serve(self, sockets: list[socket.socket]) -> None:
        try:
            asyncio.run(self._main(sockets))
        except BaseException as error:  # reported to the constructor if it happens while starting
            self._error = error
            self._started.set()
        finally:
            self._closed.set()

    async def _main(self, sockets: list[socket.socket]) -> None:
        import tornado.httpserver

        self._loop, self._stop = asyncio.get_running_loop(), asyncio.Event()
        self._loop.set_exception_handler(_quiet_cancellations)
        server = tornado.httpserver.HTTPServer(_application(self))
        server.add_sockets(sockets)
        self._started.set()
        try:
            await self._stop.wait()
        finally:
            server.stop()
            for page in list(self._pages):
                page.close()
            await asyncio.sleep(0)  # let the close frames go out
            await server.close_all_connections()

    def _broadcast(self, state: dict[str, Any], skip: Any = None) -> None:
        text = json.dumps(state, allow_nan=False)
        for page in list(self._pages):
            if page is not skip:
                page.send(text)

    # -- the owner's side --------------------------------------------------------------------
    def set_q(self, q: ArrayLike) -> None:
        """Move the robot to ``q`` on every open page.

        Parameters
        ----------
        q : array_like, shape (dof,)
            The configuration [rad or m]; coordinates outside the limits are clamped into them, and the pages
            say so.

        Raises
        ------
        KinematicsError
            If ``q`` is not ``robot.dof`` finite numbers (checked in the calling thread), or the server is
            closed or does not move the robot within 30 s.
        """
        q = self.robot.check_q(q)
        done = threading.Event()
        failure: list[BaseException] = []

        def move() -> None:
            try:
                notes = self.session.set_q(q)
                state = self.session.state()
                state.update(seq=None, notice="; ".join(notes) or None, level="warning" if notes else "info")
                self._broadcast(state)
            except BaseException as error:
                failure.append(error)
            finally:
                done.set()

        if self._loop is None or self._closed.is_set():
            raise KinematicsError("the teach server is closed")
        try:
            self._loop.call_soon_threadsafe(move)
        except RuntimeError:  # the loop closed after the check above
            raise KinematicsError("the teach server is closed") from None
        if not done.wait(START_TIMEOUT):
            raise KinematicsError(f"the teach server did not move the robot within {START_TIMEOUT} s (closed?)")
        if failure:
            raise failure[0]

    def wait(self, timeout: float | None = None) -> bool:
        """Block until the server is closed, or until ``timeout`` seconds have passed.

        Parameters
        ----------
        timeout : float, optional
            The longest wait [s]; None waits without limit.

        Returns
        -------
        bool
            True if the server is closed, False if the time ran out first.
        """
        return self._closed.wait(timeout)

    def close(self) -> None:
        """End the server and close every page's connection; safe to call twice."""
        atexit.unregister(self.close)
        loop, stop = self._loop, self._stop
        if loop is not None and stop is not None and not self._closed.is_set():
            with contextlib.suppress(RuntimeError):  # the loop has already gone
                loop.call_soon_threadsafe(stop.set)
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(STOP_TIMEOUT)

    def __enter__(self) -> TeachServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _render_page(session: TeachSession, token: str) -> bytes:
    """The page: tornado's template, every text HTML-escaped; the configuration as JSON in a script element,
    with ``<``, ``>`` and ``&`` as JSON escapes (names come from an untrusted URDF: none may end the element)."""
    import tornado.template

    config = session.page_config()
    config["token"] = token
    script = json.dumps(config, allow_nan=False).replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    template = tornado.template.Template((resources.files(__package__) / "teach.html").read_text("utf-8"),
                                         autoescape="xhtml_escape")
    return template.generate(config=config, json_config=script)


def _quiet_cancellations(loop: asyncio.AbstractEventLoop, context: dict[str, Any]) -> None:
    """The loop's exception handler: writes still queued to a page when the server stops are cancelled, and
    tornado's callback on each then raises CancelledError, which is expected, not an error to print."""
    if not isinstance(context.get("exception"), asyncio.CancelledError):
        loop.default_exception_handler(context)


def _application(owner: TeachServer) -> Any:
    """The tornado application of ``owner``: the page, its assets and the websocket, each behind the guards."""
    import tornado.web
    import tornado.websocket

    def refused(handler: tornado.web.RequestHandler) -> str | None:
        """Why a request must be refused (Host not loopback, foreign Origin: :func:`.security.refusal`), or None."""
        return refusal(handler.request.headers.get("Host"), handler.request.headers.get("Origin"))

    def token_ok(handler: tornado.web.RequestHandler) -> bool:
        given = handler.get_query_argument("token", "")
        return hmac.compare_digest(given.encode("utf-8", "replace"), owner.token.encode())

    class Guarded(tornado.web.RequestHandler):
        needs_token = False

        def prepare(self) -> None:
            reason = refused(self) or (None if not self.needs_token or token_ok(self) else "no valid token")
            if reason is not None:
                log.info("refused %s %s: %s", self.request.method, self.request.path, reason)
                raise tornado.web.HTTPError(403)
            self.set_header("X-Frame-Options", "DENY")
            self.set_header("X-Content-Type-Options", "nosniff")
            self.set_header("Referrer-Policy", "no-referrer")
            self.set_header("Cache-Control", "no-store")

        def write_error(self, status_code: int, **kwargs: Any) -> None:
            self.set_header("Content-Type", "text/plain; charset=utf-8")
            self.finish(f"{status_code} {self._reason}\n")

    class Page(Guarded):
        needs_token = True

        def get(self) -> None:
            self.set_header("Content-Type", "text/html; charset=utf-8")
            self.set_header("Content-Security-Policy", POLICY)
            self.finish(owner._page)

    class Asset(Guarded):
        def get(self, name: str) -> None:
            self.set_header("Content-Type", f"{ASSETS.get(name, 'application/javascript')}; charset=utf-8")
            self.finish(owner._assets[name])

    class NoIcon(Guarded):
        def get(self) -> None:
            self.set_status(204)  # browsers ask for one: say there is none, quietly

    class NotFound(Guarded):
        def prepare(self) -> None:
            super().prepare()
            raise tornado.web.HTTPError(404)

    class Socket(tornado.websocket.WebSocketHandler):
        def prepare(self) -> None:
            reason = refused(self) or (None if token_ok(self) else "no valid token")
            if reason is not None:
                log.info("refused a websocket: %s", reason)
                raise tornado.web.HTTPError(403)

        def check_origin(self, origin: str) -> bool:
            return is_same_origin(origin, self.request.headers.get("Host"))

        def open(self) -> None:
            owner._pages.add(self)
            for command in owner.session.scene:
                self.write_message(command, binary=True)
            state = owner.session.state()
            state.update(seq=None, notice=owner.session.notice, level="warning" if owner.session.notice else "info")
            self.send(json.dumps(state, allow_nan=False))

        def on_message(self, message: str | bytes) -> None:
            try:
                answer = owner.session.handle(message)
                self.send(json.dumps(answer.reply, allow_nan=False))
                if answer.changed:  # the same state for every other page, without what was said to this one
                    shared = {k: v for k, v in answer.reply.items() if k not in ("notice", "level", "ik")}
                    owner._broadcast({**shared, "seq": None}, skip=self)
            except Exception as error:  # a bug must not take the server down: say it on the page
                log.exception("teach page message failed")
                self.send(json.dumps({"type": "error", "notice": f"internal error: {error}", "level": "error"}))

        def send(self, text: str) -> None:
            with contextlib.suppress(tornado.websocket.WebSocketClosedError):
                self.write_message(text)

        def on_close(self) -> None:
            owner._pages.discard(self)

    def quiet(handler: tornado.web.RequestHandler) -> None:  # no access log on the owner's terminal
        if handler.get_status() >= 500:
            log.error("%d %s", handler.get_status(), handler.request.path)

    return tornado.web.Application(
        [(r"/", Page), (r"/(teach\.js|teach\.css|meshcat\.js)", Asset), (r"/ws", Socket), (r"/favicon\.ico", NoIcon)],
        default_handler_class=NotFound, websocket_max_message_size=MAX_MESSAGE, log_function=quiet,
        compress_response=False,
    )
