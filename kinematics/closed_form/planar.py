"""The planar 2R and 3R arms in closed form (Figs. 3.22–3.25, 3.30; §3.8.3, §3.9.3).

Link lengths ``l1, l2, l3`` [m], joint angles [rad]; FK and Jacobians broadcast over arrays
of angles, IK returns every solution.
"""

from __future__ import annotations

import math
from typing import overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import UnreachableError
from ..spatial.angles import wrap
from ..validation import check_array, check_scalar


def _lengths(l1: float, l2: float) -> tuple[float, float]:
    return check_scalar(l1, "l1", positive=True), check_scalar(l2, "l2", positive=True)


def _angles(theta1: ArrayLike, theta2: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    t1 = check_array(theta1, "theta1", (), batch=True)
    t2 = check_array(theta2, "theta2", (), batch=True)
    b1, b2 = np.broadcast_arrays(t1, t2)
    return b1, b2


def planar_2r_fk(
    l1: float, l2: float, theta1: ArrayLike, theta2: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """End-effector position and orientation ``(x, y, φ)`` of a planar 2R arm.

    Parameters
    ----------
    l1, l2 : float
        Link lengths [m], > 0.
    theta1, theta2 : float or array_like
        Joint angles [rad]; broadcast together.

    Returns
    -------
    x, y : ndarray
        Tip position [m], chapter Eq. 3.198.
    phi : ndarray
        Tip orientation ``θ1 + θ2`` [rad], chapter Eq. 3.209.

    Raises
    ------
    KinematicsError
        If a length is not > 0 or an angle is not finite.
    """
    l1, l2 = _lengths(l1, l2)
    t1, t2 = _angles(theta1, theta2)
    x = l1 * np.cos(t1) + l2 * np.cos(t1 + t2)
    y = l1 * np.sin(t1) + l2 * np.sin(t1 + t2)
    return x, y, t1 + t2


def planar_2r_jacobian(l1: float, l2: float, theta1: ArrayLike, theta2: ArrayLike) -> NDArray[np.float64]:
    """Manipulator Jacobian of ``(x, y, φ)`` of a planar 2R arm.

    Parameters
    ----------
    l1, l2 : float
        Link lengths [m], > 0.
    theta1, theta2 : float or array_like
        Joint angles [rad]; broadcast together.

    Returns
    -------
    ndarray, shape (3, 2) or (..., 3, 2)
        ``J_V`` (chapter Eq. 3.208) over ``J_Ω`` (Eq. 3.210), Eq. 3.212: rows ``[ẋ, ẏ, φ̇]`` [m/s, m/s, rad/s]
        per rad/s.

    Raises
    ------
    KinematicsError
        If a length is not > 0 or an angle is not finite.
    """
    l1, l2 = _lengths(l1, l2)
    t1, t2 = _angles(theta1, theta2)
    s1, c1 = np.sin(t1), np.cos(t1)
    s12, c12 = np.sin(t1 + t2), np.cos(t1 + t2)
    J = np.empty((*t1.shape, 3, 2))
    J[..., 0, 0] = -l1 * s1 - l2 * s12
    J[..., 0, 1] = -l2 * s12
    J[..., 1, 0] = l1 * c1 + l2 * c12
    J[..., 1, 1] = l2 * c12
    J[..., 2, :] = 1.0
    return J


# -- inverse kinematics (§3.8.3) ------------------------------------------------------------------

BOUNDARY_TOL = 1e-9
"""Relative distance (to ``l1 + l2``) within which a target counts as on the workspace boundary."""
SINGULAR_TOL = 1e-9
"""|sin θ2| below this marks the planar 2R singular set θ2 ∈ {0, π}."""


@overload
def elbow_factors(l1: float, l2: float, r: float) -> tuple[float, float]: ...
@overload
def elbow_factors(
    l1: float, l2: float, r: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def elbow_factors(
    l1: float, l2: float, r: float | NDArray[np.float64]
) -> tuple[float | NDArray[np.float64], float | NDArray[np.float64]]:
    """The factors ``(1 + cos θ2, 1 − cos θ2)`` of a planar 2R arm whose tip is at distance r from its base.

    As products of the distances to the two circles of the workspace annulus,
    ``1 + c2 = (r − |l1 − l2|)(r + |l1 − l2|) / (2 l1 l2)`` and
    ``1 − c2 = (l1 + l2 − r)(l1 + l2 + r) / (2 l1 l2)``: chapter Eq. 3.170 without its cancellation near
    the boundary.

    Parameters
    ----------
    l1, l2 : float
        Link lengths [m], > 0; not validated.
    r : float or ndarray
        Distance [m] of the tip from the base.

    Returns
    -------
    one_plus : float or ndarray
        ``1 + cos θ2``; negative inside the inner circle.
    one_minus : float or ndarray
        ``1 − cos θ2``; negative outside the outer circle.
    """
    inner, outer, twice = abs(l1 - l2), l1 + l2, 2 * l1 * l2
    return (r - inner) * (r + inner) / twice, (outer - r) * (outer + r) / twice


def elbow_cosine(one_plus: float, one_minus: float) -> float:
    """``cos θ2`` from :func:`elbow_factors`, taken from the smaller factor (the accurate one).

    Parameters
    ----------
    one_plus, one_minus : float
        ``1 + cos θ2`` and ``1 − cos θ2``.

    Returns
    -------
    float
        ``cos θ2``.
    """
    return one_plus - 1.0 if one_plus < one_minus else 1.0 - one_minus


def _elbow(l1: float, l2: float, x: float, y: float, tol: float) -> tuple[float, float, float]:
    """``(c2, |s2|, 1 + c2)`` of Eqs. 3.170–3.171 (by :func:`elbow_factors`); ``UnreachableError`` outside
    the annulus, ``s2 = 0`` on its boundary."""
    r = math.hypot(x, y)
    outer, inner = l1 + l2, abs(l1 - l2)
    slack = tol * outer
    if r > outer + slack or r < inner - slack:
        raise UnreachableError(
            f"target (x, y) = ({x:g}, {y:g}) at distance {r:.9g} m from the base is outside the workspace "
            f"annulus |l1 − l2| = {inner:.9g} m <= r <= l1 + l2 = {outer:.9g} m"
        )
    if abs(r - outer) <= slack:
        return 1.0, 0.0, 2.0
    if abs(r - inner) <= slack:
        return -1.0, 0.0, 0.0
    one_plus, one_minus = elbow_factors(l1, l2, r)
    return elbow_cosine(one_plus, one_minus), math.sqrt(one_plus * one_minus), one_plus


def _target(l1: float, l2: float, x: float, y: float, tol: float) -> tuple[float, float, float, float, float]:
    l1, l2 = _lengths(l1, l2)
    return l1, l2, check_scalar(x, "x"), check_scalar(y, "y"), check_scalar(tol, "tol", nonnegative=True)


def planar_2r_ik(l1: float, l2: float, x: float, y: float, tol: float = BOUNDARY_TOL) -> list[tuple[float, float]]:
    """Every ``(θ1, θ2)`` that puts the tip of a planar 2R arm at ``(x, y)``, algebraically.

    ``c2`` from chapter Eq. 3.170, ``s2 = ±sqrt(1 − c2²)`` (3.171), ``θ2 = atan2(s2, c2)`` (3.172) and
    ``θ1 = atan2(y, x) − atan2(k2, k1)`` (3.184) with ``k1 = l1 + l2 c2``, ``k2 = l2 s2`` (3.175).

    Parameters
    ----------
    l1, l2 : float
        Link lengths [m], > 0.
    x, y : float
        Target position [m].
    tol : float, default 1e-9
        Relative distance to ``l1 + l2`` within which a target counts as on the workspace boundary
        (``BOUNDARY_TOL``).

    Returns
    -------
    list of tuple of float
        ``(θ1, θ2)`` [rad] in (−π, π]: two inside the annulus, ``θ2 <= 0`` first; one on its boundary, where
        θ2 is 0 or π. At the base of an arm with ``l1 = l2``, θ1 is arbitrary and 0 is returned.

    Raises
    ------
    UnreachableError
        If ``(x, y)`` lies outside the workspace annulus.
    KinematicsError
        If an argument is not a finite number or a length is not > 0.
    """
    l1, l2, x, y, tol = _target(l1, l2, x, y, tol)
    c2, s2, one_plus = _elbow(l1, l2, x, y, tol)
    solutions = []
    for sine in (0.0,) if s2 == 0.0 else (-s2, s2):
        k1, k2 = (l1 - l2) + l2 * one_plus, l2 * sine  # k1 = l1 + l2 c2, without cancellation
        theta1 = math.atan2(y, x) - math.atan2(k2, k1)
        solutions.append((wrap(theta1), math.atan2(sine, c2)))
    return solutions


def planar_2r_ik_geometric(
    l1: float, l2: float, x: float, y: float, tol: float = BOUNDARY_TOL
) -> list[tuple[float, float]]:
    """The solutions of :func:`planar_2r_ik`, from the triangle base–elbow–tip.

    The law of cosines gives ``cos θ2`` (chapter Eq. 3.186), solved for ``θ2 ∈ [−π, 0]``, the mirror
    solution being ``−θ2``; ``β = atan2(y, x)`` (3.187), ``ψ ∈ [0, π]`` from the law of cosines at the base
    (3.188), and ``θ1 = β + ψ`` for ``θ2 < 0``, ``β − ψ`` for ``θ2 > 0``, ``β`` otherwise (3.189).

    Parameters
    ----------
    l1, l2 : float
        Link lengths [m], > 0.
    x, y : float
        Target position [m].
    tol : float, default 1e-9
        Boundary tolerance, as for :func:`planar_2r_ik`.

    Returns
    -------
    list of tuple of float
        ``(θ1, θ2)`` [rad], in the order and with the boundary rule of :func:`planar_2r_ik`.

    Raises
    ------
    UnreachableError
        If ``(x, y)`` lies outside the workspace annulus.
    KinematicsError
        If an argument is not a finite number or a length is not > 0.
    """
    l1, l2, x, y, tol = _target(l1, l2, x, y, tol)
    c2, s2, _ = _elbow(l1, l2, x, y, tol)
    theta2 = -math.atan2(s2, c2)  # the solution of Eq. 3.186 in [−π, 0]
    r2 = x * x + y * y
    beta = math.atan2(y, x)
    if s2 == 0.0:  # on the boundary: the triangle is flat, ψ is 0 or π, both branches coincide
        psi = math.pi if c2 == -1.0 and l1 < l2 else 0.0
        return [(wrap(beta + psi), abs(theta2))]
    psi = math.acos(min(1.0, max(-1.0, (r2 + l1 * l1 - l2 * l2) / (2 * l1 * math.sqrt(r2)))))
    return [(wrap(beta + psi), theta2), (wrap(beta - psi), -theta2)]


def planar_2r_singular(theta2: ArrayLike, tol: float = SINGULAR_TOL) -> NDArray[np.bool_]:
    """Test where a planar 2R arm is singular: ``det J_V = l1 l2 sin θ2 = 0``, θ2 ∈ {0, π}.

    The arm is stretched out (θ2 = 0, outer boundary) or folded back (θ2 = π, inner boundary), and the tip
    cannot move along the arm (chapter Eq. 3.224).

    Parameters
    ----------
    theta2 : float or array_like
        Elbow angle(s) [rad].
    tol : float, default 1e-9
        Bound on ``|sin θ2|`` (``SINGULAR_TOL``).

    Returns
    -------
    ndarray of bool
        True where singular, of the shape of ``theta2``.

    Raises
    ------
    KinematicsError
        If ``theta2`` is not finite or ``tol`` is negative.
    """
    theta2 = check_array(theta2, "theta2", (), batch=True)
    return np.abs(np.sin(theta2)) <= check_scalar(tol, "tol", nonnegative=True)


def planar_3r_ik(
    l1: float, l2: float, l3: float, x: float, y: float, phi: float, tol: float = BOUNDARY_TOL
) -> list[tuple[float, float, float]]:
    """Every ``(θ1, θ2, θ3)`` that puts the tip of a planar 3R arm at ``(x, y)`` with orientation ``φ``.

    The wrist (the start of link 3) must be at ``(x − l3 cos φ, y − l3 sin φ)``, a 2R problem
    (:func:`planar_2r_ik`), and ``θ3 = φ − θ1 − θ2`` (chapter Fig. 3.23).

    Parameters
    ----------
    l1, l2, l3 : float
        Link lengths [m], > 0.
    x, y : float
        Target position [m].
    phi : float
        Target orientation [rad].
    tol : float, default 1e-9
        Boundary tolerance of the wrist's 2R problem, as for :func:`planar_2r_ik`.

    Returns
    -------
    list of tuple of float
        ``(θ1, θ2, θ3)`` [rad] in (−π, π]: two solutions, one when the wrist is on the boundary of the 2R
        annulus.

    Raises
    ------
    UnreachableError
        If the wrist lies outside the 2R workspace.
    KinematicsError
        If an argument is not a finite number or a length is not > 0.
    """
    l3 = check_scalar(l3, "l3", positive=True)
    x, y, phi = check_scalar(x, "x"), check_scalar(y, "y"), check_scalar(phi, "phi")
    wx, wy = x - l3 * math.cos(phi), y - l3 * math.sin(phi)
    try:
        arm = planar_2r_ik(l1, l2, wx, wy, tol)
    except UnreachableError as error:
        raise UnreachableError(f"with orientation phi = {phi:g} rad the wrist {error}") from None
    return [(t1, t2, wrap(phi - t1 - t2)) for t1, t2 in arm]


# -- the Universal Robots family ------------------------------------------------------------------
#
