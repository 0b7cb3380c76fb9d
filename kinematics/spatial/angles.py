"""Angles wrapped into (−π, π]: the package's one rule for "the same angle, the short way round".

``x`` is replaced by ``x − n·2π`` (2π the double nearest it) in ``(−π, π]``, exactly: the C library's
``fmod`` is exact, and the one correction by ±2π that may follow is exact too (Sterbenz's lemma:
its operands lie within a factor of two of each other). So ``π`` stays ``π``, ``−π`` becomes ``π``,
and ``nextafter(π, 4)`` becomes ``−π + 4.4e-16``, the exact remainder. :func:`wrap` is the same rule
on one Python float, for scalar code paths where numpy's call overhead would dominate.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..validation import check_array

TWO_PI = 2.0 * math.pi


def wrap_angle(theta: ArrayLike) -> float | NDArray[np.float64]:
    """Wrap angles into (−π, π], exactly.

    Parameters
    ----------
    theta : float or array_like
        Angle(s) [rad], a number or an array of any shape.

    Returns
    -------
    float or ndarray
        ``theta − n·2π`` in (−π, π]: a float for a number, else an array of the shape of ``theta``.

    Raises
    ------
    KinematicsError
        If ``theta`` is not real, or not finite.

    Examples
    --------
    >>> wrap_angle(3 * np.pi / 2) == -np.pi / 2, wrap_angle(-np.pi) == np.pi
    (True, True)
    """
    if type(theta) is float and math.isfinite(theta):
        return wrap(theta)
    try:
        shape = np.shape(theta)
    except ValueError:  # a ragged list
        shape = (None,)
    angles = check_array(theta, "theta", (None,) * len(shape), batch=False)
    return float(wrap_array(angles)) if angles.ndim == 0 else wrap_array(angles)


def wrap(theta: float) -> float:
    """Wrap one finite angle into (−π, π], as :func:`wrap_angle` does, on a Python float.

    Parameters
    ----------
    theta : float
        A finite angle [rad]; not validated.

    Returns
    -------
    float
        The exact remainder ``theta − n·2π`` in (−π, π] (see the module docstring).
    """
    r = math.fmod(theta, TWO_PI)
    if r > math.pi:
        return r - TWO_PI
    if r <= -math.pi:
        return r + TWO_PI
    return r + 0.0  # −0.0 becomes 0.0


def wrap_array(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """Wrap finite angles into (−π, π], element by element.

    Where every ``|θ| < 3π`` — the angles the solvers produce — ``θ − n·2π`` with ``n = round(θ / 2π)`` is
    exact (``n·2π`` is exact for ``|n| <= 2``, and Sterbenz's lemma applies to the difference) and cheaper than
    ``fmod``; other arrays take ``fmod``. Either way the exact remainder is then moved by ±2π (exactly) off −π,
    and off π where ``θ / 2π`` rounded at ±½.

    Parameters
    ----------
    theta : ndarray
        Angles [rad] of any shape, float64; not validated (NaN stays NaN).

    Returns
    -------
    ndarray
        A new array of the shape of ``theta``, in (−π, π].
    """
    if theta.ndim == 0:
        return np.array(wrap(float(theta)))
    if theta.size == 0:
        return np.array(theta, dtype=np.float64)
    if -3.0 * math.pi < theta.min() and theta.max() < 3.0 * math.pi:  # NaN fails both: fmod
        r = theta * (0.5 / math.pi)
        np.rint(r, out=r)
        r *= -TWO_PI
        r += theta
    else:
        r = np.fmod(theta, TWO_PI)
    r[r > math.pi] -= TWO_PI
    r[r <= -math.pi] += TWO_PI
    r += 0.0  # −0.0 becomes 0.0
    return r
