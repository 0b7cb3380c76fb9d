"""Rigid motions as twists: the exponential and logarithm of SE(3), adjoints and screw interpolation.

A twist ``ξ = [v, ω]`` (6,) stacks a linear velocity ``v`` [m/s] and an angular velocity ``ω``
[rad/s], linear first like the rows of the Jacobian (Eq. 3.212). Held constant for one unit of
time it carries a frame along a screw (Chasles' theorem: a turn about a line and a slide along
it), and the displacement it produces is the matrix exponential of the 4×4 twist matrix
``[[ [ω]×, v ], [0, 0]]``, a homogeneous transform (Eq. 3.133)::

    se3_exp(ξ) = [[R, V v], [0, 1]],   R = I + A [ω]× + B [ω]×²,   V = I + B [ω]× + C [ω]×²,
    A = sin θ / θ,  B = (1 − cos θ) / θ²,  C = (θ − sin θ) / θ³,  θ = |ω|.

``se3_log`` inverts it with the rotation angle in ``[0, π]``: ``ω`` is the rotation vector of R
(through the quaternion, exact near 0 and π) and ``v = V⁻¹ p`` with
``V⁻¹ = I − ½ [ω]× + D [ω]×²``, ``D = (1 − (θ/2) cot(θ/2)) / θ²``. A and B are written with
``np.sinc`` (exact at θ = 0); C and D, whose formulas cancel for small θ, switch to their Taylor
series below :data:`SERIES_BELOW`. At a half turn (θ = π) the axis ``±k`` of R is ambiguous; the
one of :func:`~kinematics.spatial.matrix_to_axis_angle` is taken and ``v`` follows from it, so
``se3_exp(se3_log(H)) = H`` always.

Every function takes one item or a batch with a leading dimension (``(N, 6)``, ``(N, 4, 4)``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._layout import SQUARE_SAFE, vector_norm
from ..validation import check_array, check_batch, check_fraction, check_transform
from .axis_angle import rotvec_to_matrix
from .quaternions import rotation_to_quat, unit_quat_to_axis_angle

SERIES_BELOW = 0.1
"""Below this rotation angle θ [rad] the coefficients C and D come from their Taylor series (to θ⁸,
truncation below 1e-19); above it the closed forms lose at most ~1e-13 of their value, which
the factor θ² in front of them turns into a few 1e-16 in the result."""

_C_SERIES = (1 / 6, -1 / 120, 1 / 5040, -1 / 362880, 1 / 39916800)
"""(θ − sin θ) / θ³ = Σ c_k θ^(2k)."""
_D_SERIES = (1 / 12, 1 / 720, 1 / 30240, 1 / 1209600, 1 / 47900160)
"""(1 − (θ/2) cot(θ/2)) / θ² = Σ d_k θ^(2k)."""


def _series(coefficients: tuple[float, ...], theta2: NDArray[np.float64]) -> NDArray[np.float64]:
    """``Σ c_k (θ²)^k`` by Horner's rule."""
    total = np.full_like(theta2, coefficients[-1])
    for c in coefficients[-2::-1]:
        total = total * theta2 + c
    return total


def _coefficient(theta: NDArray[np.float64], closed: str) -> NDArray[np.float64]:
    """C (``closed="C"``) or D (``"D"``) of the module docstring at angles ``theta`` ≥ 0."""
    small = theta < SERIES_BELOW
    safe = np.where(small, 1.0, theta)  # the closed forms are evaluated only where θ is not small,
    tiny = np.where(small, theta, 0.0)  # the series only where it is (θ² of a huge angle overflows)
    if closed == "C":
        exact = (safe - np.sin(safe)) / safe / safe / safe
        series = _series(_C_SERIES, tiny * tiny)
    else:
        half = 0.5 * safe
        exact = (1.0 - half * np.cos(half) / np.sin(half)) / safe / safe
        series = _series(_D_SERIES, tiny * tiny)
    return np.where(small, series, exact)


