"""Homogeneous transforms ``H = [[R, p], [0, 1]]`` (chapter §3.5, Eqs. 3.133–3.138).

``H_B^A`` maps coordinates in frame {B} to frame {A}: ``[P^A; 1] = H_B^A [P^B; 1]``
(Eq. 3.135). Every function accepts a leading batch dimension (``(N, 4, 4)``,
``(N, 3)``); single and batched arguments broadcast against each other.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_batch, check_choice, check_rotation, check_transform

FRAMES = ("current", "fixed")


def make_transform(R: ArrayLike | None = None, p: ArrayLike | None = None) -> NDArray[np.float64]:
    """Homogeneous transform ``[[R, p], [0, 1]]`` from a rotation and a translation.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3), optional
        Rotation matrix (orthonormal with det +1 within 1e-6); None is the identity.
    p : array_like, shape (3,) or (N, 3), optional
        Translation [m]; None is zero.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        The transform of chapter Eq. 3.133 (batch shapes of ``R`` and ``p`` broadcast).

    Raises
    ------
    KinematicsError
        If ``R`` is not a rotation matrix, ``p`` not finite, or the batch sizes differ.
    """
    R = np.eye(3) if R is None else check_rotation(R)
    p = np.zeros(3) if p is None else check_array(p, "p", (3,))
    batch = check_batch(("R", R.shape[:-2]), ("p", p.shape[:-1]))
    H = np.zeros((*batch, 4, 4))
    H[..., :3, :3] = R
    H[..., :3, 3] = p
    H[..., 3, 3] = 1.0
    return H


def invert_transform(H: ArrayLike) -> NDArray[np.float64]:
    """Inverse ``[[Rᵀ, −Rᵀ p], [0, 1]]`` of a homogeneous transform, exact rather than a general inverse.

    Parameters
    ----------
    H : array_like, shape (4, 4) or (N, 4, 4)
        Homogeneous transform(s) ``H_B^A``.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        ``H_A^B = (H_B^A)⁻¹``, chapter Eq. 3.136.

    Raises
    ------
    KinematicsError
        If ``H`` is not a homogeneous transform.
    """
    H = check_transform(H)
    Rt = np.swapaxes(H[..., :3, :3], -1, -2)
    out = np.zeros_like(H)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, H[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


def compose(H: ArrayLike, motion: ArrayLike, frame: str = "current") -> NDArray[np.float64]:
    """Apply ``motion`` to pose ``H`` in the current frame or in the fixed frame.

    Parameters
    ----------
    H : array_like, shape (4, 4), (3, 3) or a batch of them
        A pose (4×4 transform) or an orientation (3×3 rotation).
    motion : array_like
        A motion of the same kind as ``H``.
    frame : {"current", "fixed"}, default "current"
        ``"current"``: ``H · motion``, about the moved axes (chapter Eqs. 3.72, 3.137);
        ``"fixed"``: ``motion · H``, about the fixed axes (Eqs. 3.73, 3.138).

    Returns
    -------
    ndarray
        The composed pose or orientation, of the shape of ``H`` (batches broadcast).

    Raises
    ------
    KinematicsError
        If ``frame`` is not one of the choices, the arguments are not both transforms or both rotations, or
        the batch sizes differ.
    """
    check_choice(frame, "frame", FRAMES)
    H, motion = _same_kind(H, motion)
    check_batch(("H", H.shape[:-2]), ("motion", motion.shape[:-2]))
    return H @ motion if frame == "current" else motion @ H


def _same_kind(H: ArrayLike, motion: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    shape = check_array(H, "H", (None, None)).shape[-2:]
    if shape == (3, 3):
        return check_rotation(H, "H"), check_rotation(motion, "motion")
    if shape == (4, 4):
        return check_transform(H, "H"), check_transform(motion, "motion")
    raise KinematicsError(f"H must be a (3, 3) rotation or a (4, 4) transform; got shape {np.shape(H)}")


def transform_points(H: ArrayLike, points: ArrayLike) -> NDArray[np.float64]:
    """Apply a homogeneous transform to points: ``R p + t``.

    Parameters
    ----------
    H : array_like, shape (4, 4) or (N, 4, 4)
        Homogeneous transform(s) ``H_B^A``.
    points : array_like, shape (3,) or (N, 3)
        Point(s) [m] in frame {B}.

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        The points in frame {A}: homogeneous coordinates with ``w = 1``, chapter Eq. 3.135.

    Raises
    ------
    KinematicsError
        If ``H`` is not a homogeneous transform, ``points`` not finite, or the batch sizes differ.
    """
    H = check_transform(H)
    points = check_array(points, "points", (3,))
    check_batch(("H", H.shape[:-2]), ("points", points.shape[:-1]))
    return np.einsum("...ij,...j->...i", H[..., :3, :3], points) + H[..., :3, 3]


def transform_directions(H: ArrayLike, directions: ArrayLike) -> NDArray[np.float64]:
    """Apply the rotation of a homogeneous transform to directions: ``R d``, untouched by translation.

    Parameters
    ----------
    H : array_like, shape (4, 4) or (N, 4, 4)
        Homogeneous transform(s) ``H_B^A``.
    directions : array_like, shape (3,) or (N, 3)
        Direction(s) in frame {B} (homogeneous coordinates with ``w = 0``).

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        The directions in the axes of frame {A}.

    Raises
    ------
    KinematicsError
        If ``H`` is not a homogeneous transform, ``directions`` not finite, or the batch sizes differ.
    """
    H = check_transform(H)
    directions = check_array(directions, "directions", (3,))
    check_batch(("H", H.shape[:-2]), ("directions", directions.shape[:-1]))
    return np.einsum("...ij,...j->...i", H[..., :3, :3], directions)
