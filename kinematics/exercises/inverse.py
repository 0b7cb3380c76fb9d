"""Exercises of notebook 05, inverse kinematics (§3.8)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._core import Wrong, as_array, exercise, same_angles

L_051 = (0.5, 0.5, 0.2)
TARGET_051 = (0.6, 0.5, 0.3)
"""The planar 3R of robots/planar_3r.toml (Fig. 3.23) and a target (x [m], y [m], φ [rad])."""


def fk_3r(lengths: tuple[float, float, float], q: NDArray[np.float64]) -> NDArray[np.float64]:
    """The tip pose (x, y, φ) of a planar 3R arm, written out.

    Parameters
    ----------
    lengths : tuple of float
        The link lengths (l1, l2, l3) [m].
    q : ndarray, shape (3,)
        The joint angles (θ1, θ2, θ3) [rad].

    Returns
    -------
    ndarray, shape (3,)
        The position x, y [m] and the orientation φ = θ1 + θ2 + θ3 [rad] (not wrapped).
    """
    c = np.cumsum(q)
    return np.array([sum(l * np.cos(a) for l, a in zip(lengths, c, strict=True)),
                     sum(l * np.sin(a) for l, a in zip(lengths, c, strict=True)), c[-1]])


@exercise("05.1", "both inverse-kinematics solutions of the planar 3R (Fig. 3.23)",
          "a (2, 3) array: the two (θ1, θ2, θ3) [rad] that put the tip of the 3R arm with l = (0.5, 0.5, 0.2) m at "
          "(x, y) = (0.6, 0.5) m with orientation φ = 0.3 rad")
def planar_3r(answer: Any) -> str:
    """Check exercise 05.1, both inverse-kinematics solutions of the planar 3R arm.

    Parameters
    ----------
    answer : array_like, shape (n, 3)
        The solutions (θ1, θ2, θ3) [rad] for the arm of Fig. 3.23, l = (0.5, 0.5, 0.2) m, and the target
        (x, y, φ) = (0.6 m, 0.5 m, 0.3 rad).

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not an (n, 3) array of finite numbers, a solution misses the target, the two solutions
        are one configuration, or their number is not that of ``closed_form.planar_3r_ik``.
    """
    from ..closed_form import planar_3r_ik

    Q = as_array(answer, (None, 3), "the solutions")
    target = np.array(TARGET_051)
    for q in Q:
        pose = fk_3r(L_051, q)
        miss = float(np.linalg.norm(pose[:2] - target[:2]))
        if miss > 1e-6 or not same_angles(pose[2], target[2]):
            raise Wrong(f"q = {np.round(q, 4).tolist()} puts the tip {miss * 1000:.2f} mm from the target "
                        f"with φ = {pose[2]:.4f} rad")
    if len(Q) == 2 and same_angles(Q[0], Q[1]):
        raise Wrong("your two solutions are the same configuration (mod 2π)")
    count = len(planar_3r_ik(*L_051, *TARGET_051))  # the closed form's branches: elbow up and down
    if len(Q) != count:
        raise Wrong(f"each of yours reaches the target, but there are {count} solutions and you give {len(Q)}")
    return "both branches reach the pose — the same two as closed_form.planar_3r_ik (elbow up and down)"


@exercise("05.2", "the workspace of an unequal 2R arm",
          "a pair (r_inner, r_outer) [m]: the radii between which a planar 2R arm with l1 = 0.6 m, l2 = 0.3 m reaches")
def annulus(answer: Any) -> str:
    """Check exercise 05.2, the radii of the workspace of a planar 2R arm with l1 = 0.6 m and l2 = 0.3 m.

    Parameters
    ----------
    answer : array_like, shape (2,)
        ``(r_inner, r_outer)`` [m].

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not two finite numbers or either radius is wrong.
    """
    inner, outer = as_array(answer, (2,), "(r_inner, r_outer)")
    if abs(outer - 0.9) > 1e-9:
        raise Wrong("the outer radius is where the arm is stretched out")
    if abs(inner) < 1e-9:
        raise Wrong("with l1 ≠ l2 the arm cannot fold its hand back to the base: there is a hole")
    if abs(inner - 0.3) > 1e-9:
        raise Wrong("the inner radius is where the arm is folded back (θ2 = π)")
    return "the annulus 0.3 ≤ r ≤ 0.9 m (|l1 − l2| ≤ r ≤ l1 + l2)"


Q_053, E_053, LAMBDA_053 = np.array([0.3, 0.05]), np.array([0.05, 0.02]), 0.1


def _jacobian_053() -> NDArray[np.float64]:
    t1, t12 = Q_053[0], Q_053.sum()
    return np.array([[-0.5 * np.sin(t1) - 0.5 * np.sin(t12), -0.5 * np.sin(t12)],
                     [0.5 * np.cos(t1) + 0.5 * np.cos(t12), 0.5 * np.cos(t12)]])


@exercise("05.3", "one damped least-squares step",
          "an array Δq [rad]: the damped least-squares step Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e of the planar 2R arm "
          "(l1 = l2 = 0.5 m) at q = (0.3, 0.05) rad for the position error e = (0.05, 0.02) m, λ = 0.1")
def dls_step(answer: Any) -> str:
    """Check exercise 05.3, one damped least-squares step of the planar 2R arm.

    Parameters
    ----------
    answer : array_like, shape (2,)
        Δq [rad] = Jᵀ (J Jᵀ + λ² I)⁻¹ e at q = (0.3, 0.05) rad, e = (0.05, 0.02) m, λ = 0.1.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not two finite numbers, is the undamped step or the step damped by λ I, or differs from
        the damped step by more than 1e-9 rad.
    """
    dq = as_array(answer, (2,), "Δq")
    J = _jacobian_053()
    U, sigma, Vt = np.linalg.svd(J)
    solution = Vt.T @ (sigma / (sigma**2 + LAMBDA_053**2) * (U.T @ E_053))  # the SVD form: σ/(σ² + λ²)
    if np.allclose(dq, np.linalg.solve(J, E_053), atol=1e-9):
        raise Wrong("that is the undamped step J⁻¹ e (λ = 0): near the singularity it is huge")
    wrong_lambda = J.T @ np.linalg.solve(J @ J.T + LAMBDA_053 * np.eye(2), E_053)
    if np.allclose(dq, wrong_lambda, atol=1e-9):
        raise Wrong("the damping enters as λ² I, not λ I")
    if not np.allclose(dq, solution, atol=1e-9):
        raise Wrong(f"|Δq − the damped step| = {np.linalg.norm(dq - solution):.3g} rad")
    return f"Δq = ({solution[0]:.4f}, {solution[1]:.4f}) rad, bounded although J is nearly singular"
