"""Which HTTP requests a local server of the package answers: loopback Host names, same-origin websockets.

A server bound to 127.0.0.1 is still reachable from any web page the user opens: a page on
``attacker.example`` whose DNS name is re-pointed ("rebound") to 127.0.0.1 sends requests that
reach the server with ``Host: attacker.example:7000``, and, to the browser, its websocket is
same-origin. Every server of the package (the viewer's meshcat server, the teach page) therefore
answers only requests that

* name a loopback host in ``Host``: ``127.0.0.1``, ``localhost`` or ``[::1]``, with any port or none
  (ssh and editor port forwarding present these names, so they keep working), and
* if they carry an ``Origin`` (browsers send one with every websocket and every cross-origin
  request), come from the same origin: ``http://`` and the same host and port as ``Host``.

The rule is plain functions of the two header values, for any server framework::

    reason = refusal(headers.get("Host"), headers.get("Origin"))
    if reason is not None:
        respond(403, reason)

(:func:`kinematics.viewer.server.guard_tornado` applies it to every route of a tornado application.)
"""

from __future__ import annotations

import re

LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "[::1]")
"""The host names a request may give (case-insensitive for ``localhost``), each with any port or none."""
_HOST = re.compile(r"(?P<name>\[[0-9A-Fa-f:.]+\]|[^\[\]:/@\s]+)(?::(?P<port>[0-9]{1,5}))?")
_ORIGIN = re.compile(r"(?P<scheme>[A-Za-z][A-Za-z0-9+.\-]*)://(?P<host>[^/?#\s]+)")
_DEFAULT_PORTS = {"http": "80", "https": "443"}


def parse_host(host: str | None) -> tuple[str, str | None] | None:
    """Split a ``Host`` header value into its host name and port.

    Parameters
    ----------
    host : str or None
        The header value (``"localhost:7000"``, ``"[::1]"``); None when the request has none.

    Returns
    -------
    tuple of (str, str or None), or None
        ``(name, port)``: the name lower-cased (an IPv6 address in its brackets) and the port's digits, None
        when there is no port; None if ``host`` is None or malformed (a port outside 1..65535 included).
    """
    if host is None:
        return None
    match = _HOST.fullmatch(host.strip())
    if match is None or (match["port"] is not None and not 0 < int(match["port"]) < 65536):
        return None
    return match["name"].lower(), match["port"]


def is_loopback_host(host: str | None) -> bool:
    """Whether a ``Host`` header value names a loopback host, with any port or none.

    Parameters
    ----------
    host : str or None
        The header value; None when the request has none.

    Returns
    -------
    bool
        True if its name is ``127.0.0.1``, ``localhost`` (in any case) or ``[::1]``; False for any other
        name, a malformed value or None.
    """
    parsed = parse_host(host)
    return parsed is not None and parsed[0] in LOOPBACK_HOSTS


def is_same_origin(origin: str | None, host: str | None) -> bool:
    """Whether an ``Origin`` header value is the origin of the server a request's ``Host`` names.

    Parameters
    ----------
    origin : str or None
        The ``Origin`` header value (``"http://127.0.0.1:7000"``); None when the request has none.
    host : str or None
        The request's ``Host`` header value.

    Returns
    -------
    bool
        True if ``origin`` is ``http://`` (in any case) and the host name and port of ``host``, a missing
        port counting as 80 and a trailing ``/`` ignored; False otherwise, and when either value is None or
        malformed.
    """
    if origin is None or host is None:
        return False
    match = _ORIGIN.fullmatch(origin.strip().rstrip("/"))
    if match is None or match["scheme"].lower() != "http":
        return False
    mine, theirs = parse_host(host), parse_host(match["host"])
    if mine is None or theirs is None:
        return False
    default = _DEFAULT_PORTS["http"]
    return (mine[0], mine[1] or default) == (theirs[0], theirs[1] or default)


def refusal(host: str | None, origin: str | None) -> str | None:
    """The reason to refuse a request with these ``Host`` and ``Origin`` header values, or None to answer it.

    Parameters
    ----------
    host : str or None
        The ``Host`` header value; None when the request has none (refused).
    origin : str or None
        The ``Origin`` header value; None when the request has none (allowed).

    Returns
    -------
    str or None
        Why the request is refused, for the 403 answer: ``host`` is not a loopback name
        (``is_loopback_host``), or ``origin`` is given and is not the server's own (``is_same_origin``);
        None if the request may be answered.
    """
    if not is_loopback_host(host):
        return (f"Host {host!r:.80} is not a loopback name ({', '.join(LOOPBACK_HOSTS)}, any port): "
                "this server answers only pages loaded from this machine")
    if origin is not None and not is_same_origin(origin, host):
        return f"Origin {origin!r:.80} is not this server's own (http://{host}): cross-origin requests are refused"
    return None
