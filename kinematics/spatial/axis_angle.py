"""Axis-angle pairs and rotation vectors (chapter §3.3.3, Eqs. 3.86–3.89).

A rotation by ``θ`` about the unit axis ``k``; the rotation vector is ``v = θ k``,
whose length is the angle and whose direction is the axis. Batch inputs:
``axis (N, 3)``, ``angle (N,)``, ``R (N, 3, 3)``, ``rotvec (N, 3)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._layout import Entry, chunks, vector_norm
from ..validation import check_array, check_axis_angle, check_rotation
from .quaternions import rotation_to_quat, unit_quat_to_axis_angle


def axis_angle_to_matrix(axis: ArrayLike, angle: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix of a rotation by ``angle`` about ``axis``.

    Parameters
    ----------
    axis : array_like, shape (3,) or (N, 3)
        Rotation axis; normalised here.
    angle : float or array_like, shape (N,)
        Rotation angle [rad], right-handed about ``axis``.

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The rotation matrix by Rodrigues' formula, chapter Eq. 3.86 (batch shapes of ``axis`` and ``angle``
        broadcast).

    Raises
    ------
    KinematicsError
        If ``axis`` is zero, or an argument is not finite or of a wrong shape.
    """
    k, theta = check_axis_angle(axis, angle)
    return _rodrigues(k, theta)


def _rodrigues(k: NDArray[np.float64], theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """Eq. 3.86 for unit axes ``(3,)`` or ``(N, 3)`` and angles ``()`` or ``(N,)``."""
    if k.ndim == 1:
        kx, ky, kz = k
        return _rodrigues_entries(kx, ky, kz, np.cos(theta), np.sin(theta))
    R = np.empty((len(k), 3, 3))
    for part in chunks(len(k)):
        c, s = np.cos(theta[part]), np.sin(theta[part])
        kx, ky, kz = k[part].T
        R[part] = _rodrigues_entries(kx, ky, kz, c, s).transpose(2, 0, 1)
    return R


def _rodrigues_entries(kx: Entry, ky: Entry, kz: Entry, c: Entry, s: Entry) -> NDArray[np.float64]:
    """``cos θ I + sin θ [k]× + (1 − cos θ) k kᵀ`` on numbers or arrays of length M: ``(3, 3)`` or ``(3, 3, M)``."""
    v = 1.0 - c
    # adding c · 0 (the off-diagonal of cos θ I) gives zero entries the sign of the three-term sum
    zero = c * 0.0
    sx, sy, sz = s * kx, s * ky, s * kz
    xy, xz, yz = v * (kx * ky) + zero, v * (kx * kz) + zero, v * (ky * kz) + zero
    return np.array(
        [
            [c + v * (kx * kx), xy - sz, xz + sy],
            [xy + sz, c + v * (ky * ky), yz - sx],
            [xz - sy, yz + sx, c + v * (kz * kz)],
        ]
    )


def matrix_to_axis_angle(R: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Axis and angle of a rotation matrix, the angle in [0, π].

    Eqs. 3.88–3.89 lose accuracy near 0 and divide by zero at 0 and π; going through the quaternion
    (Shepperd's method) is exact there.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3)
        Rotation matrix (orthonormal with det +1 within 1e-6).

    Returns
    -------
    axis : ndarray, shape (3,) or (N, 3)
        Unit axis; ``[0, 0, 1]`` for the angle 0. At ``θ = π``, where ``±k`` describe the same rotation,
        the axis whose first non-zero component is positive.
    angle : ndarray, shape () or (N,)
        Rotation angle [rad] in [0, π].

    Raises
    ------
    KinematicsError
        If ``R`` is not a rotation matrix.
    """
    return unit_quat_to_axis_angle(rotation_to_quat(check_rotation(R)))


def rotvec_to_matrix(rotvec: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix of a rotation vector ``v = θ k``; ``v = 0`` is the identity.

    Parameters
    ----------
    rotvec : array_like, shape (3,) or (N, 3)
        Rotation vector [rad]: its length is the angle, its direction the axis (§3.3.3).

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The rotation matrix (chapter Eq. 3.86).

    Raises
    ------
    KinematicsError
        If ``rotvec`` is not finite or of a wrong shape.
    """
    v = check_array(rotvec, "rotvec", (3,))
    theta = vector_norm(v)
    k = np.where((theta == 0.0)[..., None], [0.0, 0.0, 1.0], v / np.where(theta == 0.0, 1.0, theta)[..., None])
    return _rodrigues(k, theta)


def matrix_to_rotvec(R: ArrayLike) -> NDArray[np.float64]:
    """Rotation vector ``θ k`` of a rotation matrix, with ``θ`` in [0, π].

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3)
        Rotation matrix (orthonormal with det +1 within 1e-6).

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        The rotation vector [rad] (axis and angle as :func:`matrix_to_axis_angle` gives them).

    Raises
    ------
    KinematicsError
        If ``R`` is not a rotation matrix.
    """
    axis, angle = matrix_to_axis_angle(R)
    return axis * angle[..., None]
