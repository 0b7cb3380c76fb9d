"""DNS rebinding: the viewer's server answers only loopback Host names and same-origin websockets.

A page on ``attacker.example`` whose DNS name rebinds to 127.0.0.1 reaches the server with its own
name in ``Host`` and, for a websocket, its own origin in ``Origin`` (the browser even marks it
``Sec-Fetch-Site: same-origin``). The requests are written byte by byte on raw sockets, as such a
page's browser would send them; the rule itself (:mod:`kinematics.viewer.security`) is checked
against a table written from RFC 6454 (origins) and RFC 9110 (Host).
"""

import base64
import os
import socket

import pytest

from kinematics.viewer import security
from kinematics.viewer.server import Server


@pytest.fixture(scope="module")
def server():
    server = Server()
    yield server, int(server.url.rsplit(":", 1)[1].split("/")[0])
    server.close()


def request(port: int, host: str | None, path: str = "/static/", origin: str | None = None,
            websocket: bool = False, extra: tuple[str, ...] = ()) -> tuple[int, bytes]:
    """Status code and body of one raw HTTP/1.1 request to 127.0.0.1:port."""
    lines = [f"GET {path} HTTP/1.1"] + ([f"Host: {host}"] if host is not None else [])
    lines += [f"Origin: {origin}"] if origin is not None else []
    if websocket:
        key = base64.b64encode(os.urandom(16)).decode()
        lines += ["Upgrade: websocket", "Connection: Upgrade", "Sec-WebSocket-Version: 13", f"Sec-WebSocket-Key: {key}"]
    lines += [*extra, "Connection: close"] if not websocket else list(extra)
    with socket.create_connection(("127.0.0.1", port), timeout=10) as connection:
        connection.sendall(("\r\n".join(lines) + "\r\n\r\n").encode("latin-1"))
        reply = b""
        while b"\r\n\r\n" not in reply or (not websocket and not reply.endswith(b"\n")):
            part = connection.recv(65536)
            if not part:
                break
            reply += part
            if websocket and b"\r\n\r\n" in reply:
                break
    status_line, _, rest = reply.partition(b"\r\n")
    return int(status_line.split()[1]), rest.partition(b"\r\n\r\n")[2]


@pytest.mark.parametrize("name", ["127.0.0.1", "localhost", "LocalHost", "[::1]"])
def test_loopback_host_names_get_the_page_with_any_port_or_none(server, name):
    _, port = server
    for host in (f"{name}:{port}", f"{name}:8080", name):  # ssh -L 8080:127.0.0.1:PORT presents its own port
        status, body = request(port, host)
        assert status == 200 and b"MeshCat" in body, (host, status)


@pytest.mark.parametrize("host", ["attacker.example", "attacker.example:{port}", "127.0.0.1.attacker.example:{port}",
                                  "localhost.:{port}", "127.1:{port}", "0.0.0.0:{port}", "[::ffff:127.0.0.1]:{port}",
                                  "localhost:{port}@attacker.example", "localhost:99999", ""])
def test_other_host_names_get_403_on_every_path(server, host):
    _, port = server
    for path in ("/static/", "/static/main.min.js", "/", "/nowhere"):
        status, body = request(port, host.format(port=port), path)
        assert status in (400, 403), (host, path, status)  # tornado itself refuses some malformed ones with 400
        assert b"MeshCat" not in body and b"meshcat" not in body


def test_a_rebound_page_gets_no_websocket_and_no_scene(server):
    _, port = server
    status, body = request(port, f"attacker.example:{port}", "/", origin=f"http://attacker.example:{port}",
                           websocket=True, extra=("Sec-Fetch-Site: same-origin",))
    assert status == 403 and b"not a loopback name" in body


def test_websockets_open_only_from_the_servers_own_origin(server):
    _, port = server
    host = f"127.0.0.1:{port}"
    assert request(port, host, "/", origin=f"http://127.0.0.1:{port}", websocket=True)[0] == 101
    assert request(port, host, "/", websocket=True)[0] == 101  # no Origin: not a browser, nothing cross-site
    for origin in ("http://attacker.example", f"http://localhost:{port}", "http://127.0.0.1:1", "null",
                   f"https://127.0.0.1:{port}", f"http://127.0.0.1:{port}.attacker.example"):
        status, body = request(port, host, "/", origin=origin, websocket=True)
        assert status == 403 and b"not this server's own" in body, (origin, status)


HOSTS = {  # Host value -> loopback?
    "127.0.0.1": True, "127.0.0.1:7000": True, "localhost": True, "LOCALHOST:1": True, "[::1]": True,
    "[::1]:65535": True, " localhost:7000 ": True,
    None: False, "": False, "127.0.0.1:0": False, "127.0.0.1:65536": False, "127.0.0.1:": False, "::1": False,
    "[::1": False, "localhost.": False, "localhost.localdomain": False, "127.0.0.2": False, "attacker.example": False,
    "user@localhost": False, "localhost:7000/x": False, "localhost:7000:7001": False, "[0:0:0:0:0:0:0:1]": False,
}


@pytest.mark.parametrize("host", list(HOSTS))
def test_is_loopback_host_accepts_exactly_the_three_names(host):
    assert security.is_loopback_host(host) is HOSTS[host]


ORIGINS = {  # (Origin, Host) -> same origin?
    ("http://127.0.0.1:7000", "127.0.0.1:7000"): True, ("http://localhost:7000/", "localhost:7000"): True,
    ("http://LOCALHOST", "localhost:80"): True, ("http://[::1]:7000", "[::1]:7000"): True,
    ("http://localhost:7000", "127.0.0.1:7000"): False, ("http://127.0.0.1:7001", "127.0.0.1:7000"): False,
    ("https://127.0.0.1:7000", "127.0.0.1:7000"): False, ("null", "127.0.0.1:7000"): False,
    ("http://127.0.0.1:7000", None): False, (None, "127.0.0.1:7000"): False,
    ("http://127.0.0.1:7000@attacker.example", "127.0.0.1:7000"): False, ("127.0.0.1:7000", "127.0.0.1:7000"): False,
}


@pytest.mark.parametrize("origin, host", list(ORIGINS))
def test_is_same_origin_compares_scheme_host_and_port(origin, host):
    assert security.is_same_origin(origin, host) is ORIGINS[origin, host]


def test_refusal_says_why_and_is_none_for_a_local_same_origin_request():
    assert security.refusal("127.0.0.1:7000", None) is None
    assert security.refusal("localhost:7000", "http://localhost:7000") is None
    assert "loopback" in security.refusal("attacker.example:7000", "http://attacker.example:7000")
    assert "Origin" in security.refusal("127.0.0.1:7000", "http://attacker.example")
