"""Aligned text tables for the command line: a header row, the first column left-aligned, numbers right-aligned."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def number(value: float, digits: int = 4) -> str:
    """``value`` with ``digits`` decimals, without a minus sign on a printed zero."""
    text = f"{float(value):.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def format_table(rows: list[list[str]], headers: list[str] | None = None, indent: str = "  ") -> str:
    """Columns padded to their widest cell; the first column left-aligned, the others right-aligned."""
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
    """A matrix as a table; without labels, just the aligned numbers."""
    M = np.atleast_2d(np.asarray(M, dtype=float))
    labels = row_labels or [""] * len(M)
    rows = [[label, *(number(v, digits) for v in row)] for label, row in zip(labels, M, strict=True)]
    return format_table(rows, ["", *column_labels] if column_labels else None, indent="    ")
