"""The meshcat server as a subprocess that binds to 127.0.0.1 only and never outlives its owner.

meshcat-python's own launcher serves HTTP on every interface, has no port option and leaves
its server running when the owner forgets ``close()``. :class:`Server` starts this module
instead (``python -m kinematics.viewer.server``): it serves on ``127.0.0.1`` from port
``DEFAULT_PORT`` upward, or on exactly the port asked for; it is in a process group of its own,
which :meth:`Server.close` and an ``atexit`` hook end; and it exits by itself once its parent
process is gone (even after ``kill -9``). Only the process that started a server stops it: a child
made by ``os.fork()`` inherits the ``Server`` and its ``atexit`` hook, and leaves the server alone.
Every request must name a loopback host and come from the server's own origin
(:mod:`kinematics.viewer.security`), so a page whose DNS name rebinds to 127.0.0.1 gets nothing.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import functools
import numbers
import os
import selectors
import signal
import subprocess
import sys
import time
from typing import TYPE_CHECKING

from ..errors import KinematicsError

if TYPE_CHECKING:
    import tornado.httputil
    import tornado.web

HOST = "127.0.0.1"
DEFAULT_PORT = 7000
"""First HTTP port tried when no port is given (meshcat's default); the next free one is used."""
START_TIMEOUT = 30.0
"""[s] Time the server may take to report its URLs."""
STOP_TIMEOUT = 5.0
"""[s] Time the server may take to exit after SIGTERM before it is killed."""
PARENT_POLL = 0.5
"""[s] How often the server checks that its parent process still exists."""


def check_port(port: object) -> int | None:
    """Check an HTTP port argument: an integer in 1..65535, or None.

    Parameters
    ----------
    port : object
        The port as given: an int or a numpy integer (never a bool), or None.

    Returns
    -------
    int or None
        The port as a Python int; None if ``port`` is None.

    Raises
    ------
    KinematicsError
        If ``port`` is not None and not an integer in 1..65535.
    """
    if port is None:
        return None
    if isinstance(port, bool) or not isinstance(port, numbers.Integral) or not 0 < int(port) < 65536:
        raise KinematicsError(f"port must be an integer in 1..65535 or None; got {port!r:.40}")
    return int(port)


class Server:
    """A running meshcat server on 127.0.0.1, in a process of its own: ``url`` (the page), ``zmq_url`` (commands).

    The constructor starts the server (``python -m kinematics.viewer.server``) in a new process group and
    returns once the server has reported its URLs. :meth:`close` ends it, as does an ``atexit`` hook; the
    server also exits by itself once the process that started it is gone.

    Parameters
    ----------
    port : int, optional
        The HTTP port, exactly; None takes the first free one from ``DEFAULT_PORT`` (7000) upward.

    Raises
    ------
    KinematicsError
        If ``port`` is not an integer in 1..65535, the port given is not available, or the server does not
        report its URLs within ``START_TIMEOUT`` seconds (30 s) or exits before it does; the server is ended
        then.
    """

    def __init__(self, port: int | None = None) -> None:
        port = check_port(port)
        self.owner = os.getpid()
        """The process that started the server: the only one that may stop it."""
        command = [sys.executable, "-u", "-m", "kinematics.viewer.server", "--parent", str(os.getpid())]
        if port is not None:
            command += ["--port", str(port)]
        self.process = subprocess.Popen(
            command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        atexit.register(self.close)
        try:
            fields = self._read_urls()
        except BaseException:
            self.close()
            raise
        self.url, self.zmq_url = fields["web_url"], fields["zmq_url"]

    @property
    def pid(self) -> int:
        """The server process's id, also the id of its process group."""
        return self.process.pid

    def _read_urls(self) -> dict[str, str]:
        fields: dict[str, str] = {}
        deadline = time.monotonic() + START_TIMEOUT
        stdout = self.process.stdout
        assert stdout is not None  # stdout=subprocess.PIPE
        with selectors.DefaultSelector() as selector:
            selector.register(stdout, selectors.EVENT_READ)
            while not {"web_url", "zmq_url"} <= fields.keys():
                if not selector.select(max(0.0, deadline - time.monotonic())):
                    raise KinematicsError(f"the meshcat server did not start within {START_TIMEOUT:g} s")
                line = stdout.readline().decode("utf-8", "replace").strip()
                if not line:
                    raise KinematicsError("the meshcat server exited before it reported its URL")
                key, _, value = line.partition("=")
                if key == "error":
                    raise KinematicsError(value)
                fields[key] = value
        stdout.close()
        return fields

    def close(self) -> None:
        """End the server and everything in its process group; safe to call twice.

        SIGTERM first, then, after at most ``STOP_TIMEOUT`` seconds (5 s), SIGKILL to whatever is left in the
        group. In any process but the one that started the server (a child made by ``os.fork()``) it does
        nothing to the server.
        """
        atexit.unregister(self.close)
        if os.getpid() != self.owner:
            return
        if self.process.poll() is None:
            _signal_group(self.process.pid, signal.SIGTERM)
            with contextlib.suppress(subprocess.TimeoutExpired):
                self.process.wait(STOP_TIMEOUT)
        _signal_group(self.process.pid, signal.SIGKILL)  # children that ignored SIGTERM
        if self.process.poll() is None:
            self.process.wait()
        if self.process.stdout and not self.process.stdout.closed:
            self.process.stdout.close()


def guard_tornado(app: tornado.web.Application) -> tornado.web.Application:
    """Make a tornado application answer 403 to every request that ``security.refusal`` refuses, whatever its path.

    Parameters
    ----------
    app : tornado.web.Application
        The application; changed in place.

    Returns
    -------
    tornado.web.Application
        The same ``app``, whose first rule now answers "403 Forbidden" and the reason, as plain text, to every
        request whose ``Host`` is not a loopback name or whose ``Origin`` is another site's
        (``kinematics.viewer.security``).
    """
    import tornado.routing
    import tornado.web

    from .security import refusal

    def reason(request: tornado.httputil.HTTPServerRequest) -> str | None:
        return refusal(request.headers.get("Host"), request.headers.get("Origin"))

    class Refused(tornado.routing.Matcher):
        def match(self, request: tornado.httputil.HTTPServerRequest) -> dict[str, object] | None:
            return None if reason(request) is None else {}

    class Forbidden(tornado.web.RequestHandler):
        def prepare(self) -> None:
            self.set_status(403)
            self.set_header("Content-Type", "text/plain; charset=utf-8")
            self.finish(f"403 Forbidden: {reason(self.request)}\n")

    router = app.default_router
    router.rules.insert(0, router.process_rule(tornado.routing.Rule(Refused(), Forbidden)))
    return app


def _signal_group(pgid: int, sig: int) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pgid, sig)


def main(argv: list[str] | None = None) -> int:
    """Run the meshcat server of ``Server`` in this process, until the parent process is gone.

    Prints ``zmq_url=…`` and ``web_url=…`` (or ``error=…``) on standard output, one per line, then serves
    HTTP on 127.0.0.1 only, to loopback Host names and same-origin requests (``guard_tornado``), until the
    process ``--parent`` names has exited (checked every ``PARENT_POLL`` seconds) or SIGTERM ends it.

    Parameters
    ----------
    argv : list of str, optional
        The command-line arguments: ``--parent PID`` (required) and ``--port PORT`` (default: the first free
        port from ``DEFAULT_PORT``); None reads ``sys.argv``.

    Returns
    -------
    int
        The exit status: 0 once the parent is gone, 1 at once if the parent process is not ``--parent`` or
        the port cannot be bound.

    Raises
    ------
    SystemExit
        If the arguments are malformed (argparse's usage message, status 2).
    """
    import tornado.ioloop  # meshcat's server, only in the server's own process
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LocalBridge(ZMQWebSocketBridge):
        def make_app(self) -> tornado.web.Application:
            app = super().make_app()
            guard_tornado(app)  # loopback Host names and same-origin requests only
            app.listen = functools.partial(app.listen, address=HOST)  # meshcat listens on every interface
            return app

    parser = argparse.ArgumentParser(prog="python -m kinematics.viewer.server")
    parser.add_argument("--port", type=int, help=f"HTTP port (default: the first free one from {DEFAULT_PORT})")
    parser.add_argument("--parent", type=int, required=True, help="exit when this process is gone")
    args = parser.parse_args(argv)
    if os.getppid() != args.parent:
        return 1
    try:
        bridge = LocalBridge(host=HOST, port=args.port)
    except OSError as error:
        print(f"error=port {args.port} on {HOST} is not available ({error.strerror or error})", flush=True)
        return 1
    print(f"zmq_url={bridge.zmq_url}\nweb_url={bridge.web_url}", flush=True)
    devnull = os.open(os.devnull, os.O_WRONLY)  # nobody reads our output any more
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)

    def check_parent() -> None:
        if os.getppid() != args.parent:
            bridge.ioloop.stop()

    tornado.ioloop.PeriodicCallback(check_parent, PARENT_POLL * 1000).start()
    bridge.run()  # SIGTERM's default action ends the process
    return 0


if __name__ == "__main__":
    sys.exit(main())
