"""Exercises of notebook 07, mobile robots (§3.2)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._core import Wrong, as_array, exercise


def _layout(answer: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    try:
        positions, y_axes = answer
    except (TypeError, ValueError):
        raise Wrong("the answer must be a pair (positions, y_axes) of two (4, 2) arrays") from None
    P, Y = as_array(positions, (4, 2), "positions"), as_array(y_axes, (4, 2), "y_axes")
    if np.any(np.linalg.norm(Y, axis=1) < 1e-9):
        raise Wrong("every axle direction must be a non-zero vector")
    gaps = [np.linalg.norm(P[i] - P[j]) for i in range(4) for j in range(i + 1, 4)]
    if min(gaps) < 1e-3:
        raise Wrong("two wheels sit in the same place: spread the four wheels out")
    return P, Y / np.linalg.norm(Y, axis=1, keepdims=True)


def _meet(p1: NDArray[np.float64], y1: NDArray[np.float64], p2: NDArray[np.float64],
          y2: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """Where the axle lines p1 + s y1 and p2 + t y2 cross (Cramer's rule), or None when they are parallel."""
    det = y1[0] * (-y2[1]) - y1[1] * (-y2[0])
    if abs(det) < 1e-9:
        return None
    d = p2 - p1
    s = (d[0] * (-y2[1]) - d[1] * (-y2[0])) / det
    return p1 + s * y1


def _distance_to_line(point: NDArray[np.float64], p: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    r = point - p
    return abs(r[0] * y[1] - r[1] * y[0])


def _classify(P: NDArray[np.float64], Y: NDArray[np.float64]) -> tuple[str, NDArray[np.float64] | None]:
    """"centre", "translation", "axle" or "stuck" — by the geometry of Fig. 3.6, not by Eqs. 3.19–3.24."""
    crossing = next((c for i in range(4) for j in range(i + 1, 4) if (c := _meet(P[i], Y[i], P[j], Y[j])) is not None),
                    None)
    if crossing is None:  # all parallel
        on_one_line = all(_distance_to_line(P[i], P[0], Y[0]) < 1e-9 for i in range(4))
        return ("axle" if on_one_line else "translation"), None
    scale = max(1.0, float(np.abs(P).max()), float(np.abs(crossing).max()))
    if all(_distance_to_line(crossing, P[i], Y[i]) < 1e-7 * scale for i in range(4)):
        return "centre", crossing
    return "stuck", None


@exercise("07.1", "a four-wheel layout that can turn",
          "a pair (positions, y_axes) of (4, 2) arrays: four wheels at distinct places, not all on one axle line, "
          "whose axle lines meet in one point (so the body can turn about it)")
def layout_that_turns(answer: Any) -> str:
    """Check exercise 07.1, a four-wheel layout whose axle lines meet in one point.

    Parameters
    ----------
    answer : tuple of array_like, shape (4, 2)
        ``(positions, y_axes)``: the four wheel positions [m] in the body frame and their axle directions.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not such a pair, an axle direction is zero, two wheels share a place, or the axle lines
        are one line, parallel, or do not pass through one point.
    """
    P, Y = _layout(answer)
    kind, centre = _classify(P, Y)
    if kind == "axle":
        raise Wrong("all four wheels sit on one axle line — that turns (like a differential drive, Fig. 3.6d) but "
                    "spread them out so that the axle lines are not all the same line")
    if kind == "translation":
        raise Wrong("the axle lines are parallel: they meet only at infinity, so this layout can drive straight but "
                    "not turn (Fig. 3.6c)")
    if kind == "stuck":
        raise Wrong("the four axle lines do not pass through one point: at least one wheel would have to slide")
    assert centre is not None
    return f"every axle line passes through ({centre[0]:.3f}, {centre[1]:.3f}): the body turns about that point"


@exercise("07.2", "a four-wheel layout that cannot move",
          "a pair (positions, y_axes) of (4, 2) arrays: four wheels whose constraints allow no motion at all — "
          "neither turning nor driving straight")
def layout_that_is_stuck(answer: Any) -> str:
    """Check exercise 07.2, a four-wheel layout that allows no motion at all.

    Parameters
    ----------
    answer : tuple of array_like, shape (4, 2)
        ``(positions, y_axes)``: the four wheel positions [m] in the body frame and their axle directions.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not such a pair, an axle direction is zero, two wheels share a place, or the axle lines
        are parallel (the body drives straight) or pass through one point (the body turns).
    """
    P, Y = _layout(answer)
    kind, centre = _classify(P, Y)
    if kind == "translation":
        raise Wrong("careful: with parallel axle lines the body can still drive straight — a rotation about a "
                    "point at infinity (Fig. 3.6c), although A t = b has no exact solution")
    if kind == "axle":
        raise Wrong("all wheels on one axle line can turn about any point of that line")
    if kind == "centre":
        assert centre is not None
        raise Wrong("these axle lines all pass through one point: the body can turn about it")
    return "no common point, finite or at infinity: each wheel forbids what the others need — immobilised"


B_073, V_073, RADIUS_073 = 0.4, 0.6, 1.5


@exercise("07.3", "wheel speeds for a circle",
          "a pair (v_l, v_r) [m/s]: wheel speeds that drive a differential drive with track b = 0.4 m once around a "
          "circle of radius 1.5 m, counter-clockwise, at 0.6 m/s")
def circle_speeds(answer: Any) -> str:
    """Check exercise 07.3, the wheel speeds that drive a differential drive around a circle.

    Parameters
    ----------
    answer : array_like, shape (2,)
        ``(v_l, v_r)`` [m/s] for track b = 0.4 m, radius 1.5 m counter-clockwise, at 0.6 m/s.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not two finite numbers, has the wheels swapped, or gives another speed or radius.
    """
    v_l, v_r = as_array(answer, (2,), "(v_l, v_r)")
    # by hand: ω = v / R counter-clockwise, each wheel on its own circle R ∓ b/2 (Eqs. 3.36–3.37)
    omega = V_073 / RADIUS_073
    solution = np.array([omega * (RADIUS_073 - B_073 / 2), omega * (RADIUS_073 + B_073 / 2)])
    if np.allclose([v_l, v_r], solution[::-1], atol=1e-6):
        raise Wrong("swapped: turning left (counter-clockwise), the left wheel is on the inside and runs slower")
    if abs(0.5 * (v_l + v_r) - V_073) > 1e-6:
        raise Wrong(f"the body's speed (v_l + v_r)/2 (Eq. 3.35) is {0.5 * (v_l + v_r):.4f} m/s, not 0.6 m/s")
    radius = B_073 / 2 * (v_r + v_l) / (v_r - v_l) if v_r != v_l else np.inf
    if abs(radius - RADIUS_073) > 1e-6:
        raise Wrong(f"the speed is right, but these wheels drive a circle of radius {radius:.4f} m (r = v/ω, "
                    "Eq. 3.40)")
    return f"v_l = {solution[0]:.4f}, v_r = {solution[1]:.4f} m/s: ω = 0.4 rad/s, one lap in {2 * np.pi / omega:.2f} s"


B_074, V_074, OMEGA_074 = 1.2, -1.0, 0.5


@exercise("07.4", "the steering angle when reversing",
          "the steering angle α [rad] of a bicycle with wheelbase 1.2 m that reverses at 1 m/s (v = −1) while "
          "turning at ω = +0.5 rad/s")
def reversing_angle(answer: Any) -> str:
    """Check exercise 07.4, the steering angle of a bicycle that reverses while turning.

    Parameters
    ----------
    answer : float
        The steering angle α [rad], in (−π/2, π/2), for wheelbase 1.2 m, v = −1 m/s and ω = +0.5 rad/s.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not one finite number, is in degrees, is outside (−π/2, π/2), or gives another ω.
    """
    alpha = float(as_array(answer, (), "α"))
    # by hand: ω = v tan α / b (Eq. 3.46) → tan α = bω / v = −0.6, with α a real steering angle in (−π/2, π/2)
    solution = float(np.arctan(B_074 * OMEGA_074 / V_074))
    if abs(alpha - np.degrees(solution)) < 1e-3:
        raise Wrong("that is the angle in degrees; the package and the chapter use radians")
    if abs(np.tan(alpha) - np.tan(solution)) < 1e-6 and abs(alpha) >= np.pi / 2:
        raise Wrong("this has the right tan — it is Eq. 3.47's atan2(bω, v) — but no steered wheel turns beyond "
                    "±90°: give the angle in (−π/2, π/2) with the same tan (the same line of rolling)")
    if abs(alpha - solution) > 1e-6:
        omega = V_074 * np.tan(alpha) / B_074
        raise Wrong(f"with this α, ω = v tan α / b = {omega:.4f} rad/s, not +0.5 (Eq. 3.46)")
    return f"α = atan(bω / v) = {solution:.4f} rad ({np.degrees(solution):.2f}°): reversing, the wheel turns right"