def twist(xi: ArrayLike, name: str = "xi") -> NDArray[np.float64]:
    """Validate a twist ``[v, ω]``.

    Parameters
    ----------
    xi : array_like, shape (6,) or (N, 6)
        The twist, linear part first.
    name : str, default "xi"
        The argument's name in error messages.

    Returns
    -------
    ndarray, shape (6,) or (N, 6)
        The twist as finite float64.

    Raises
    ------
    KinematicsError
        If ``xi`` is not finite or of a wrong shape.
    """
    return check_array(xi, name, (6,))


def se3_exp(xi: ArrayLike) -> NDArray[np.float64]:
    """The transform reached by holding the twist ``xi = [v, ω]`` for unit time.

    The result is the matrix exponential of ``[[ [ω]×, v ], [0, 0]]`` (see the module docstring for the
    closed form); its rotation block is ``rotvec_to_matrix(ω)``.

    Parameters
    ----------
    xi : array_like, shape (6,) or (N, 6)
        ``v`` [m] then ``ω`` [rad], the rotation vector: linear first, as the Jacobian's rows (chapter
        Eq. 3.212).

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        The homogeneous transform (chapter Eq. 3.133).

    Raises
    ------
    KinematicsError
        If ``xi`` is not finite or of a wrong shape.

    Examples
    --------
    >>> H = se3_exp([1.0, 0.0, 0.0, 0.0, 0.0, np.pi / 2])    # a quarter turn about z, driven by vx = 1
    >>> H[:3, 3].round(6)                                   # the origin moves along an arc: (2/π, 2/π, 0)
    array([0.63662, 0.63662, 0.     ])
    """
    xi = twist(xi)
    v, w = xi[..., :3], xi[..., 3:]
    theta = vector_norm(w)
    B = 0.5 * np.sinc(theta / (2.0 * np.pi)) ** 2  # (1 − cos θ)/θ² = ½ (sin(θ/2)/(θ/2))²
    C = _coefficient(theta, "C")
    H = np.zeros((*xi.shape[:-1], 4, 4))
    H[..., :3, :3] = rotvec_to_matrix(w)
    huge = theta > SQUARE_SAFE[1]
    with np.errstate(over="ignore", invalid="ignore"):  # ω × (ω × v) overflows only where θ is huge
        wv = np.cross(w, v)
        t = v + B[..., None] * wv + C[..., None] * np.cross(w, wv)
    if np.any(huge):  # there the same terms on the unit axis u = ω/θ: θ B u × v and θ² C u × (u × v)
        th = np.where(huge, theta, 1.0)[..., None]
        u = w / th
        uv = np.cross(u, v)
        t = np.where(huge[..., None], v + (1.0 - np.cos(th)) / th * uv + (1.0 - np.sin(th) / th) * np.cross(u, uv), t)
    H[..., :3, 3] = t
    H[..., 3, 3] = 1.0
    return H


def se3_log(H: ArrayLike) -> NDArray[np.float64]:
    """The twist ``[v, ω]`` with ``se3_exp(ξ) = H``, rotation angle ``|ω|`` in [0, π].

    ``ω`` is the rotation vector of ``H``'s rotation (as :func:`~kinematics.matrix_to_rotvec` gives it,
    accurate near 0 and π); ``v = V⁻¹ p`` (see the module docstring). At a half turn the axis of
    :func:`~kinematics.matrix_to_axis_angle` is taken, so ``se3_exp(se3_log(H)) = H`` always.

    Parameters
    ----------
    H : array_like, shape (4, 4) or (N, 4, 4)
        Homogeneous transform(s) (chapter Eq. 3.133).

    Returns
    -------
    ndarray, shape (6,) or (N, 6)
        The twist, ``v`` [m] then ``ω`` [rad].

    Raises
    ------
    KinematicsError
        If ``H`` is not a homogeneous transform.

    Examples
    --------
    >>> se3_log(se3_exp([0.1, 0.2, 0.3, 0.0, 0.0, 1.0])).round(12)
    array([0.1, 0.2, 0.3, 0. , 0. , 1. ])
    """
    H = check_transform(H)
    return _log(H[..., :3, :3], H[..., :3, 3])


