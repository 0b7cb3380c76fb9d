"""What the inverse-kinematics solvers return: one solve (:class:`IKResult`) or many (:class:`IKBatchResult`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray


class IKResult(NamedTuple):
    """The outcome of :func:`solve_ik`.

    ``q`` (dof,) user coordinates — the best configuration found when ``success`` is False, within
    the limits whenever they are respected; ``iterations`` steps over all starts;
    ``position_error`` [m] and ``orientation_error`` [rad] at ``q``; ``message`` says how the solve
    went and, on failure, why. ``in_collision``: whether ``q`` is in self-collision when the solve was
    asked for ``collision_free`` solutions, else None (not checked).

    A named tuple: immutable, built at a fraction of a frozen dataclass's cost (every solve returns one).
    """

    q: NDArray[np.float64]
    success: bool
    iterations: int
    position_error: float
    orientation_error: float
    message: str
    in_collision: bool | None = None


@dataclass(frozen=True)
class IKBatchResult:
    """The outcome of N solves, as arrays: ``q`` (N, dof) — the best configuration found where ``success`` is
    False, within the limits when they are respected; ``success`` (N,) bool (both errors within tol, checked
    by forward kinematics); ``iterations`` (N,) steps over all starts; ``position_error`` (N,) [m] and
    ``orientation_error`` (N,) [rad] at ``q``; ``message`` a summary; ``in_collision`` (N,) bool whether each
    ``q`` is in self-collision when ``collision_free`` solutions were asked for, else None (not checked)."""

    q: NDArray[np.float64]
    success: NDArray[np.bool_]
    iterations: NDArray[np.int64]
    position_error: NDArray[np.float64]
    orientation_error: NDArray[np.float64]
    message: str
    in_collision: NDArray[np.bool_] | None = field(default=None, kw_only=True)

    def __len__(self) -> int:
        return len(self.q)
