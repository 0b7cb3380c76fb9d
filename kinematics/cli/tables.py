"""Aligned text tables for the command line: a header row, the first column left-aligned, numbers right-aligned."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def number(value: float, digits: int = 4) -> str:
    """A number with a fixed number of decimals, without a minus sign on a printed zero.

    Parameters
    ----------
    value : float
        The number.
    digits : int, default 4
        Decimals.

    Returns
    -------
    str
        ``value`` with ``digits`` decimals (``-0.00001`` prints as ``0.0000``).
    """
    text = f"{float(value):.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def format_table(rows: list[list[str]], headers: list[str] | None = None, indent: str = "  ") -> str:
    """Rows as text, columns padded to their widest cell: the first left-aligned, the others right-aligned.

    Short rows are padded with empty cells; columns are separated by two spaces and trailing spaces are
    removed.

    Parameters
    ----------
    rows : list of list of str
        The cells, row by row (converted with ``str``).
    headers : list of str, optional
        A header row; None is none.
    indent : str, default "  "
        Written before every line.

    Returns
    -------
    str
        The lines, joined by newlines (no final newline).
    """
    cells = ([list(map(str, headers))] if headers else []) + [list(map(str, row)) for row in rows]
    columns = max(map(len, cells))
    cells = [row + [""] * (columns - len(row)) for row in cells]
    widths = [max(len(row[k]) for row in cells) for k in range(columns)]
    lines = []
    for row in cells:
        first, *rest = row
        padded = [first.ljust(widths[0]), *(c.rjust(w) for c, w in zip(rest, widths[1:], strict=True))]
        lines.append(indent + "  ".join(padded).rstrip())
    return "\n".join(lines)


def format_matrix(
    M: ArrayLike, row_labels: list[str] | None = None, column_labels: list[str] | None = None, digits: int = 4
) -> str:
    """A matrix as a table; without labels, just the aligned numbers.

    Parameters
    ----------
    M : array_like, shape (m, n) or (n,)
        The matrix; a vector is one row.
    row_labels : list of str, optional
        One label per row, in the first column; None leaves it empty.
    column_labels : list of str, optional
        One label per column, as a header row; None is no header.
    digits : int, default 4
        Decimals of every entry.

    Returns
    -------
    str
        The table, every line indented by four spaces.
    """
    M = np.atleast_2d(np.asarray(M, dtype=float))
    labels = row_labels or [""] * len(M)
    rows = [[label, *(number(v, digits) for v in row)] for label, row in zip(labels, M, strict=True)]
    return format_table(rows, ["", *column_labels] if column_labels else None, indent="    ")
