"""Elementary rotations, the rotation-matrix test and the projection onto SO(3) (chapter §3.3.1, Eqs. 3.55–3.57).

A rotation matrix ``R_B^G`` holds the axes of frame {B} written in frame {G} as its
columns (Eq. 3.48). Every function accepts one angle or a 1-D array of N angles and
returns ``(3, 3)`` or ``(N, 3, 3)`` accordingly.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_scalar, rotation_errors

AXES = "XYZ"


def _angles(theta: ArrayLike, name: str = "theta") -> NDArray[np.float64]:
    return check_array(theta, name, (), batch=True)


def axis_rotation(axis: int, theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation about coordinate axis 0 (x), 1 (y) or 2 (z), without validation.

    Parameters
    ----------
    axis : int
        0, 1 or 2.
    theta : ndarray
        Angle(s) [rad] of any shape.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        The elementary rotation(s) of chapter Eqs. 3.55–3.57.
    """
    c, s = np.cos(theta), np.sin(theta)
    R = np.zeros((*np.shape(theta), 3, 3))
    i, j = (axis + 1) % 3, (axis + 2) % 3
    R[..., axis, axis] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., i, j] = -s
    R[..., j, i] = s
    return R


def rot_x(theta: ArrayLike) -> NDArray[np.float64]:
    """Rotation about the x axis by ``theta``.

    Parameters
    ----------
    theta : float or array_like, shape (N,)
        Angle(s) [rad].

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The rotation matrix of chapter Eq. 3.57.

    Raises
    ------
    KinematicsError
        If ``theta`` is not finite or of a wrong shape.
    """
    return axis_rotation(0, _angles(theta))


def rot_y(theta: ArrayLike) -> NDArray[np.float64]:
    """Rotation about the y axis by ``theta``.

    Parameters
    ----------
    theta : float or array_like, shape (N,)
        Angle(s) [rad].

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The rotation matrix of chapter Eq. 3.56.

    Raises
    ------
    KinematicsError
        If ``theta`` is not finite or of a wrong shape.
    """
    return axis_rotation(1, _angles(theta))


def rot_z(theta: ArrayLike) -> NDArray[np.float64]:
    """Rotation about the z axis by ``theta``.

    Parameters
    ----------
    theta : float or array_like, shape (N,)
        Angle(s) [rad].

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The rotation matrix of chapter Eq. 3.55.

    Raises
    ------
    KinematicsError
        If ``theta`` is not finite or of a wrong shape.
    """
    return axis_rotation(2, _angles(theta))


def rot_2d(theta: ArrayLike) -> NDArray[np.float64]:
    """Planar rotation by ``theta``.

    Parameters
    ----------
    theta : float or array_like, shape (N,)
        Angle(s) [rad].

    Returns
    -------
    ndarray, shape (2, 2) or (N, 2, 2)
        The rotation matrix of chapter Eq. 3.103.

    Raises
    ------
    KinematicsError
        If ``theta`` is not finite or of a wrong shape.
    """
    return axis_rotation(2, _angles(theta))[..., :2, :2]


def is_rotation_matrix(R: ArrayLike, tol: float = 1e-9) -> bool | NDArray[np.bool_]:
    """Test whether ``R`` is orthonormal with ``det R = +1``, within ``tol``.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3)
        The matrix or matrices to test.
    tol : float, default 1e-9
        Largest entry of ``|RᵀR − I|`` and largest ``|det R − 1|`` accepted (> 0).

    Returns
    -------
    bool or ndarray of bool, shape (N,)
        True where ``R`` is a rotation; reflections (det −1) and non-orthonormal matrices give False.

    Raises
    ------
    KinematicsError
        If ``R`` is not a finite array of a valid shape, or ``tol`` is not > 0.
    """
    R = check_array(R, "R", (3, 3))
    tol = check_scalar(tol, "tol", positive=True)
    ortho, det = rotation_errors(R)
    result = (ortho <= tol) & (det <= tol)
    return bool(result) if isinstance(result, np.bool_) else result  # one matrix gives a numpy bool


def skew(v: ArrayLike) -> NDArray[np.float64]:
    """The cross-product matrix ``[v]×``, with ``[v]× w = v × w``.

    Parameters
    ----------
    v : array_like, shape (3,) or (N, 3)
        The vector(s).

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The skew-symmetric matrix ``[[0, −v_z, v_y], [v_z, 0, −v_x], [−v_y, v_x, 0]]``.

    Raises
    ------
    KinematicsError
        If ``v`` is not finite or of a wrong shape.
    """
    v = check_array(v, "v", (3,))
    S = np.zeros((*v.shape[:-1], 3, 3))
    S[..., 0, 1], S[..., 0, 2] = -v[..., 2], v[..., 1]
    S[..., 1, 0], S[..., 1, 2] = v[..., 2], -v[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -v[..., 1], v[..., 0]
    return S


PROJECTION_GAP = 1e-12
""":func:`project_to_rotation` refuses a matrix whose nearest rotation is not unique to within this
fraction of its largest singular value (``σ2 + sign(det M) σ3 <= PROJECTION_GAP σ1``)."""


def project_to_rotation(M: ArrayLike) -> NDArray[np.float64]:
    """The rotation nearest to a 3×3 matrix in the Frobenius norm.

    For a matrix that has drifted from a rotation (a long product of rotations in finite precision,
    a noisy estimate): with ``M = U Σ Vᵀ`` (SVD) the answer is ``U diag(1, 1, d) Vᵀ``, ``d = det(U Vᵀ)``,
    so that ``det = +1`` even when ``det M < 0`` (a reflection is never returned). A rotation is
    returned as it is, to rounding.

    Parameters
    ----------
    M : array_like, shape (3, 3) or (N, 3, 3)
        The matrix or matrices.

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The nearest rotation(s).

    Raises
    ------
    KinematicsError
        If the nearest rotation is not unique, ``σ2 + d σ3 <= PROJECTION_GAP σ1`` (rank below 2, or a
        reflection with two equal smallest singular values such as ``−I``), or ``M`` is not finite.

    Examples
    --------
    >>> M = rot_z(0.3) + 1e-3 * np.arange(9.0).reshape(3, 3)        # drifted off SO(3)
    >>> R = project_to_rotation(M)
    >>> bool(is_rotation_matrix(R)), bool(np.abs(R - M).max() < 1e-2)
    (True, True)
    """
    M = check_array(M, "M", (3, 3))
    U, s, Vt = np.linalg.svd(M)
    d = np.sign(np.linalg.det(U @ Vt))
    gap = s[..., 1] + d * s[..., 2]
    bad = ~(gap > PROJECTION_GAP * s[..., 0])
    if bad.any():
        where = f" (matrix {int(np.argmax(bad))})" if bad.ndim else ""
        raise KinematicsError(
            f"M must have a unique nearest rotation{where}: rank at least 2, and not a reflection whose two "
            f"smallest singular values are equal; got singular values {np.asarray(s).reshape(-1, 3)[np.argmax(bad)]}"
        )
    U[..., :, 2] *= d[..., None]
    return U @ Vt
