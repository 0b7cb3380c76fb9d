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
    """Hamilton product ``q · n`` (Eq. 3.98); ``q_2^0 = q_1^0 · q_2^1`` composes rotations (Eq. 3.99)."""
    q, n = _quat(q, "q"), _quat(n, "n")
    check_batch(("q", q.shape[:-1]), ("n", n.shape[:-1]))
    return hamilton(*np.broadcast_arrays(q, n))


def hamilton(q: NDArray[np.float64], n: NDArray[np.float64]) -> NDArray[np.float64]:
    """Eq. 3.98 on arrays of shape ``(..., 4)`` that are already validated."""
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
    """``q* = (q0, −q⃗)``; ``q · q* = ‖q‖²`` (Eq. 3.100)."""
    return _quat(q, "q") * np.array([1.0, -1.0, -1.0, -1.0])


def quat_inverse(q: ArrayLike) -> NDArray[np.float64]:
    """``q⁻¹ = q* / ‖q‖²`` (Eq. 3.101); the zero quaternion has no inverse."""
    q = _quat(q, "q")
    norm2 = np.einsum("...i,...i->...", q, q)
    if (norm2 == 0.0).any():
        raise KinematicsError("q must be a non-zero quaternion to be inverted; got [0, 0, 0, 0]")
    return q * np.array([1.0, -1.0, -1.0, -1.0]) / norm2[..., None]


def quat_canonical(q: ArrayLike) -> NDArray[np.float64]:
    """The unit quaternion ``±q`` with ``w > 0`` (or, when ``w == 0``, first non-zero component > 0)."""
    q = check_unit_quaternion(q)
    return _canonical(q)


