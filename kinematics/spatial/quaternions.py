"""Unit quaternions ``[w, x, y, z]`` = ``[q0, q1, q2, q3]`` (chapter §3.3.4, Eqs. 3.90–3.102).

The algebra (``quat_multiply``, ``quat_conjugate``, ``quat_inverse``) takes any finite
quaternions and returns the exact algebraic result. Conversions and interpolation take
unit quaternions (norm within 1e-6 of 1, renormalised) and return canonical ones, ``w >= 0``
(for ``w == 0``, the first non-zero component is made positive). A half turn is canonical under
rounding: ``|w| <= HALF_TURN_W`` (an angle within ~2e-15 rad of π, e.g. ``rot_x(-np.pi)``, whose
entries carry sin(−π) ≈ −1.2e-16) counts as ``w = 0``, so ``rot_x(π)`` and ``rot_x(−π)`` give one answer.
Every function accepts a leading batch dimension: ``(4,)`` or ``(N, 4)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._layout import Entry, chunks, entries, vector_norm
from ..errors import KinematicsError
from ..validation import check_array, check_axis_angle, check_batch, check_rotation, check_unit_quaternion

HALF_TURN_W = 4.0 * np.finfo(float).eps
"""A canonical quaternion whose scalar part is at most this in magnitude is a half turn: its w is set to 0."""


def _quat(q: ArrayLike, name: str) -> NDArray[np.float64]:
    return check_array(q, name, (4,))


def quat_multiply(q: ArrayLike, n: ArrayLike) -> NDArray[np.float64]:
    """Hamilton product ``q · n`` of two quaternions ``[w, x, y, z]``.

    ``q_2^0 = q_1^0 · q_2^1`` composes rotations (chapter Eq. 3.99).

    Parameters
    ----------
    q, n : array_like, shape (4,) or (N, 4)
        Quaternions, scalar first; any finite values (not normalised).

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        The exact algebraic product of chapter Eq. 3.98.

    Raises
    ------
    KinematicsError
        If an argument is not finite, of a wrong shape, or the batch sizes differ.
    """
    q, n = _quat(q, "q"), _quat(n, "n")
    check_batch(("q", q.shape[:-1]), ("n", n.shape[:-1]))
    return hamilton(*np.broadcast_arrays(q, n))


def hamilton(q: NDArray[np.float64], n: NDArray[np.float64]) -> NDArray[np.float64]:
    """The Hamilton product of validated quaternions, as in chapter equation 3.98.

    Parameters
    ----------
    q, n : ndarray, shape (..., 4)
        Quaternions ``[w, x, y, z]`` of one shape, already validated.

    Returns
    -------
    ndarray, shape (..., 4)
        ``q · n``.
    """
    q0, q1, q2, q3 = np.moveaxis(q, -1, 0)
    n0, n1, n2, n3 = np.moveaxis(n, -1, 0)
    return np.stack(
        [
            q0 * n0 - q1 * n1 - q2 * n2 - q3 * n3,
            q0 * n1 + q1 * n0 + q2 * n3 - q3 * n2,
            q0 * n2 + q2 * n0 + q3 * n1 - q1 * n3,
            q0 * n3 + q3 * n0 + q1 * n2 - q2 * n1,
        ],
        axis=-1,
    )


def quat_conjugate(q: ArrayLike) -> NDArray[np.float64]:
    """Conjugate ``q* = (q0, −q⃗)`` of a quaternion, with ``q · q* = ‖q‖²``.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Quaternion(s) ``[w, x, y, z]``, any finite values.

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        The conjugate, chapter Eq. 3.100.

    Raises
    ------
    KinematicsError
        If ``q`` is not finite or of a wrong shape.
    """
    return _quat(q, "q") * np.array([1.0, -1.0, -1.0, -1.0])


def quat_inverse(q: ArrayLike) -> NDArray[np.float64]:
    """Inverse ``q⁻¹ = q* / ‖q‖²`` of a quaternion.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Non-zero quaternion(s) ``[w, x, y, z]``.

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        The inverse, chapter Eq. 3.101 (the conjugate for a unit quaternion).

    Raises
    ------
    KinematicsError
        If ``q`` is zero, not finite or of a wrong shape.
    """
    q = _quat(q, "q")
    norm = vector_norm(q)[..., None]
    if (norm == 0.0).any():
        raise KinematicsError("q must be a non-zero quaternion to be inverted; got [0, 0, 0, 0]")
    return q * np.array([1.0, -1.0, -1.0, -1.0]) / norm / norm  # not / ‖q‖²: that overflows from ‖q‖ ~ 1e154


def quat_canonical(q: ArrayLike) -> NDArray[np.float64]:
    """The canonical sign of a unit quaternion: ``±q`` with ``w > 0``.

    When ``w == 0`` (within ``HALF_TURN_W``, a half turn) the first non-zero component is made positive.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Unit quaternion(s) ``[w, x, y, z]`` (norm 1 within 1e-6, renormalised).

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        The canonical unit quaternion(s), the same rotation.

    Raises
    ------
    KinematicsError
        If ``q`` is not a unit quaternion.
    """
    q = check_unit_quaternion(q)
    return _canonical(q)


def _canonical(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """``±q`` (..., 4) with w > 0, or w = 0 (half turns, see HALF_TURN_W) and the first non-zero entry > 0."""
    q = q.copy()
    w = q[..., 0]
    w[np.abs(w) <= HALF_TURN_W] = 0.0
    flip = _lead_negative(w, q[..., 1], q[..., 2], q[..., 3])
    return np.where(flip[..., None], -q, q) + 0.0  # + 0.0: no negative zeros (−0.0 + 0.0 = 0.0)


def _lead_negative(
    w: NDArray[np.float64], x: NDArray[np.float64], y: NDArray[np.float64], z: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """Where the first non-zero of the components ``w, x, y, z`` is negative."""
    return (w < 0.0) | ((w == 0.0) & ((x < 0.0) | ((x == 0.0) & ((y < 0.0) | ((y == 0.0) & (z < 0.0))))))


def quat_rotate(q: ArrayLike, p: ArrayLike) -> NDArray[np.float64]:
    """Rotate point(s) ``p`` by unit quaternion(s) ``q``: the vector part of ``q · (0, p) · q⁻¹``.

    Chapter Eq. 3.102 as printed writes ``[x, y, z, 1]``, which in the scalar-first order of Eq. 3.92
    puts ``x`` in the scalar slot; the pure quaternion ``(0, p)`` is the intended form.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Unit quaternion(s) ``[w, x, y, z]`` (norm 1 within 1e-6).
    p : array_like, shape (3,) or (N, 3)
        Point(s) or vector(s) [m].

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        The rotated point(s), equal to ``quat_to_matrix(q) @ p``.

    Raises
    ------
    KinematicsError
        If ``q`` is not a unit quaternion, ``p`` not finite, or the batch sizes differ.
    """
    q = check_unit_quaternion(q)
    p = check_array(p, "p", (3,))
    check_batch(("q", q.shape[:-1]), ("p", p.shape[:-1]))
    w, v = q[..., :1], q[..., 1:]
    # expanded form of q·(0,p)·q*: p + 2w (v × p) + 2 v × (v × p)
    t = 2.0 * np.cross(v, p)
    return p + w * t + np.cross(v, t)


def quat_to_matrix(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix of a unit quaternion ``[w, x, y, z]``.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Unit quaternion(s) (norm 1 within 1e-6, renormalised).

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The rotation matrix of chapter Eq. 3.97.

    Raises
    ------
    KinematicsError
        If ``q`` is not a unit quaternion.
    """
    return unit_quat_to_matrix(check_unit_quaternion(q))


