"""Euler angles in all 12 orders, in the current or the fixed frame (chapter §3.3.2).

``order`` names the axes of the three rotations by angles ``(α, β, γ)``:

* ``frame="current"`` (intrinsic, postmultiply, Eq. 3.72): ``R = R_a(α) R_b(β) R_c(γ)``;
* ``frame="fixed"`` (extrinsic, premultiply, Eq. 3.73): ``R = R_c(γ) R_b(β) R_a(α)``.

Six orders use three different axes (Tait–Bryan, e.g. ``ZYX``; gimbal lock at
``β = ±π/2``), six repeat the first axis (proper Euler, e.g. ``ZYZ``; lock at ``β = 0, π``).
Returned angles lie in ``(−π, π]``, with ``β`` in ``[−π/2, π/2]`` for Tait–Bryan orders
and in ``[0, π]`` for proper Euler orders.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import GimbalLockWarning
from ..validation import check_array, check_choice, check_flag, check_rotation, check_scalar
from .angles import wrap_array
from .quaternions import hamilton, unit_quat_to_matrix
from .rotations import axis_rotation

ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
FRAMES = ("current", "fixed")
LOCK_TOL = 1e-10
"""Gimbal lock is declared where |cos β| (Tait–Bryan) or |sin β| (proper Euler) is at most this."""


def _axes(order: str) -> tuple[int, int, int]:
    check_choice(order, "order", ORDERS)
    i, j, k = map("XYZ".index, order)
    return i, j, k


def _elementary_quat(axis: int, angle: NDArray[np.float64]) -> NDArray[np.float64]:
    q = np.zeros((*angle.shape, 4))
    q[..., 0] = np.cos(0.5 * angle)
    q[..., 1 + axis] = np.sin(0.5 * angle)
    return q


def euler_to_matrix(angles: ArrayLike, order: str = "ZYX", frame: str = "current", *,
                    degrees: bool = False) -> NDArray[np.float64]:
    """Rotation matrix of Euler angles ``(α, β, γ)`` in any of the 12 orders.

    Parameters
    ----------
    angles : array_like, shape (3,) or (N, 3)
        ``(α, β, γ)`` [rad, or deg with ``degrees``], about the axes ``order[0]``, ``order[1]``, ``order[2]``.
    order : str, default "ZYX"
        One of ``XYZ XZY YXZ YZX ZXY ZYX XYX XZX YXY YZY ZXZ ZYZ``.
    frame : {"current", "fixed"}, default "current"
        ``"current"`` (intrinsic, postmultiply, chapter Eq. 3.72): ``R = R_a(α) R_b(β) R_c(γ)``;
        ``"fixed"`` (extrinsic, premultiply, Eq. 3.73): ``R = R_c(γ) R_b(β) R_a(α)``.
    degrees : bool, default False
        The angles are in degrees (as scipy's ``Rotation.from_euler(..., degrees=True)``). Keyword only.

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        The rotation matrix.

    Raises
    ------
    KinematicsError
        If ``order`` or ``frame`` is not one of the choices, ``angles`` is not finite or of a wrong shape, or
        ``degrees`` is not a bool.
    """
    angles = check_array(angles, "angles", (3,))
    if check_flag(degrees, "degrees"):
        angles = np.radians(angles)
    a, b, c = _axes(order)
    check_choice(frame, "frame", FRAMES)
    qa = _elementary_quat(a, angles[..., 0])
    qb = _elementary_quat(b, angles[..., 1])
    qc = _elementary_quat(c, angles[..., 2])
    q = hamilton(hamilton(qa, qb), qc) if frame == "current" else hamilton(hamilton(qc, qb), qa)
    return unit_quat_to_matrix(q)


def matrix_to_euler(
    R: ArrayLike, order: str = "ZYX", frame: str = "current", lock_tol: float = LOCK_TOL, *, degrees: bool = False
) -> NDArray[np.float64]:
    """Euler angles ``(α, β, γ)`` of a rotation matrix in any of the 12 orders.

    At gimbal lock (``|cos β|`` or, for proper Euler orders, ``|sin β|`` at most ``lock_tol``) only a
    combination of α and γ is defined: a :class:`~kinematics.GimbalLockWarning` is issued, γ is set to 0
    and α reproduces ``R``. Everywhere else ``euler_to_matrix`` of the result reproduces ``R`` to
    rounding, also arbitrarily close to lock.

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3)
        Rotation matrix (orthonormal with det +1 within 1e-6).
    order : str, default "ZYX"
        One of the 12 orders, as for :func:`euler_to_matrix`.
    frame : {"current", "fixed"}, default "current"
        As for :func:`euler_to_matrix` (chapter Eqs. 3.72–3.73).
    lock_tol : float, default 1e-10
        Gimbal-lock threshold on ``|cos β|`` (Tait–Bryan) or ``|sin β|`` (proper Euler), > 0.
    degrees : bool, default False
        Return the angles in degrees. Keyword only.

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        ``(α, β, γ)`` [rad, or deg with ``degrees``] in (−π, π], with β in [−π/2, π/2] (Tait–Bryan orders) or
        [0, π] (proper Euler).

    Raises
    ------
    KinematicsError
        If ``R`` is not a rotation matrix, or ``order``, ``frame``, ``lock_tol`` or ``degrees`` is invalid.

    Warns
    -----
    GimbalLockWarning
        At gimbal lock, where γ is set to 0.
    """
    R = check_rotation(R)
    axes = _axes(order)
    check_choice(frame, "frame", FRAMES)
    lock_tol = check_scalar(lock_tol, "lock_tol", positive=True)
    in_degrees = check_flag(degrees, "degrees")
    angles, locked = rotation_to_euler(R, axes, frame, lock_tol)
    if locked.any():
        where = "β = ±π/2" if axes[0] != axes[2] else "β = 0 or π"
        count = f" for {int(locked.sum())} of {locked.size} matrices" if locked.ndim else ""
        warnings.warn(
            f"gimbal lock in {order} Euler angles ({frame} frame) at {where}{count}: "
            "only α and γ combined are defined; γ is set to 0",
            GimbalLockWarning,
            stacklevel=2,
        )
    return np.degrees(angles) if in_degrees else angles


def rotation_to_euler(
    R: NDArray[np.float64], axes: tuple[int, int, int], frame: str, lock_tol: float
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """The angles of :func:`matrix_to_euler` for validated input, without the warning.

    Parameters
    ----------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        Rotation matrices, already validated.
    axes : tuple of int
        The order as axis indices 0–2 (``"ZYX"`` is ``(2, 1, 0)``).
    frame : {"current", "fixed"}
        As for :func:`matrix_to_euler`.
    lock_tol : float
        Gimbal-lock threshold, as for :func:`matrix_to_euler`.

    Returns
    -------
    angles : ndarray, shape (3,) or (N, 3)
        ``(α, β, γ)`` [rad], wrapped into (−π, π].
    locked : ndarray of bool, shape () or (N,)
        Where gimbal lock was found (and γ set to 0).
    """
    if frame == "current":
        angles, locked = _intrinsic(R, axes, lock_tol)
    else:
        # R = R_c(γ) R_b(β) R_a(α)  ⇔  Rᵀ = R_a(−α) R_b(−β) R_c(−γ): current frame, same order
        angles, locked = _intrinsic(np.swapaxes(R, -1, -2), axes, lock_tol)
        angles = -angles
        if axes[0] == axes[2]:  # bring β from [−π, 0] back to [0, π]: (α+π, −β, γ+π) is the same R
            flip = ~locked
            angles[..., 0] += np.where(flip, np.pi, 0.0)
            angles[..., 2] += np.where(flip, np.pi, 0.0)
            angles[..., 1] = np.abs(angles[..., 1])
    return wrap_array(angles), locked


def _intrinsic(
    R: NDArray[np.float64], axes: tuple[int, int, int], lock_tol: float
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Angles with ``R = R_i(α) R_j(β) R_k(γ)`` and the gimbal-lock mask."""
    i, j, k = axes
    s = 1.0 if (j - i) % 3 == 1 else -1.0  # +1 when (i, j, third axis) is a cyclic permutation
    if i != k:  # Tait–Bryan
        cos_beta = np.hypot(R[..., i, i], R[..., i, j])
        beta = np.arctan2(s * R[..., i, k], cos_beta)
        locked = cos_beta <= lock_tol
        alpha = np.arctan2(-s * R[..., j, k], R[..., k, k])
        third = k
    else:  # proper Euler
        l = 3 - i - j
        sin_beta = np.hypot(R[..., i, j], R[..., i, l])
        beta = np.arctan2(sin_beta, R[..., i, i])
        locked = sin_beta <= lock_tol
        alpha = np.arctan2(R[..., j, i], -s * R[..., l, i])
        third = l
    # at lock, R = R_i(α) R_j(β) with γ = 0, so column j of R is R_i(α) e_j
    alpha_locked = np.arctan2(s * R[..., third, j], R[..., j, j])
    alpha = np.where(locked, alpha_locked, alpha)
    gamma = np.where(locked, 0.0, _residual_angle(R, i, alpha, j, beta, k))
    return np.stack([alpha, beta, gamma], axis=-1), locked


