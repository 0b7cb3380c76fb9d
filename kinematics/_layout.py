"""Array layout for the batch conversions.

numpy is fastest on arrays that fit in the processor cache, so conversions of ``(N, 3, 3)``
matrices or ``(N, 4)`` quaternions take the batch in slices of ``CHUNK`` items and work on one
array per matrix entry or quaternion component (a single item mostly goes through the same formulas
on plain numbers). Every step is element by element, so the result does not depend on the slicing.
"""

from __future__ import annotations

from math import sqrt
from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

CHUNK = 8192
"""Items per slice: the temporaries of one slice (a few dozen arrays of 64 kB) stay in cache."""

Entry: TypeAlias = float | NDArray[np.float64]
"""One matrix entry or quaternion component as the formulas take it: a number (a single item) or an
array of length M (that entry of every item of a slice)."""


def chunks(n: int, size: int = CHUNK) -> list[slice]:
    """Consecutive slices of at most ``size`` items covering ``range(n)``."""
    return [slice(start, start + size) for start in range(0, n, size)]


def entries(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(3, 3, M)`` contiguous copy of ``M`` matrices ``R`` ``(M, 3, 3)``: ``e[i, j]`` holds every ``R_ij``."""
    return np.ascontiguousarray(R.transpose(1, 2, 0))


SQUARE_SAFE = (1e-150, 1e150)
"""Norms within which the sum of squares neither overflows nor loses digits to underflow."""


def vector_norm(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Euclidean norm over the last axis, rounded as ``np.linalg.norm`` but faster on short axes; vectors whose
    squares would overflow or underflow (norms outside ``SQUARE_SAFE``) are scaled by their largest entry."""
    low, high = SQUARE_SAFE
    if v.ndim == 1:  # on Python floats (the same operations in the same order: the same rounding), which
        total = 0.0  # overflow to inf and underflow to 0 without a warning
        for x in v.tolist():
            total += x * x
        norm = np.float64(sqrt(total))
        if low <= norm <= high or (norm == 0.0 and not v.any()):
            return norm
        return _scaled_norm(v)
    with np.errstate(over="ignore", under="ignore"):
        squares = v[..., 0] * v[..., 0]
        for i in range(1, v.shape[-1]):
            squares = squares + v[..., i] * v[..., i]
    norm = np.sqrt(squares)
    unsafe = ~((norm >= low) & (norm <= high))  # zero vectors too (cheap: they are rare in a batch)
    if unsafe.any():
        norm[unsafe] = _scaled_norm(v[unsafe])
    return norm


def _scaled_norm(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """The norm over the last axis as ``s ‖v / s‖`` with s the largest ``|entry|`` (0 for a zero vector)."""
    scale = np.abs(v).max(axis=-1)
    safe = np.where(scale > 0.0, scale, 1.0)
    return np.asarray(scale * np.sqrt(np.square(v / safe[..., None]).sum(axis=-1)))


def normalised(v: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``v / |v|`` and ``|v|`` over the last axis (a zero ``v`` gives non-finite entries, without warning)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        if v.ndim == 1:
            norm = vector_norm(v)
            return v / norm, norm
        unit, norm = np.empty_like(v), np.empty(len(v))
        for part in chunks(len(v)):
            norm[part] = vector_norm(v[part])
            for i in range(v.shape[-1]):
                np.divide(v[part, i], norm[part], out=unit[part, i])
    return unit, norm