def unit_quat_to_matrix(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """The rotation matrix of validated unit quaternions, as in chapter equation 3.97.

    Parameters
    ----------
    q : ndarray, shape (4,) or (N, 4)
        Unit quaternions ``[w, x, y, z]``, already validated.

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The rotation matrices.
    """
    if q.ndim == 1:
        return _matrix(*q)
    R = np.empty((len(q), 3, 3))
    for part in chunks(len(q)):
        R[part] = _matrix(*q[part].T).transpose(2, 0, 1)
    return R


def _matrix(w: Entry, x: Entry, y: Entry, z: Entry) -> NDArray[np.float64]:
    """Eq. 3.97 on components that are numbers or arrays of length M: ``(3, 3)`` or ``(3, 3, M)``."""
    ww, xx, yy, zz = w * w, x * x, y * y, z * z
    xy, xz, yz, wx, wy, wz = x * y, x * z, y * z, w * x, w * y, w * z
    R = np.array([[ww + xx, xy - wz, xz + wy], [xy + wz, ww + yy, yz - wx], [xz - wy, yz + wx, ww + zz]])
    R *= 2.0
    for i in range(3):
        R[i, i] -= 1.0
    return R


def matrix_to_quat(R: ArrayLike) -> NDArray[np.float64]:
    """Canonical unit quaternion ``[w, x, y, z]`` of a rotation matrix, exact for every rotation.

    Chapter Eqs. 3.95–3.96 divide by ``4 q0``, which vanishes for half turns. Here the matrix
    ``K = 4 q qᵀ`` is built from sums and differences of the entries of ``R``; its row with the
    largest diagonal entry (Shepperd's choice) is proportional to ``q`` with a factor of at least 1,
    so normalising it is well conditioned everywhere.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3)
        Rotation matrix (orthonormal with det +1 within 1e-6).

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        The canonical quaternion, ``w >= 0``; a half turn to within a few ulp gives ``w = 0`` and a first
        non-zero entry of ``(x, y, z)`` that is positive.

    Raises
    ------
    KinematicsError
        If ``R`` is not a rotation matrix.
    """
    return rotation_to_quat(check_rotation(R))


def rotation_to_quat(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """The quaternion of :func:`matrix_to_quat` for validated rotations.

    Parameters
    ----------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        Rotation matrices, already validated.

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        Canonical unit quaternions ``[w, x, y, z]``.
    """
    flat = R.reshape(-1, 3, 3)
    out = np.empty((len(flat), 4))
    for part in chunks(len(flat)):
        out[part] = _shepperd(entries(flat[part])).T
    return out.reshape((*R.shape[:-2], 4))


def _shepperd(e: NDArray[np.float64]) -> NDArray[np.float64]:
    """Canonical quaternions ``(4, M)`` of the rotations with entries ``e`` ``(3, 3, M)``."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = e
    trace = r00 + r11 + r22
    k01, k02, k03 = r21 - r12, r02 - r20, r10 - r01
    k12, k13, k23 = r01 + r10, r02 + r20, r12 + r21
    K = np.array(
        [
            [1.0 + trace, k01, k02, k03],
            [k01, 1.0 + 2.0 * r00 - trace, k12, k13],
            [k02, k12, 1.0 + 2.0 * r11 - trace, k23],
            [k03, k13, k23, 1.0 + 2.0 * r22 - trace],
        ]
    )
    # Shepperd's row: the one with the largest diagonal entry (the first of equal ones)
    best = np.zeros(len(trace), dtype=np.intp)
    top = K[0, 0].copy()
    for i in range(1, 4):
        larger = K[i, i] > top
        best[larger] = i
        np.maximum(top, K[i, i], out=top)
    q = np.take_along_axis(K, best[None, None, :], axis=0)[0]
    q /= np.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    q[0][np.abs(q[0]) <= HALF_TURN_W] = 0.0
    np.negative(q, out=q, where=_lead_negative(*q))
    return q


def axis_angle_to_quat(axis: ArrayLike, angle: ArrayLike) -> NDArray[np.float64]:
    """Canonical unit quaternion of a rotation by ``angle`` about ``axis``.

    Parameters
    ----------
    axis : array_like, shape (3,) or (N, 3)
        Rotation axis; normalised here.
    angle : float or array_like, shape (N,)
        Rotation angle [rad].

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        ``[cos(θ/2), sin(θ/2) k]`` of chapter Eq. 3.93, made canonical (``w >= 0``).

    Raises
    ------
    KinematicsError
        If ``axis`` is zero, or an argument is not finite or of a wrong shape.
    """
    k, theta = check_axis_angle(axis, angle)
    half = 0.5 * theta[..., None]
    return _canonical(np.concatenate([np.cos(half), np.sin(half) * k], axis=-1))


def quat_to_axis_angle(q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Axis and angle of a unit quaternion, the angle in [0, π].

    Uses ``θ = 2 atan2(‖q⃗‖, |q0|)``, which stays accurate near 0 and π where the arccosine of chapter
    Eq. 3.94 does not.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Unit quaternion(s) ``[w, x, y, z]`` (norm 1 within 1e-6).

    Returns
    -------
    axis : ndarray, shape (3,) or (N, 3)
        Unit axis; ``[0, 0, 1]`` for the angle 0.
    angle : ndarray, shape () or (N,)
        Rotation angle [rad] in [0, π].

    Raises
    ------
    KinematicsError
        If ``q`` is not a unit quaternion.
    """
    return unit_quat_to_axis_angle(_canonical(check_unit_quaternion(q)))


def unit_quat_to_axis_angle(q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Axis and angle of validated canonical unit quaternions.

    Parameters
    ----------
    q : ndarray, shape (4,) or (N, 4)
        Canonical unit quaternions ``[w, x, y, z]`` (``w >= 0``), already validated.

    Returns
    -------
    axis : ndarray, shape (3,) or (N, 3)
        Unit axis; ``[0, 0, 1]`` for the angle 0.
    angle : ndarray, shape () or (N,)
        Rotation angle [rad] in [0, π].
    """
    v = q[..., 1:]
    # scaled by the largest component first: |v|² underflows for angles below ~1e-154 rad
    scale = np.max(np.abs(v), axis=-1)
    zero = scale == 0.0
    u = v / np.where(zero, 1.0, scale)[..., None]
    norm = vector_norm(u)
    angle = 2.0 * np.arctan2(scale * norm, q[..., 0])
    axis = np.where(zero[..., None], [0.0, 0.0, 1.0], u / np.where(zero, 1.0, norm)[..., None])
    return axis, angle


def quat_slerp(q0: ArrayLike, q1: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
    """Spherical linear interpolation from ``q0`` to ``q1`` along the shortest arc.

    The rotation moves at constant angular speed about a fixed axis.

    Parameters
    ----------
    q0, q1 : array_like, shape (4,) or (N, 4)
        Unit quaternions ``[w, x, y, z]`` at ``t = 0`` and ``t = 1`` (norm 1 within 1e-6).
    t : float or array_like, shape (M,)
        Fraction(s) in [0, 1]; ``q0``, ``q1`` and ``t`` broadcast (``(4,)``, ``(4,)`` and ``(M,)`` give ``(M, 4)``).

    Returns
    -------
    ndarray, shape (4,) or (M, 4)
        Canonical unit quaternion(s), ``w >= 0``.

    Raises
    ------
    KinematicsError
        If ``q0`` or ``q1`` is not a unit quaternion, ``t`` lies outside [0, 1], or the batch sizes differ.
    """
    q0 = check_unit_quaternion(q0, "q0")
    q1 = check_unit_quaternion(q1, "q1")
    t = check_array(t, "t", (), batch=True)
    check_batch(("q0", q0.shape[:-1]), ("q1", q1.shape[:-1]), ("t", t.shape))
    if ((t < 0.0) | (t > 1.0)).any():
        raise KinematicsError(f"t must lie in [0, 1]; got {t[(t < 0) | (t > 1)].flat[0]}")
    dot = np.einsum("...i,...i->...", q0, q1)
    q1 = np.where((dot < 0.0)[..., None], -q1, q1)  # shortest arc: q and -q are one rotation
    # half-angle between q0 and q1 on the unit sphere, accurate for nearly equal quaternions
    omega = 2.0 * np.arctan2(np.linalg.norm(q0 - q1, axis=-1), np.linalg.norm(q0 + q1, axis=-1))
    t = t[..., None]
    w = omega[..., None] / np.pi
    # sin((1-t)Ω)/sin Ω written with np.sinc, which is exact at Ω = 0
    a = (1.0 - t) * np.sinc((1.0 - t) * w) / np.sinc(w)
    b = t * np.sinc(t * w) / np.sinc(w)
    q = a * q0 + b * q1
    return _canonical(q / np.linalg.norm(q, axis=-1, keepdims=True))



def quat_angle(q0: ArrayLike, q1: ArrayLike) -> np.float64 | NDArray[np.float64]:
    """The angle of the rotation that takes unit quaternion ``q0`` to ``q1``.

    That is the angle of ``q1 · q0⁻¹`` (and of ``q0⁻¹ · q1``); ``q`` and ``−q`` are one rotation, so
    ``quat_angle(q, −q) = 0``. Computed as ``4 atan2(|q0 − q1|, |q0 + q1|)`` with the sign of ``q1``
    chosen nearest ``q0``, which keeps full relative accuracy for tiny angles, where
    ``2 arccos|q0 · q1|`` returns 0 below ~1e-8 rad.

    Parameters
    ----------
    q0, q1 : array_like, shape (4,) or (N, 4)
        Unit quaternions ``[w, x, y, z]`` (norm 1 within 1e-6).

    Returns
    -------
    float or ndarray, shape (N,)
        The angle [rad] in [0, π].

    Raises
    ------
    KinematicsError
        If an argument is not a unit quaternion, or the batch sizes differ.

    Examples
    --------
    >>> float(quat_angle([1.0, 0.0, 0.0, 0.0], axis_angle_to_quat([0.0, 0.0, 1.0], 1e-9)))
    1e-09
    """
    q0, q1 = check_unit_quaternion(q0, "q0"), check_unit_quaternion(q1, "q1")
    check_batch(("q0", q0.shape[:-1]), ("q1", q1.shape[:-1]))
    apart, together = vector_norm(q0 - q1), vector_norm(q0 + q1)
    return 4.0 * np.arctan2(np.minimum(apart, together), np.maximum(apart, together))


def quat_to_xyzw(q: ArrayLike) -> NDArray[np.float64]:
    """Reorder a scalar-first quaternion ``[w, x, y, z]`` to scalar-last ``[x, y, z, w]``.

    Scalar-last is the storage order of scipy, ROS and Pinocchio (``Rotation.from_quat``,
    ``geometry_msgs/Quaternion``, ``pin.Quaternion(x, y, z, w)``). Use it where a quaternion leaves the
    package; the package itself always stores ``[w, x, y, z]``.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Quaternion(s) ``[w, x, y, z]``, any finite values (none is normalised).

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        ``[x, y, z, w]``.

    Raises
    ------
    KinematicsError
        If ``q`` is not finite or of a wrong shape.
    """
    return np.roll(_quat(q, "q"), -1, axis=-1)


def quat_from_xyzw(q: ArrayLike) -> NDArray[np.float64]:
    """Reorder a scalar-last quaternion ``[x, y, z, w]`` (scipy, ROS, Pinocchio) to ``[w, x, y, z]``.

    The inverse of :func:`quat_to_xyzw`: a reordering only.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Quaternion(s) ``[x, y, z, w]``, any finite values (none is normalised).

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        ``[w, x, y, z]``.

    Raises
    ------
    KinematicsError
        If ``q`` is not finite or of a wrong shape.
    """
    return np.roll(_quat(q, "q"), 1, axis=-1)
