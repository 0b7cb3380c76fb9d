"""Hypothesis strategies for the input the package reads from outside (tests/test_fuzz.py, issue 18): description
files (TOML), mesh files, and the Host / Origin headers a browser sends to a local server.

Header values are drawn from their parts (a name, a port, decorations), each part carrying whether it keeps the
value loopback or same-origin, so the expected verdict comes from the drawing and not from parsing the text.
"""

from __future__ import annotations

import struct
from pathlib import Path

from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parent.parent
DESCRIPTIONS = sorted(p.name for p in (ROOT / "robots").glob("*.toml"))

# -- description files -----------------------------------------------------------------------------

HOSTILE_PATHS = ["/dev/zero", "/etc/passwd", "../../../../etc/passwd", "~/x.toml", "/proc/self/environ", "",
                 "a\x00b.toml", "robots/../../x.toml", "./" * 200 + "x.toml", "x" * 5000 + ".toml", "/",
                 "diff_drive_base.toml/..", "..", "/tmp"]
HOSTILE_VALUES = ["9" * 400, "-" + "9" * 30, str(2**63), str(2**64), "nan", "+inf", "-inf", "1e400", "1e-400",
                  "0x7fffffffffffffff", "0o777", "0b1", "1979-05-27T07:32:00Z", "true", '"x"', "[]", "{}",
                  "[" * 40 + "]" * 40, "{a = " * 40 + "1" + "}" * 40, '"' + "y" * 10_000 + '"', "1e308", "-0.0",
                  '"""multi\nline"""', "'''literal'''"]
HOSTILE_LINES = ["[" * 200, "]" * 200, "a" + ".a" * 100 + " = 1", "[" + ".".join(["t"] * 50) + "]",
                 "[[links]]", "[[wheels]]", "kind = 3", "\x00", "\ufeff", "# " + "c" * 10_000, '"k" = 1',
                 "key = ", "= 1", "[arm]", "[base]", "links = []", "wheels = [{}]"]


@st.composite
def mutated_descriptions(draw) -> tuple[str, list[str], bytes]:
    """(shipped file, mutations, the mutated bytes): a robots/*.toml file with lines replaced, values swapped for
    hostile ones, referenced paths made hostile, lines inserted or the text cut."""
    name = draw(st.sampled_from(DESCRIPTIONS))
    lines = (ROOT / "robots" / name).read_text(encoding="utf-8").splitlines()
    mutations: list[str] = []
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["value", "path", "insert", "delete", "cut", "bytes", "duplicate"]))
        k = draw(st.integers(0, max(len(lines) - 1, 0)))
        if kind == "value" and lines and "=" in lines[k]:
            key = lines[k].split("=", 1)[0]
            lines[k] = f"{key}= {draw(st.sampled_from(HOSTILE_VALUES))}"
        elif kind == "path":
            lines = [f'{line.split("=", 1)[0]}= "{draw(st.sampled_from(HOSTILE_PATHS))}"'
                     if line.split("=", 1)[0].strip() in ("base", "description") and "toml" in line else line
                     for line in lines]
        elif kind == "insert":
            lines.insert(k, draw(st.one_of(st.sampled_from(HOSTILE_LINES), st.text(max_size=40))))
        elif kind == "delete" and lines:
            del lines[k]
        elif kind == "duplicate" and lines:
            lines.insert(k, lines[k])
        elif kind == "cut":
            lines = lines[:k]
        mutations.append(kind)
    text = "\n".join(lines) + "\n"
    data = text.encode("utf-8", errors="surrogatepass")
    if "bytes" in mutations:
        at = draw(st.integers(0, len(data)))
        data = data[:at] + draw(st.binary(min_size=1, max_size=16)) + data[at:]
    return name, mutations, data


# -- mesh files ----------------------------------------------------------------------------------------

TRIANGLE_STL = (b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                b"endloop\nendfacet\nendsolid t\n")
ENCODINGS = ["utf-8", "latin-1", "utf-16", "cp1252", "ascii", "x-nonexistent", "UTF-8", "shift_jis", "utf-32"]


def _binary_stl(triangles: int, declared: int) -> bytes:
    body = b"".join(struct.pack("<12fH", *([0.0] * 12), 0) for _ in range(triangles))
    return b"header".ljust(80, b" ") + struct.pack("<I", declared) + body


