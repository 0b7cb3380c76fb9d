"""Exercises of notebook 06, velocity kinematics (§3.9)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._core import Wrong, as_array, exercise

THETA = np.array([8 * np.pi / 15, -np.pi / 2])
L1 = L2 = 0.5
"""The billiards arm of Examples 3.8 and 3.9 (Fig. 3.32); the ball rests at the centre of a 2 m × 1 m table."""


def jacobian_v(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """The position Jacobian J_V of the billiards arm, written out.

    Eq. 3.226 for the planar 2R arm with l1 = l2 = 0.5 m.

    Parameters
    ----------
    theta : ndarray, shape (2,)
        The joint angles (θ1, θ2) [rad].

    Returns
    -------
    ndarray, shape (2, 2)
        J_V with (ẋ, ẏ) = J_V θ̇ [m/s per rad/s].
    """
    t1, t12 = theta[0], theta.sum()
    return np.array([[-L1 * np.sin(t1) - L2 * np.sin(t12), -L2 * np.sin(t12)],
                     [L1 * np.cos(t1) + L2 * np.cos(t12), L2 * np.cos(t12)]])


def inverse_jacobian_v(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """The inverse J_V⁻¹ of the billiards arm's position Jacobian, written out.

    Eq. 3.230: the adjugate of J_V over its determinant l1 l2 sin θ2, with l1 = l2 = 0.5 m.

    Parameters
    ----------
    theta : ndarray, shape (2,)
        The joint angles (θ1, θ2) [rad]; at sin θ2 = 0 (a singularity) the entries are not finite.

    Returns
    -------
    ndarray, shape (2, 2)
        J_V⁻¹ with θ̇ = J_V⁻¹ (ẋ, ẏ).
    """
    t1, t2, t12 = theta[0], theta[1], theta.sum()
    adjugate = np.array([[L2 * np.cos(t12), L2 * np.sin(t12)],
                         [-L1 * np.cos(t1) - L2 * np.cos(t12), -L1 * np.sin(t1) - L2 * np.sin(t12)]])
    return adjugate / (L1 * L2 * np.sin(t2))


@exercise("06.1", "where the cue ball hits the rail",
          "an array (x, y) [m]: where the ball of Example 3.8 (θ̇ = (−1, 1) rad/s) first hits a rail, in table "
          "coordinates with the origin at the ball and x along the 2 m side")
def rail(answer: Any) -> str:
    """Check exercise 06.1, where the cue ball of Example 3.8 first hits a rail.

    Parameters
    ----------
    answer : array_like, shape (2,)
        The point (x, y) [m] in table coordinates: origin at the ball, x along the 2 m side.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not two finite numbers or is more than 1e-4 m from the point (the message says when
        only the sign of y is wrong).
    """
    point = as_array(answer, (2,), "(x, y)")
    v = jacobian_v(THETA) @ np.array([-1.0, 1.0])  # ≈ (0.497261, 0.052264), Eq. 3.228
    t = min(1.0 / abs(v[0]) if v[0] else np.inf, 0.5 / abs(v[1]) if v[1] else np.inf)
    solution = t * v
    if abs(point[0] - solution[0]) < 1e-4 and abs(point[1] + solution[1]) < 1e-4:
        raise Wrong("the sign of y: the ball moves up the table (ẏ > 0)")
    if np.linalg.norm(point - solution) > 1e-4:
        raise Wrong(f"this point is {np.linalg.norm(point - solution) * 100:.1f} cm from where the ball hits")
    return f"({solution[0]:.4f}, {solution[1]:.4f}) m — about 10.5 cm up the short rail, as the chapter says"


@exercise("06.2", "joint rates that sink the ball in the side pocket",
          "an array (θ̇1, θ̇2) [rad/s]: joint rates of Example 3.9's arm (same angles) that send the ball at "
          "10 m/s into the side pocket in the middle of the far long rail, 0.5 m straight up the table")
def side_pocket(answer: Any) -> str:
    """Check exercise 06.2, the joint rates that send the ball into the side pocket.

    Parameters
    ----------
    answer : array_like, shape (2,)
        (θ̇1, θ̇2) [rad/s] of Example 3.9's arm that send the ball at 10 m/s straight up the table.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not two finite numbers, is Example 3.9's corner-pocket rates, gives another speed, or
        another heading.
    """
    rates = as_array(answer, (2,), "(θ̇1, θ̇2)")
    solution = inverse_jacobian_v(THETA) @ np.array([0.0, 10.0])  # Eq. 3.230 applied to ẋ = (0, 10)
    v = jacobian_v(THETA) @ rates
    corner = inverse_jacobian_v(THETA) @ (10 * np.array([2.0, 1.0]) / np.sqrt(5.0))
    if np.allclose(rates, corner, atol=1e-3):
        raise Wrong("these are Example 3.9's rates, for the corner pocket")
    if abs(np.linalg.norm(v) - 10.0) > 1e-3:
        raise Wrong(f"with these rates the cue moves at {np.linalg.norm(v):.3f} m/s, not 10")
    if np.linalg.norm(rates - solution) > 1e-3:
        heading = np.degrees(np.arctan2(v[1], v[0]))
        raise Wrong(f"the ball leaves at {heading:.2f}° from the long rail; the side pocket is at 90°")
    return f"θ̇ = ({solution[0]:.3f}, {solution[1]:.3f}) rad/s"


Q_063 = np.array([0.3, 0.8, -0.5])


@exercise("06.3", "moving the arm without moving the hand",
          "an array (θ̇1, θ̇2, θ̇3) [rad/s], not zero: joint rates of the planar 3R arm with l = (0.5, 0.5, 0.2) m at "
          "q = (0.3, 0.8, −0.5) rad that leave the tip's position (not its orientation) still")
def null_motion(answer: Any) -> str:
    """Check exercise 06.3, non-zero joint rates of a planar 3R arm that leave its tip's position still.

    Parameters
    ----------
    answer : array_like, shape (3,)
        (θ̇1, θ̇2, θ̇3) [rad/s] at q = (0.3, 0.8, −0.5) rad for l = (0.5, 0.5, 0.2) m.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not three finite numbers, is zero, or moves the tip at more than 1e-6 m/s per rad/s.
    """
    rates = as_array(answer, (3,), "(θ̇1, θ̇2, θ̇3)")
    if np.linalg.norm(rates) < 1e-9:
        raise Wrong("zero rates trivially keep the hand still; find a motion of the arm")
    lengths, c = (0.5, 0.5, 0.2), np.cumsum(Q_063)
    # the position rows of the 3R Jacobian, column k = Σ_{i ≥ k} l_i (−sin c_i, cos c_i)
    J = np.array([[-sum(lengths[i] * np.sin(c[i]) for i in range(k, 3)) for k in range(3)],
                  [sum(lengths[i] * np.cos(c[i]) for i in range(k, 3)) for k in range(3)]])
    drift = float(np.linalg.norm(J @ rates) / np.linalg.norm(rates))
    if drift > 1e-6:
        raise Wrong(f"the tip still moves at {drift:.3g} m/s per rad/s of your rates")
    return "J q̇ = 0: a self-motion along the null space of the position Jacobian (the cross product of its rows)"