def _canonical(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """``±q`` (..., 4) with w > 0, or w = 0 (half turns, see HALF_TURN_W) and the first non-zero entry > 0."""
    q = q.copy()
    w = q[..., 0]
    w[np.abs(w) <= HALF_TURN_W] = 0.0
    flip = _lead_negative(w, q[..., 1], q[..., 2], q[..., 3])
    return np.where(flip[..., None], -q, q)


def _lead_negative(
    w: NDArray[np.float64], x: NDArray[np.float64], y: NDArray[np.float64], z: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """Where the first non-zero of the components ``w, x, y, z`` is negative."""
    return (w < 0.0) | ((w == 0.0) & ((x < 0.0) | ((x == 0.0) & ((y < 0.0) | ((y == 0.0) & (z < 0.0))))))


def quat_rotate(q: ArrayLike, p: ArrayLike) -> NDArray[np.float64]:
    """Rotate point(s) ``p`` by unit quaternion(s) ``q``: the vector part of ``q · (0, p) · q⁻¹`` (Eq. 3.102).

    Eq. 3.102 as printed writes ``[x, y, z, 1]``, which in the scalar-first order of Eq. 3.92
    puts ``x`` in the scalar slot; the pure quaternion ``(0, p)`` is the intended form.
    """
    q = check_unit_quaternion(q)
    p = check_array(p, "p", (3,))
    check_batch(("q", q.shape[:-1]), ("p", p.shape[:-1]))
    w, v = q[..., :1], q[..., 1:]
    # expanded form of q·(0,p)·q*: p + 2w (v × p) + 2 v × (v × p)
    t = 2.0 * np.cross(v, p)
    return p + w * t + np.cross(v, t)


def quat_to_matrix(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix of unit quaternion(s) ``q`` (Eq. 3.97): ``(3, 3)`` or ``(N, 3, 3)``."""
    return unit_quat_to_matrix(check_unit_quaternion(q))


def unit_quat_to_matrix(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Eq. 3.97 for validated unit quaternions ``(4,)`` or ``(N, 4)``."""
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
    """Canonical unit quaternion of rotation matrix ``R``, exact for every rotation.

    Eqs. 3.95–3.96 divide by ``4 q0``, which vanishes for half turns. Here the matrix
    ``K = 4 q qᵀ`` is built from sums and differences of the entries of ``R``; its row
    with the largest diagonal entry (Shepperd's choice) is proportional to ``q`` with a
    factor of at least 1, so normalising it is well conditioned everywhere.
    """
    return rotation_to_quat(check_rotation(R))


def rotation_to_quat(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`matrix_to_quat` for validated rotations ``(3, 3)`` or ``(N, 3, 3)``."""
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
    """Canonical quaternion of a rotation by ``angle`` [rad] about ``axis`` (Eq. 3.93)."""
    k, theta = check_axis_angle(axis, angle)
    half = 0.5 * theta[..., None]
    return _canonical(np.concatenate([np.cos(half), np.sin(half) * k], axis=-1))


def quat_to_axis_angle(q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Axis and angle in ``[0, π]`` of unit quaternion(s) ``q`` (Eq. 3.94).

    Uses ``θ = 2 atan2(‖q⃗‖, |q0|)``, which stays accurate near 0 and π where the
    arccosine of Eq. 3.94 does not; at ``θ = 0`` the axis is ``[0, 0, 1]``.
    """
    return unit_quat_to_axis_angle(_canonical(check_unit_quaternion(q)))


def unit_quat_to_axis_angle(q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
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
    """Spherical linear interpolation from ``q0`` (t = 0) to ``q1`` (t = 1) along the shortest arc.

    ``t`` in ``[0, 1]`` is a number or an array; ``q0``, ``q1`` and ``t`` broadcast
    (e.g. ``(4,)``, ``(4,)`` and ``(M,)`` give ``(M, 4)``). The rotation moves at constant
    angular speed about a fixed axis.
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
    """The angle [rad] in ``[0, π]`` of the rotation that takes unit quaternion ``q0`` to ``q1``.

    That is the angle of ``q1 · q0⁻¹`` (and of ``q0⁻¹ · q1``); ``q`` and ``−q`` are one rotation, so
    ``quat_angle(q, −q) = 0``. Computed as ``4 atan2(|q0 − q1|, |q0 + q1|)`` with the sign of ``q1``
    chosen nearest ``q0``, which keeps full relative accuracy for tiny angles, where ``2 arccos|q0 · q1|``
    returns 0 below ~1e-8 rad. A batch ``(N, 4)`` (either argument) gives ``(N,)``.

    >>> float(quat_angle([1.0, 0.0, 0.0, 0.0], axis_angle_to_quat([0.0, 0.0, 1.0], 1e-9)))
    1e-09
    """
    q0, q1 = check_unit_quaternion(q0, "q0"), check_unit_quaternion(q1, "q1")
    check_batch(("q0", q0.shape[:-1]), ("q1", q1.shape[:-1]))
    apart, together = vector_norm(q0 - q1), vector_norm(q0 + q1)
    return 4.0 * np.arctan2(np.minimum(apart, together), np.maximum(apart, together))


def quat_to_xyzw(q: ArrayLike) -> NDArray[np.float64]:
    """Scalar-first ``[w, x, y, z]`` → scalar-last ``[x, y, z, w]``, the storage order of scipy, ROS and
    Pinocchio (``Rotation.from_quat``, ``geometry_msgs/Quaternion``, ``pin.Quaternion(x, y, z, w)``).

    A reordering only: any finite quaternion ``(4,)`` or ``(N, 4)`` is accepted and none is normalised.
    Use it where a quaternion leaves the package; the package itself always stores ``[w, x, y, z]``.
    """
    return np.roll(_quat(q, "q"), -1, axis=-1)


def quat_from_xyzw(q: ArrayLike) -> NDArray[np.float64]:
    """Scalar-last ``[x, y, z, w]`` (scipy, ROS, Pinocchio) → the package's scalar-first ``[w, x, y, z]``.

    A reordering only (see :func:`quat_to_xyzw`): ``(4,)`` or ``(N, 4)``, finite, not normalised.
    """
    return np.roll(_quat(q, "q"), 1, axis=-1)
