"""The instantaneous centre of rotation of a set of wheels (chapter §3.2.2, Eqs. 3.19–3.24).

A wheel that does not slip can only turn about a point on the line through its contact
point p_i along its axle direction y_i (Fig. 3.6a): the points p_i − t_i y_i. All wheels
share a centre when there are t_1 … t_n with p_1 − t_1 y_1 = p_i − t_i y_i for every i,
that is A t = b with (Eqs. 3.19–3.20)

    rows 2i−3, 2i−2 of A:  t_1 y_1 − t_i y_i,      b:  p_1 − p_i      (i = 2 … n).

The least-squares solution t = A⁺ b (Eqs. 3.21–3.24) solves it exactly when the lines meet
in one point; otherwise the residual A t − b is not zero and the wheels fight each other.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_scalar

CONSISTENCY_TOL = 1e-9
"""Largest ``|A t − b|``, relative to ``|b|``, of a consistent set of wheels (relative only: a layout drawn to
any scale is consistent or not alike)."""


@dataclass(frozen=True)
class ICRResult:
    """Result of :func:`instantaneous_center`: the solution of chapter equations 3.19–3.24.

    Parallel axles have no finite centre: a pair on one line (a shared axle, chapter figure 3.6d) is
    consistent — every point of the line is a centre and the minimum-norm t picks one — while distinct
    parallel lines (the cart of figure 3.6c) are inconsistent, although the body can still translate (a
    rotation about a point at infinity).

    Parameters
    ----------
    t : ndarray, shape (n,)
        The line parameters of Eq. 3.24, in units of each ``|y_i|``.
    residual : ndarray, shape (2(n−1),)
        ``A t − b`` [m], zero when consistent.
    consistent : bool
        Whether one centre serves every wheel.
    center : ndarray, shape (2,) or None
        That centre ``p_1 − t_1 y_1`` [m], or None when inconsistent.
    """

    t: NDArray[np.float64]
    residual: NDArray[np.float64]
    consistent: bool
    center: NDArray[np.float64] | None


def icr_system(positions: ArrayLike, y_axes: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The linear system ``A t = b`` of chapter equations 3.19–3.20 for the common centre of n wheels.

    Parameters
    ----------
    positions : array_like, shape (n, 2)
        Wheel contact points ``p_i`` [m], n >= 2.
    y_axes : array_like, shape (n, 2)
        Axle directions ``y_i``, non-zero.

    Returns
    -------
    A : ndarray, shape (2(n−1), n)
        Rows ``2i−3, 2i−2``: ``t_1 y_1 − t_i y_i`` (i = 2 … n).
    b : ndarray, shape (2(n−1),)
        ``p_1 − p_i`` [m].

    Raises
    ------
    KinematicsError
        If there are fewer than 2 wheels, the shapes differ, or an axle direction is zero.
    """
    p = check_array(positions, "positions", (None, 2), batch=False)
    y = check_array(y_axes, "y_axes", (len(p), 2), batch=False)
    if len(p) < 2:
        raise KinematicsError(f"positions must hold at least 2 wheels (an (n, 2) array, n >= 2); got {len(p)}")
    zero = ~y.any(axis=1)  # exactly zero: a norm would underflow to 0 for a short direction such as (1e-200, 0)
    if zero.any():
        raise KinematicsError(
            f"y_axes must be non-zero directions; got {y[zero][0].tolist()} for wheel {int(np.argmax(zero)) + 1}"
        )
    n = len(p)
    A = np.zeros((2 * (n - 1), n))
    A[:, 0] = np.tile(y[0], n - 1)
    for i in range(1, n):
        A[2 * i - 2 : 2 * i, i] = -y[i]
    b = (p[0] - p[1:]).reshape(-1)
    return A, b


def instantaneous_center(positions: ArrayLike, y_axes: ArrayLike, tol: float = CONSISTENCY_TOL) -> ICRResult:
    """The common centre of rotation of n wheels, by the pseudoinverse of chapter equations 3.19–3.24.

    Solves ``A t = b`` (:func:`icr_system`) in the least-squares sense (``numpy.linalg.lstsq``), with the
    residual ``A t − b`` and the centre ``p_1 − t_1 y_1`` when the residual vanishes. The y-axes need not be
    unit vectors (t scales with them).

    Parameters
    ----------
    positions : array_like, shape (n, 2)
        Wheel contact points [m].
    y_axes : array_like, shape (n, 2)
        Axle directions.
    tol : float, default 1e-9
        Largest ``|A t − b|`` relative to ``|b|`` of a consistent set (``CONSISTENCY_TOL``), at every scale.

    Returns
    -------
    ICRResult
        ``t``, ``residual``, ``consistent`` and ``center``.

    Raises
    ------
    KinematicsError
        If the arguments are invalid (see :func:`icr_system`) or ``tol`` is negative.
    """
    A, b = icr_system(positions, y_axes)
    tol = check_scalar(tol, "tol", nonnegative=True)
    # lstsq of float64 A and b is float64; numpy's stubs only promise `floating`
    t = cast("NDArray[np.float64]", np.linalg.lstsq(A, b, rcond=None)[0])
    residual = A @ t - b
    consistent = bool(np.linalg.norm(residual) <= tol * float(np.linalg.norm(b)))
    p0, y0 = np.asarray(positions, dtype=float)[0], np.asarray(y_axes, dtype=float)[0]
    return ICRResult(t, residual, consistent, p0 - t[0] * y0 if consistent else None)
