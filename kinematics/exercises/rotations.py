"""Exercises of notebook 01, rigid bodies and rotations (§3.3–3.4)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._core import HAND_ROTATIONS, Wrong, as_array, exercise

R_CHEST = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
"""The treasure chest's orientation, Eq. 3.124 as printed."""
ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
_INDEX = {"X": 0, "Y": 1, "Z": 2}


def _euler(order: str, angles: NDArray[np.float64], fixed: bool = False) -> NDArray[np.float64]:
    a, b, c = (HAND_ROTATIONS[axis](angle) for axis, angle in zip(order, angles, strict=True))
    return c @ b @ a if fixed else a @ b @ c


@exercise("01.1", "ZYZ angles of the treasure chest",
          "an array (α, β, γ) [rad]: current-frame ZYZ Euler angles, R = Rz(α) Ry(β) Rz(γ), of the chest's "
          "orientation in Example 3.4 (Eq. 3.124)")
def chest_zyz(answer: Any) -> str:
    """Check exercise 01.1, the current-frame ZYZ Euler angles of the treasure chest's orientation.

    Parameters
    ----------
    answer : array_like, shape (3,)
        (α, β, γ) [rad] with Rz(α) Ry(β) Rz(γ) the R of Eq. 3.124.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not three finite numbers or its rotation misses Eq. 3.124 (the message names degrees,
        the fixed-frame order or the inverse rotation when one of them explains the miss).
    """
    angles = as_array(answer, (3,), "(α, β, γ)")
    R = _euler("ZYZ", angles)
    if np.allclose(R, R_CHEST, atol=1e-6):
        return "Rz(α) Ry(β) Rz(γ) reproduces Eq. 3.124"
    if np.allclose(_euler("ZYZ", np.radians(angles)), R_CHEST, atol=1e-6):
        raise Wrong("these are degrees; the package and the chapter use radians")
    if np.allclose(_euler("ZYZ", angles, fixed=True), R_CHEST, atol=1e-6):
        raise Wrong("these angles give the chest's orientation when composed in the fixed frame, Rz(γ) Ry(β) Rz(α); "
                    "the current frame postmultiplies")
    if np.allclose(R.T, R_CHEST, atol=1e-6):
        raise Wrong("these angles give the inverse rotation (Rᵀ)")
    raise Wrong(f"Rz(α) Ry(β) Rz(γ) misses Eq. 3.124 by {np.abs(R - R_CHEST).max():.3g} in its worst entry; "
                "start from R₃₃ = cos β")


def _locks(order: str, R: NDArray[np.float64]) -> bool:
    """Whether the current-frame Euler angles of ``order`` are at gimbal lock for R: the middle angle at ±π/2 for
    a Tait–Bryan order (|R[first, last]| = 1) or at 0 or π for a proper one (|R[first, first]| = 1)."""
    i, k = _INDEX[order[0]], _INDEX[order[2]]
    return bool(abs(abs(R[i, k]) - 1.0) < 1e-9)


@exercise("01.2", "predict the gimbal-lock warning",
          "a set of order strings: those of the twelve current-frame orders ('XYZ', …, 'ZYZ') for which "
          "kin.matrix_to_euler(R, order) of the chest's orientation (Eq. 3.124) warns GimbalLockWarning")
def chest_locks(answer: Any) -> str:
    """Check exercise 01.2, the Euler orders for which the chest's orientation is at gimbal lock.

    Parameters
    ----------
    answer : str or iterable of str
        The current-frame orders ("XYZ", …, "ZYZ", any case) for which ``kin.matrix_to_euler`` of Eq. 3.124
        warns ``GimbalLockWarning``; one string is one order.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not an iterable of orders, names an unknown order, or adds or misses an order that
        locks.
    """
    if isinstance(answer, str):
        answer = [answer]
    try:
        chosen = {str(order).upper() for order in answer}
    except TypeError:
        raise Wrong("the answer must be a set (or list) of order strings such as {'XYZ'}") from None
    unknown = chosen - set(ORDERS)
    if unknown:
        raise Wrong(f"not Euler orders: {sorted(unknown)}; the twelve are {', '.join(ORDERS)}")
    locking = {order for order in ORDERS if _locks(order, R_CHEST)}
    extra, missing = len(chosen - locking), len(locking - chosen)
    if extra or missing:
        parts = ([f"{extra} of yours do not lock"] if extra else []) + (
            [f"{missing} that lock {'is' if missing == 1 else 'are'} missing"] if missing else [])
        raise Wrong(", and ".join(parts) + ": look at the entry R[first axis, last axis] (Tait–Bryan: is it ±1?) "
                    "or R[first, first] (proper orders)")
    return f"{len(locking)} of the 12 orders lock — two Tait–Bryan, two proper; the chest's R is a half turn"


@exercise("01.3", "the unit quaternion of the treasure chest",
          "an array [w, x, y, z] (scalar first): a unit quaternion of the chest's orientation (Eq. 3.124)")
def chest_quaternion(answer: Any) -> str:
    """Check exercise 01.3, a unit quaternion of the treasure chest's orientation.

    Parameters
    ----------
    answer : array_like, shape (4,)
        [w, x, y, z] (scalar first) of the R of Eq. 3.124; q and −q are both right.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not four finite numbers, not a unit quaternion, written scalar last, or another
        rotation.
    """
    q = as_array(answer, (4,), "[w, x, y, z]")
    # by hand: trace R = −1, a half turn (w = 0) about the axis of R + I's columns, (1, 0, 1)/√2
    solution = np.array([0.0, np.sqrt(0.5), 0.0, np.sqrt(0.5)])
    if abs(np.linalg.norm(q) - 1.0) > 1e-6:
        raise Wrong(f"|q| = {np.linalg.norm(q):.6f}: a rotation is a unit quaternion")
    if abs(abs(q @ solution) - 1.0) < 1e-9:
        return "a half turn about (1, 0, 1)/√2 (q and −q are the same rotation)"
    if abs(abs(np.roll(q, 1) @ solution) - 1.0) < 1e-9:
        raise Wrong("this is written scalar last [x, y, z, w]; the package writes quaternions scalar first")
    raise Wrong("this quaternion is another rotation: the chest's R has trace −1, so w = cos(θ/2) = 0")
