"""What the inverse-kinematics solvers return: one solve (:class:`~kinematics.IKResult`) or many
(:class:`~kinematics.ik.IKBatchResult`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray


class IKResult(NamedTuple):
    """The outcome of one inverse-kinematics solve (:meth:`kinematics.Robot.ik`).

    The chapter's iterative loop (§3.9.3) or an analytic branch (§3.8.2), as a named tuple: immutable, built
    at a fraction of a frozen dataclass's cost (every solve returns one).

    Parameters
    ----------
    q : ndarray, shape (dof,)
        Joint coordinates [rad or m], in ``robot.joint_names`` order: the solution, or the best configuration
        found when ``success`` is False; within the limits whenever they are respected.
    success : bool
        Whether ``position_error`` and ``orientation_error`` are both within the tolerances.
    iterations : int
        Steps taken over all starts (0 for the analytic method).
    position_error : float
        ``‖p_target − p(q)‖`` [m].
    orientation_error : float
        Angle [rad] of the rotation from the frame's orientation at ``q`` to the target's (0 for a
        position-only target).
    message : str
        How the solve went and, on failure, why.
    in_collision : bool or None, default None
        Whether ``q`` is in self-collision, when the solve was asked for ``collision_free`` solutions; None
        when it was not checked.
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
    """The outcome of N inverse-kinematics solves (``robot.ik_batch``, ``robot.ik_path``), as arrays.

    Row ``i`` of every array belongs to target ``i``. Success is checked by forward kinematics: both errors
    within the tolerances.

    Parameters
    ----------
    q : ndarray, shape (N, dof)
        Joint coordinates [rad or m]: the solutions, or the best configuration found where ``success`` is
        False; within the limits when they are respected.
    success : ndarray of bool, shape (N,)
        Whether both errors of each row are within the tolerances.
    iterations : ndarray of int, shape (N,)
        Steps taken over all starts, per target (0 for analytic rows).
    position_error : ndarray, shape (N,)
        ``‖p_target − p(q)‖`` [m] per target.
    orientation_error : ndarray, shape (N,)
        Rotation angle [rad] from each frame orientation to its target's (0 for position targets).
    message : str
        A summary of the batch.
    in_collision : ndarray of bool, shape (N,), or None, default None
        Whether each ``q`` is in self-collision, when ``collision_free`` solutions were asked for; None when
        not checked. Keyword only.
    """

    q: NDArray[np.float64]
    success: NDArray[np.bool_]
    iterations: NDArray[np.int64]
    position_error: NDArray[np.float64]
    orientation_error: NDArray[np.float64]
    message: str
    in_collision: NDArray[np.bool_] | None = field(default=None, kw_only=True)

    def __len__(self) -> int:
        return len(self.q)
