"""The transform of one Denavit–Hartenberg row, in both conventions (chapter §3.7, Eq. 3.162).

* ``"standard"`` (the chapter's): ``H = Rz(θ) Tz(d) Tx(a) Rx(α)``;
* ``"modified"`` (Craig's): ``H = Rx(α) Tx(a) Rz(θ) Tz(d)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_choice

CONVENTIONS = ("standard", "modified")


def dh_transform(
    a: ArrayLike, alpha: ArrayLike, d: ArrayLike, theta: ArrayLike, convention: str = "standard"
) -> NDArray[np.float64]:
    """The 4×4 transform of one Denavit–Hartenberg row.

    ``"standard"`` is chapter Eq. 3.162, ``Rz(θ) Tz(d) Tx(a) Rx(α)``; ``"modified"`` is Craig's
    ``Rx(α) Tx(a) Rz(θ) Tz(d)``.

    Parameters
    ----------
    a : float or array_like, shape (N,)
        Link length [m].
    alpha : float or array_like, shape (N,)
        Link twist [rad].
    d : float or array_like, shape (N,)
        Link offset [m].
    theta : float or array_like, shape (N,)
        Joint angle [rad].
    convention : {"standard", "modified"}, default "standard"
        The convention of the row.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        The transform, the four parameters broadcast together.

    Raises
    ------
    KinematicsError
        If ``convention`` is not one of the choices, or a parameter is not finite or the batch sizes differ.

    Examples
    --------
    >>> dh_transform(1.0, 0.0, 0.0, np.pi / 2).round(12)[:2] + 0.0  # a 1 m link turned by 90°
    array([[ 0., -1.,  0.,  0.],
           [ 1.,  0.,  0.,  1.]])
    """
    check_choice(convention, "convention", CONVENTIONS)
    values = [check_array(v, n, (), batch=True) for v, n in ((a, "a"), (alpha, "alpha"), (d, "d"), (theta, "theta"))]
    try:
        a, alpha, d, theta = np.broadcast_arrays(*values)
    except ValueError:
        shapes = ", ".join(f"{n} {v.shape}" for n, v in zip(("a", "alpha", "d", "theta"), values, strict=True))
        raise KinematicsError(f"a, alpha, d and theta must have matching batch sizes; got {shapes}") from None
    return dh_rows_transform(a, alpha, d, theta, convention)


def dh_rows_transform(
    a: NDArray[np.float64],
    alpha: NDArray[np.float64],
    d: NDArray[np.float64],
    theta: NDArray[np.float64],
    convention: str,
) -> NDArray[np.float64]:
    """The transforms of :func:`dh_transform` for validated parameters.

    Parameters
    ----------
    a, alpha, d, theta : ndarray
        The row parameters [m, rad, m, rad], already validated and broadcast to one shape.
    convention : {"standard", "modified"}
        The convention of the rows.

    Returns
    -------
    ndarray, shape (..., 4, 4)
        One transform per entry.
    """
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    H = np.zeros((*np.shape(theta), 4, 4))
    if convention == "standard":
        H[..., 0, :] = np.stack([ct, -st * ca, st * sa, a * ct], axis=-1)
        H[..., 1, :] = np.stack([st, ct * ca, -ct * sa, a * st], axis=-1)
        H[..., 2, 1], H[..., 2, 2], H[..., 2, 3] = sa, ca, d
    else:
        H[..., 0, :] = np.stack([ct, -st, np.zeros_like(ct), a], axis=-1)
        H[..., 1, :] = np.stack([st * ca, ct * ca, -sa, -sa * d], axis=-1)
        H[..., 2, :] = np.stack([st * sa, ct * sa, ca, ca * d], axis=-1)
    H[..., 3, 3] = 1.0
    return H
