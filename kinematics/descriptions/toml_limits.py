"""Limits a description file (TOML) must respect before it is parsed, and the check of its numbers after.

The standard library's parser has no limits of its own: 100,000 nested ``[`` exhaust Python's
recursion, a 39 KiB file holding one dotted key of 20,000 parts takes 1.6 GB (each part of a
key keeps a copy of the key up to it), and integers have any number of digits. :func:`check_structure`
scans the text once, outside strings and comments, and refuses nesting of brackets and braces
deeper than :data:`MAX_NESTING` and dotted keys of more than :data:`MAX_KEY_PARTS` parts;
:func:`check_numbers` refuses integers that TOML's 64-bit integers cannot hold.
"""

from __future__ import annotations

import functools
import re
from typing import Any

from ..errors import KinematicsError

MAX_TOML_BYTES = 2**20
"""Largest description file accepted [bytes] (the shipped ones have a few KiB)."""
MAX_NESTING = 32
"""Deepest nesting of arrays and inline tables (``[`` and ``{``) accepted; descriptions need 2."""
MAX_KEY_PARTS = 32
"""Most parts of one dotted key or table header (``a.b.c`` has 3); descriptions need 1."""
INT_RANGE = (-(2**63), 2**63 - 1)
"""TOML's integers: 64-bit signed (the standard says a parser must refuse what it cannot hold exactly)."""

_TOKEN_PATTERN = (
    r'''(?P<string>"""(?:[^\\"]|\\.|"(?!""))*"{3,5}   # multi-line basic string (with up to 2 quotes at its end)
        |\'\'\'(?:[^']|'(?!''))*'{3,5}                  # multi-line literal string
        |"(?:[^"\\\n]|\\.)*"?                          # basic string (an unclosed one ends at the line)
        |'[^'\n]*'?)                                   # literal string
       |(?P<comment>\#[^\n]*)
       |(?P<open>[\[{])
       |(?P<close>[\]}])
       |(?P<separator>[=,\n])
       |(?P<dot>\.)'''
)


def check_structure(text: str, where: str) -> None:
    """Refuse TOML text that nests too deep or has a dotted key of too many parts, before it is parsed.

    Outside strings and comments, a value holds at most one dot (``1.5``, ``07:32:00.25``), so the dots
    between two separators (``=``, ``,``, a bracket, a line end) count the parts of a dotted key.

    Parameters
    ----------
    text : str
        The TOML text.
    where : str
        The file's name in messages.

    Raises
    ------
    KinematicsError
        If arrays or inline tables nest deeper than ``MAX_NESTING`` or a key has more than ``MAX_KEY_PARTS``
        parts (naming the line).
    """
    depth = dots = 0
    for match in _token().finditer(text):
        kind = match.lastgroup
        if kind == "dot":
            dots += 1
            if dots >= MAX_KEY_PARTS:
                raise KinematicsError(f"{where}: a dotted key or table name has more than {MAX_KEY_PARTS} parts "
                                      f"(line {_line(text, match.start())})")
        elif kind in ("open", "close", "separator"):
            dots = 0
            if kind == "open":
                depth += 1
                if depth > MAX_NESTING:
                    raise KinematicsError(f"{where}: arrays or inline tables nest more than {MAX_NESTING} deep "
                                          f"(line {_line(text, match.start())})")
            elif kind == "close":
                depth = max(depth - 1, 0)


def check_numbers(data: Any, where: str, key: str = "") -> None:
    """Refuse an integer of parsed TOML that a 64-bit TOML integer cannot hold.

    Parameters
    ----------
    data : object
        The parsed TOML (dicts, lists and values), searched recursively.
    where : str
        The file's name in messages.
    key : str, default ""
        The key of ``data`` (for the recursion).

    Raises
    ------
    KinematicsError
        Naming the key of the first such integer.
    """
    if isinstance(data, dict):
        for name, value in data.items():
            check_numbers(value, where, f"{key}.{name}" if key else str(name))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            check_numbers(value, where, f"{key}[{i}]")
    elif isinstance(data, int) and not isinstance(data, bool) and not INT_RANGE[0] <= data <= INT_RANGE[1]:
        raise KinematicsError(f"{where}: {key or 'a value'} is an integer of {data.bit_length()} bits; TOML "
                              "integers are 64-bit (from -2**63 to 2**63 - 1)")


@functools.cache
def _token() -> re.Pattern[str]:
    """The scanner's pattern, compiled on first use (``import kinematics`` stays light)."""
    return re.compile(_TOKEN_PATTERN, re.VERBOSE | re.DOTALL)


def _line(text: str, index: int) -> int:
    return text.count("\n", 0, index) + 1