def _log(R: NDArray[np.float64], p: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`se3_log` of the transforms with rotations ``R`` (..., 3, 3) and translations ``p`` (..., 3)."""
    axis, angle = unit_quat_to_axis_angle(rotation_to_quat(R))
    w = axis * angle[..., None]
    D = _coefficient(angle, "D")
    wp = np.cross(w, p)
    v = p - 0.5 * wp + D[..., None] * np.cross(w, wp)
    return np.concatenate([v, w], axis=-1)


def adjoint(H: ArrayLike) -> NDArray[np.float64]:
    """The adjoint ``[[R, [p]× R], [0, R]]`` of a transform ``H = H_B^A``.

    It maps a twist ``[v, ω]`` written in the axes of {B} (and about {B}'s origin) to the same motion
    written in {A}: ``se3_exp(adjoint(H) @ ξ) = H · se3_exp(ξ) · H⁻¹``. For Jacobians,
    ``adjoint(H_B^A) @ J_B`` changes the frame a body Jacobian is written in.

    Parameters
    ----------
    H : array_like, shape (4, 4) or (N, 4, 4)
        Homogeneous transform(s) ``[[R, p], [0, 1]]``.

    Returns
    -------
    ndarray, shape (6, 6) or (N, 6, 6)
        The adjoint matrix, acting on twists linear first.

    Raises
    ------
    KinematicsError
        If ``H`` is not a homogeneous transform.
    """
    H = check_transform(H)
    R, p = H[..., :3, :3], H[..., :3, 3]
    px = np.zeros_like(R)
    px[..., 0, 1], px[..., 0, 2], px[..., 1, 2] = -p[..., 2], p[..., 1], -p[..., 0]
    px[..., 1, 0], px[..., 2, 0], px[..., 2, 1] = p[..., 2], -p[..., 1], p[..., 0]
    Ad = np.zeros((*H.shape[:-2], 6, 6))
    Ad[..., :3, :3] = R
    Ad[..., :3, 3:] = px @ R
    Ad[..., 3:, 3:] = R
    return Ad


def transform_interpolate(H0: ArrayLike, H1: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
    """The pose at fraction ``t`` of the screw motion from ``H0`` to ``H1``.

    ``H(t) = H0 · se3_exp(t · se3_log(H0⁻¹ H1))``: the frame turns about one fixed line at a constant
    rate while sliding along it at a constant speed, the constant-twist path (a helix in general).
    Interpolating the position linearly and the rotation by :func:`~kinematics.quat_slerp` gives the
    same orientations but a straight path of the origin instead. A relative half turn takes the axis
    :func:`se3_log` takes.

    Parameters
    ----------
    H0, H1 : array_like, shape (4, 4) or (N, 4, 4)
        The poses at ``t = 0`` and ``t = 1``.
    t : float or array_like, shape (M,)
        Fraction(s) in [0, 1]; ``H0``, ``H1`` and ``t`` broadcast (``(4, 4)``, ``(4, 4)`` and ``(M,)``
        give ``(M, 4, 4)``).

    Returns
    -------
    ndarray, shape (4, 4) or (M, 4, 4)
        The interpolated pose(s).

    Raises
    ------
    KinematicsError
        If ``H0`` or ``H1`` is not a homogeneous transform, ``t`` lies outside [0, 1], or the batch sizes
        differ.
    """
    H0, H1 = check_transform(H0, "H0"), check_transform(H1, "H1")
    t = check_fraction(t, "t")
    shape = check_batch(("H0", H0.shape[:-2]), ("H1", H1.shape[:-2]), ("t", t.shape))
    R0t = np.swapaxes(H0[..., :3, :3], -1, -2)  # H0⁻¹ H1 = [[R0ᵀ R1, R0ᵀ (p1 − p0)], [0, 1]] (Eq. 3.136)
    xi = _log(R0t @ H1[..., :3, :3], np.einsum("...ij,...j->...i", R0t, H1[..., :3, 3] - H0[..., :3, 3]))
    return np.broadcast_to(H0, (*shape, 4, 4)) @ se3_exp(t[..., None] * xi)
