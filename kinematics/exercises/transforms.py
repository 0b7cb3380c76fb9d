"""Exercises of notebook 02, homogeneous transforms (§3.5)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._core import Wrong, as_array, exercise

H21 = np.array([[0.0, -1.0, 0.0, 0.5], [-1.0, 0.0, 0.0, 0.5], [0.0, 0.0, -1.0, 1.0], [0.0, 0.0, 0.0, 1.0]])
H31 = np.array([[0.0, 1.0, 0.0, 0.5], [-1.0, 0.0, 0.0, 0.5], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
H32 = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 1.0], [0.0, 0.0, 0.0, 1.0]])
"""Eqs. 3.145, 3.147 and 3.152 as printed."""


def _transform(answer: Any, what: str = "H") -> np.ndarray:
    H = as_array(answer, (4, 4), what)
    R = H[:3, :3]
    if not np.allclose(H[3], [0, 0, 0, 1], atol=1e-9):
        raise Wrong(f"the last row of {what} must be [0, 0, 0, 1]")
    if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
        raise Wrong(f"the upper-left 3 × 3 block of {what} must be a rotation (orthonormal, det +1)")
    return H


@exercise("02.1", "the object in the camera's frame",
          "a 4 × 4 array H_3^2: the pose of the object {3} in the camera frame {2} of Example 3.5 (Fig. 3.17)")
def camera_object(answer: Any) -> str:
    """Check exercise 02.1, the pose of the object in the camera's frame of Example 3.5.

    Parameters
    ----------
    answer : array_like, shape (4, 4)
        H_3^2, the homogeneous transform of the object {3} in the camera frame {2} (Fig. 3.17).

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not a homogeneous transform (last row [0, 0, 0, 1], a rotation block) or is not the
        H_3^2 of Eq. 3.152 (the message says when the product is reversed).
    """
    H = _transform(answer, "H_3^2")
    if np.allclose(H, H32, atol=1e-6):
        return "(H_2^1)⁻¹ H_3^1, Eq. 3.152: the object 1 m in front of the camera, upside down about x"
    if np.allclose(H, H31 @ H21, atol=1e-6):
        raise Wrong("the order of the product is reversed")
    raise Wrong(f"H misses by {np.abs(H - H32).max():.3g} in its worst entry")


@exercise("02.2", "a transform that is its own inverse",
          "a 4 × 4 homogeneous transform H, not the identity and not a pure rotation, with H⁻¹ = H")
def own_inverse(answer: Any) -> str:
    """Check exercise 02.2, a homogeneous transform that is its own inverse.

    Parameters
    ----------
    answer : array_like, shape (4, 4)
        H with H⁻¹ = H, not the identity and with a non-zero translation.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not a homogeneous transform, is the identity or a pure rotation, or H H ≠ I.
    """
    H = _transform(answer)
    if np.allclose(H, np.eye(4), atol=1e-9):
        raise Wrong("the identity is its own inverse, but find another")
    if np.allclose(H[:3, 3], 0.0, atol=1e-9):
        raise Wrong("with p = 0 it is a pure rotation; give it a translation too")
    if not np.allclose(H @ H, np.eye(4), atol=1e-6):
        R, p = H[:3, :3], H[:3, 3]
        if not np.allclose(R @ R, np.eye(3), atol=1e-6):
            raise Wrong("H H ≠ I: its rotation applied twice is not the identity (try a half turn)")
        raise Wrong(f"H H ≠ I: R p + p = {np.round(R @ p + p, 4).tolist()} must vanish (Eq. 3.150)")
    return ("a half turn R (R² = I, so Rᵀ = R — not because −I₃ᵀ = −I₃) with R p = −p: p at right angles to its "
            "axis; Eq. 3.150 then gives H⁻¹ = [[R, p], [0, 1]] = H")


THETA_023, P_023 = 0.9, np.array([1.0, 0.4])


@exercise("02.3", "the centre of a planar displacement",
          "an array (x, y) [m]: the one point that the planar displacement R(0.9 rad), p = (1.0, 0.4) m leaves "
          "where it is (Fig. 3.3)")
def rotation_centre(answer: Any) -> str:
    """Check exercise 02.3, the fixed point of a planar displacement.

    Parameters
    ----------
    answer : array_like, shape (2,)
        The point (x, y) [m] that the rotation R(0.9 rad) followed by the translation p = (1.0, 0.4) m leaves in
        place.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not two finite numbers or the displacement moves it by more than 1e-6 m.
    """
    c = as_array(answer, (2,), "(x, y)")
    R = np.array([[np.cos(THETA_023), -np.sin(THETA_023)], [np.sin(THETA_023), np.cos(THETA_023)]])
    moved = R @ c + P_023
    if np.linalg.norm(moved - c) > 1e-6:
        raise Wrong(f"this point moves by {np.linalg.norm(moved - c):.4f} m; solve (I − R) c = p")
    return f"c = (I − R)⁻¹ p = ({c[0]:.4f}, {c[1]:.4f}) m"


@exercise("02.4", "the area a 2R arm reaches",
          "the area [m²] of the set of points that a planar 2R arm with l1 = l2 = 0.5 m reaches")
def workspace_area(answer: Any) -> str:
    """Check exercise 02.4, the area that a planar 2R arm with l1 = l2 = 0.5 m reaches.

    Parameters
    ----------
    answer : float
        The area [m²].

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not one finite number or is not π m² (the message says when it is 0 or 2π).
    """
    area = float(as_array(answer, (), "the area"))
    if abs(area) < 1e-9:
        raise Wrong("a circle has no area — but the arm reaches inside it too, by bending its elbow")
    if abs(area - np.pi) < 1e-6:
        return "π (l1 + l2)² − π (l1 − l2)² = π m²: the workspace is a disk, not a circle"
    if abs(area - 2 * np.pi) < 1e-6:
        raise Wrong("2π r is the length of the boundary circle, not the area inside it")
    raise Wrong("the workspace is the annulus |l1 − l2| ≤ r ≤ l1 + l2: compute its area")