@st.composite
def mesh_files(draw) -> tuple[str, bytes]:
    """(suffix, contents) of a mesh file: valid ones, broken ones and noise, for .stl, .dae and .obj."""
    suffix = draw(st.sampled_from([".stl", ".dae", ".obj", ".STL", ".ply"]))
    kind = draw(st.sampled_from(["noise", "valid", "truncated", "declared", "text"]))
    if kind == "noise":
        return suffix, draw(st.binary(max_size=600))
    if kind == "text":
        return suffix, draw(st.text(max_size=200)).encode(draw(st.sampled_from(["utf-8", "utf-16"])))
    if suffix.lower() == ".stl":
        n = draw(st.integers(0, 5))
        declared = n if kind == "valid" else draw(st.integers(0, 2**32 - 1))
        data = _binary_stl(n, declared) if draw(st.booleans()) else TRIANGLE_STL
        if kind == "truncated":
            data = data[:draw(st.integers(0, len(data)))]
        return suffix, data
    if suffix == ".dae":
        encoding = draw(st.sampled_from(ENCODINGS))
        comment = draw(st.text(max_size=30))
        text = (f'<?xml version="1.0" encoding="{encoding}"?><COLLADA version="1.4.1"><asset><contributor>'
                f"{comment}</contributor></asset></COLLADA>")
        real = encoding if kind == "valid" else draw(st.sampled_from(["utf-8", "latin-1", "utf-16"]))
        try:
            data = text.encode(real)
        except (LookupError, UnicodeEncodeError):
            data = text.encode("utf-8", errors="replace")
        if kind == "truncated":
            data = data[:draw(st.integers(0, len(data)))]
        return suffix, data
    text = "# " + draw(st.text(max_size=30)) + "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
    data = text.encode(draw(st.sampled_from(["utf-8", "latin-1", "utf-16"])), errors="replace")
    if kind in ("truncated", "declared"):
        at = draw(st.integers(0, len(data)))
        data = data[:at] + draw(st.binary(min_size=1, max_size=8)) + data[at:]
    return suffix, data


# -- Host and Origin headers -----------------------------------------------------------------------------

LOOPBACK_NAMES = ["127.0.0.1", "localhost", "LOCALHOST", "LocalHost", "[::1]"]
OTHER_NAMES = ["attacker.example", "127.0.0.1.attacker.example", "localhost.attacker.example", "localhost.",
               "127.1", "127.0.0.2", "0.0.0.0", "0x7f000001", "2130706433", "[::ffff:127.0.0.1]", "[0:0:0:0:0:0:0:1]",
               "::1", "[::1", "xn--lcalhost-v2a", "local host", "local\thost", "", "evil.com#localhost", "[::2]"]
"""(Whitespace around a value is no part of it, RFC 9110 §5.5: "localhost\t" is "localhost".)"""


@st.composite
def host_headers(draw) -> tuple[str | None, bool, tuple[str, str]]:
    """(Host value or None, loopback?, (lower-cased name, port or "80")) drawn from its parts."""
    if draw(st.integers(0, 9)) == 0:
        return None, False, ("", "")
    loopback = draw(st.booleans())
    name = draw(st.sampled_from(LOOPBACK_NAMES if loopback else OTHER_NAMES))
    port_kind = draw(st.sampled_from(["none", "valid", "valid", "zero", "big", "empty", "letters", "double"]))
    port = str(draw(st.integers(1, 65535)))
    suffix = {"none": "", "valid": f":{port}", "zero": ":0", "big": f":{draw(st.integers(65536, 10**7))}",
              "empty": ":", "letters": ":http", "double": f":{port}:{port}"}[port_kind]
    decoration = draw(st.sampled_from(["", "", "", "user@", "path", "space"]))
    value = name + suffix
    if decoration == "user@":
        value = "user@" + value
    elif decoration == "path":
        value += "/x"
    elif decoration == "space":
        value = f" {value} "  # surrounding whitespace is not part of a header value
    ok = loopback and port_kind in ("none", "valid") and decoration in ("", "space")
    return value, ok, (name.lower(), port if port_kind == "valid" else "80")


@st.composite
def origin_headers(draw, host: tuple[str, str]) -> tuple[str | None, bool]:
    """(Origin value or None, same origin as ``host``'s (name, port)?) drawn from its parts."""
    if draw(st.integers(0, 4)) == 0:
        return None, True  # no Origin: not a browser's cross-origin request
    name, port = host
    same_name = draw(st.booleans()) and name != ""
    origin_name = name if same_name else draw(st.sampled_from(["attacker.example", "localhost", "127.0.0.1", "[::1]",
                                                              "null-host"]))
    scheme = draw(st.sampled_from(["http", "http", "https", "ws", "file", "HTTP"]))
    same_port = draw(st.booleans())
    origin_port = port if same_port else str(draw(st.integers(1, 65535)))
    value = f"{scheme}://{origin_name}" + ("" if origin_port == "80" and draw(st.booleans()) else f":{origin_port}")
    if draw(st.integers(0, 6)) == 0:
        value = draw(st.sampled_from(["null", "", "http://", "http://[::1", "//localhost"]))
        return value, False
    same = scheme.lower() == "http" and origin_name.lower() == name and origin_port == port
    return value, same
