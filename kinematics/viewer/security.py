"""Who may talk to the package's servers: the loopback Host rule and the same-origin websocket rule.

Every server of the package (the meshcat viewer, the teach page) binds 127.0.0.1 only. That keeps
other machines out, but not a web page in the user's own browser: by DNS rebinding a foreign
page can make ``evil.example`` resolve to 127.0.0.1 and read our answers, and any page may open
a websocket to 127.0.0.1. Two checks close both doors:

* :func:`is_loopback_host` — answer only requests whose ``Host`` header names the loopback
  interface (``127.0.0.1``, ``localhost``, ``[::1]``), with any port or none, so that ssh and
  VS Code port forwarding (which keep the name but change the port) still work;
* :func:`is_same_origin` — accept a websocket only when its ``Origin`` is the page's own
  (scheme ``http`` or ``https``, the same host and port as the ``Host`` header).

Both are pure functions of header strings (no server library imported), so any server can use them.
"""

from __future__ import annotations

import ipaddress
import re
from urllib.parse import urlsplit

LOOPBACK_NAMES = ("127.0.0.1", "localhost", "[::1]")
"""The host names accepted, as written in a Host header (case-insensitive; IPv6 in brackets)."""

_HOST = re.compile(r"(?P<name>\[[0-9A-Fa-f:.]+\]|[^\[\]:]+)(?::(?P<port>[0-9]{1,5}))?")
_DEFAULT_PORTS = {"http": 80, "https": 443}


def _split_host(host: str) -> tuple[str, int | None] | None:
    """``(name, port)`` of a Host header value ``name[:port]``; None if it is not one."""
    match = _HOST.fullmatch(host)
    if match is None:
        return None
    port = match["port"]
    if port is not None and not 0 < int(port) < 65536:
        return None
    return match["name"], None if port is None else int(port)


def _is_loopback_name(name: str) -> bool:
    if name.lower() == "localhost":
        return True
    try:
        if name.startswith("["):
            return ipaddress.IPv6Address(name[1:-1]) == ipaddress.IPv6Address("::1")
        return ipaddress.IPv4Address(name) == ipaddress.IPv4Address("127.0.0.1")
    except ValueError:
        return False


def is_loopback_host(host: str | None) -> bool:
    """True if the ``Host`` header value ``host`` names the loopback interface, with any port or none.

    Accepted names: ``127.0.0.1``, ``localhost`` (any case) and ``[::1]`` (any spelling of that
    IPv6 address); the port, if any, is 1..65535. Anything else — another name, an empty or
    missing header, ``localhost.``, ``127.0.0.2``, a user part, spaces — is False.

    >>> [is_loopback_host(h) for h in ("127.0.0.1:7000", "localhost", "[::1]:8888", "evil.example:7000")]
    [True, True, True, False]
    """
    if not isinstance(host, str):
        return False
    parts = _split_host(host)
    return parts is not None and _is_loopback_name(parts[0])


def is_same_origin(origin: str | None, host: str | None) -> bool:
    """True if a request's ``Origin`` header ``origin`` is the origin of a page served as ``host``.

    ``host`` is the request's ``Host`` header and must itself be a loopback host
    (:func:`is_loopback_host`). ``origin`` must be ``http://`` or ``https://`` followed by that
    same host and port (names compared without case; a missing port means 80 or 443), with no
    path, query or user part. ``null`` (sandboxed frames, files) and anything malformed are False.

    >>> is_same_origin("http://127.0.0.1:7000", "127.0.0.1:7000")
    True
    >>> is_same_origin("http://evil.example", "127.0.0.1:7000")
    False
    >>> is_same_origin("http://localhost:7000", "127.0.0.1:7000")  # another name: another origin
    False
    """
    if not isinstance(origin, str) or not is_loopback_host(host):
        return False
    assert isinstance(host, str)  # is_loopback_host is False for anything else
    try:
        url = urlsplit(origin)
        origin_port = url.port
    except ValueError:
        return False
    if (url.scheme not in _DEFAULT_PORTS or url.path not in ("", "/") or url.query or url.fragment
            or url.username is not None or url.password is not None or "@" in url.netloc):
        return False
    ours, theirs = _split_host(host), _split_host(url.netloc)
    if ours is None or theirs is None:
        return False
    default = _DEFAULT_PORTS[url.scheme]
    same_name = ours[0].lower() == theirs[0].lower()
    return same_name and (ours[1] or default) == (origin_port or default)