def _residual_angle(
    R: NDArray[np.float64], i: int, alpha: NDArray[np.float64], j: int, beta: NDArray[np.float64], k: int
) -> NDArray[np.float64]:
    """γ of the rotation ``R_j(β)ᵀ R_i(α)ᵀ R``, taken to be ``R_k(γ)``.

    Solving γ from what α and β leave over keeps the three angles consistent, so the
    result reproduces ``R`` even where α alone is poorly determined (near gimbal lock).
    """
    a, b = (k + 1) % 3, (k + 2) % 3
    v = R[..., :, a]
    v = _rotate_about(v, i, -alpha)
    v = _rotate_about(v, j, -beta)
    return np.arctan2(v[..., b], v[..., a])


def _rotate_about(v: NDArray[np.float64], axis: int, angle: NDArray[np.float64]) -> NDArray[np.float64]:
    c, s = np.cos(angle), np.sin(angle)
    m, n = (axis + 1) % 3, (axis + 2) % 3
    out = v.copy()
    out[..., m] = c * v[..., m] - s * v[..., n]
    out[..., n] = s * v[..., m] + c * v[..., n]
    return out


def euler_rate_matrix(angles: ArrayLike, order: str = "ZYX", frame: str = "current") -> NDArray[np.float64]:
    """The matrix ``E`` with ``ω = E [α̇, β̇, γ̇]``, from Euler-angle rates to angular velocity.

    ``frame="current"`` (``R = R_a(α) R_b(β) R_c(γ)``): the columns are ``e_a``, ``R_a(α) e_b`` and
    ``R_a(α) R_b(β) e_c``. ``frame="fixed"`` (``R = R_c(γ) R_b(β) R_a(α)``): ``R_c(γ) R_b(β) e_a``,
    ``R_c(γ) e_b`` and ``e_c``. ``det E`` is ``±cos β`` (Tait–Bryan) or ``±sin β`` (proper Euler): it
    vanishes exactly at gimbal lock, where the rates are not defined (chapter Eqs. 3.80–3.82).

    Parameters
    ----------
    angles : array_like, shape (3,) or (N, 3)
        Euler angles ``(α, β, γ)`` [rad].
    order : str, default "ZYX"
        One of the 12 orders, as for :func:`~kinematics.euler_to_matrix`.
    frame : {"current", "fixed"}, default "current"
        As for :func:`~kinematics.euler_to_matrix`.

    Returns
    -------
    ndarray, shape (3, 3) or (N, 3, 3)
        ``E``, mapping the angle rates [rad/s] to the angular velocity [rad/s] in fixed (world) axes.

    Raises
    ------
    KinematicsError
        If ``order`` or ``frame`` is not one of the choices, or ``angles`` is not finite or of a wrong shape.
    """
    angles = check_array(angles, "angles", (3,))
    axes = _axes(order)
    check_choice(frame, "frame", FRAMES)
    return rate_matrix(angles, axes, frame)


def rate_matrix(angles: NDArray[np.float64], axes: tuple[int, int, int], frame: str) -> NDArray[np.float64]:
    """The matrix of :func:`euler_rate_matrix` for validated input.

    Parameters
    ----------
    angles : ndarray, shape (..., 3)
        Euler angles [rad], already validated.
    axes : tuple of int
        The order as axis indices 0–2.
    frame : {"current", "fixed"}
        As for :func:`euler_rate_matrix`.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``E`` with ``ω = E [α̇, β̇, γ̇]``.
    """
    a, b, c = axes
    unit = np.eye(3)
    alpha, beta, gamma = angles[..., 0], angles[..., 1], angles[..., 2]
    if frame == "current":
        Ra = axis_rotation(a, alpha)
        columns = [np.broadcast_to(unit[a], angles.shape), Ra @ unit[b], Ra @ axis_rotation(b, beta) @ unit[c]]
    else:
        Rc = axis_rotation(c, gamma)
        columns = [Rc @ axis_rotation(b, beta) @ unit[a], Rc @ unit[b], np.broadcast_to(unit[c], angles.shape)]
    return np.stack(columns, axis=-1)

