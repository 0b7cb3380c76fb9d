"""``robot.ik(target, method="analytic")``: of the analytic branches (:mod:`kinematics.ik.analytic`), the one
nearest ``q0``.

Each angle of every branch is first moved by whole turns to its representative within the limits nearest
the same angle of ``q0`` (so a joint with ±2π limits never jumps by a turn), then the branch nearest ``q0``
(Euclidean in joint space) is returned. A redundant arm (more than six joints on the chain) without
``fixed`` has its last chain joints held at their ``q0`` values (nearest 0 within the limits without
``q0``), and the result's message says so.
"""

from __future__ import annotations

from collections.abc import Mapping
from math import hypot

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_transform
from .analytic import (
    MAX_JOINTS,
    analytic_chain,
    chain_joints,
    check_fixed,
    held_within_limits,
    hold_value,
    redundant_hold,
)
from .collision import collision_free_mask
from .protocols import IKRobot
from .result import IKResult


def held_values(robot: IKRobot, fid: int, q0: NDArray[np.float64] | None,
                pairs: tuple[tuple[int, float], ...]) -> tuple[tuple[int, ...], tuple[float, ...], str]:
    """The joints held in an analytic solve near ``q0``, their values, and a note on the redundant ones.

    Parameters
    ----------
    robot : Robot
        The robot.
    fid : int
        Pinocchio frame index of the frame solved for.
    q0 : ndarray, shape (dof,), or None
        The configuration the solution should be near; None holds the redundant joints at the value within
        their limits nearest 0.
    pairs : tuple of (int, float)
        ``fixed`` as (user index, value) pairs (:func:`~kinematics.ik.analytic.check_fixed`).

    Returns
    -------
    held : tuple of int
        User indices of the held joints, sorted.
    values : tuple of float
        Their values [rad or m], in the same order.
    note : str
        A note naming the joints held because the arm has more than six joints on the chain (empty if none).
    """
    held = [u for u, _ in pairs]
    extra = redundant_hold(chain_joints(robot, fid), held)
    lower, upper = robot.coordinates.lower, robot.coordinates.upper
    values = dict(zip(held, held_within_limits(robot, held, np.array([v for _, v in pairs]), given=True).tolist(),
                      strict=True)) if held else {}
    for u in extra:
        values[u] = (float(held_within_limits(robot, [u], np.array([q0[u]]), given=False)[0]) if q0 is not None
                     else hold_value(float(lower[u]), float(upper[u])))
    note = ""
    if extra:
        names = ", ".join(f"{robot.joint_names[u]} = {values[u]:.6g}" for u in extra)
        source = "its value in q0" if q0 is not None else "the value within its limits nearest 0"
        note = (f"; {names} held at {source}: the arm has more than {MAX_JOINTS} joints on the chain "
                "(pass fixed= to choose)")
    order = tuple(sorted(values))
    return order, tuple(values[u] for u in order), note


def nearest_row(rows: NDArray[np.float64], q0: NDArray[np.float64] | None) -> int:
    """Index of the row nearest ``q0`` (Euclidean in joint space).

    Parameters
    ----------
    rows : ndarray, shape (k, dof)
        Candidate configurations, ``k >= 1``.
    q0 : ndarray, shape (dof,), or None
        The reference configuration; None is the zero configuration.

    Returns
    -------
    int
        The index of the nearest row.
    """
    if len(rows) == 1:
        return 0
    d = rows if q0 is None else rows - q0
    return int(np.argmin(np.einsum("ki,ki->k", d, d)))


def analytic_ik(robot: IKRobot, target: ArrayLike, frame: str | None = None, q0: ArrayLike | None = None,
                fixed: Mapping[str, float] | None = None, tol: float = 1e-6, collision_free: bool = False,
                orientation_tol: float | None = None) -> IKResult:
    """The analytic branch nearest ``q0``, as an :class:`~kinematics.IKResult`.

    This is ``robot.ik(target, method="analytic")``; the branches are those of
    :func:`~kinematics.ik.ik_solutions` (chapter §3.8.2), chosen as the module docstring says.

    Parameters
    ----------
    robot : Robot
        The robot.
    target : array_like, shape (4, 4)
        The frame's pose in the world (a position alone has no analytic solution here).
    frame : str, optional
        The frame; None is ``robot.ee_frame``.
    q0 : array_like, shape (dof,), optional
        The configuration the solution should be nearest; None is the zero configuration.
    fixed : dict of str to float, optional
        ``{joint name: value}`` [rad or m] of chain joints to hold (a redundant arm).
    tol : float, default 1e-6
        Tolerance [m] on the position error for ``success``, and [rad] on the orientation error unless
        ``orientation_tol`` is given (both validated by the caller).
    collision_free : bool, default False
        Return the nearest branch free of self-collision.
    orientation_tol : float, optional
        Tolerance [rad] on the orientation error; None is ``tol``.

    Returns
    -------
    IKResult
        ``iterations`` 0. When no branch reaches the target within the limits: ``success`` False with ``q0``
        (or the hold values). With ``collision_free`` and every branch colliding: ``success`` False,
        ``in_collision`` True and the nearest branch.

    Raises
    ------
    KinematicsError
        If ``target`` is not a 4×4 homogeneous transform, ``frame``, ``q0`` or ``fixed`` is invalid, or the
        robot has no known analytic decomposition for the frame.
    """
    fid = robot.frame_id(frame)
    try:
        shape = None if isinstance(target, (str, bytes)) else np.shape(target)
    except ValueError:  # ragged: check_transform says so
        shape = None
    if shape is not None and shape != (4, 4):
        raise KinematicsError(f"target must be a 4×4 pose for method='analytic'; got shape {shape}")
    T = check_transform(target, "target")
    q_start = None if q0 is None else robot.check_q(q0, "q0")
    pairs = check_fixed(robot, fixed)
    held, values, note = held_values(robot, fid, q_start, pairs)
    chain = analytic_chain(robot, fid, held)
    rows = chain.solve(T, values, centre=q_start)
    colliding = None
    if collision_free and len(rows):
        free = collision_free_mask(robot, rows)
        if free.any():
            rows, colliding = rows[free], False
        else:
            q = rows[nearest_row(rows, q_start)]
            position_error, orientation_error = pose_errors(robot, fid, q, T)
            return IKResult(q, False, 0, position_error, orientation_error,
                            f"analytic: all {len(rows)} branches put the arm in self-collision{note}", True)
    if len(rows):
        q = rows[nearest_row(rows, q_start)]
        message = f"analytic: the branch nearest {'q0' if q_start is not None else '0'} of {len(rows)}"
    else:
        q = chain.base_row.copy() if q_start is None else q_start.copy()
        for u, v in zip(held, values, strict=True):
            q[u] = v
        message = "analytic: no branch reaches the target within the joint limits (out of reach?)"
    position_error, orientation_error = pose_errors(robot, fid, q, T)
    success = (bool(len(rows)) and position_error <= tol
               and orientation_error <= (tol if orientation_tol is None else orientation_tol))
    return IKResult(q, success, 0, position_error, orientation_error, message + note, colliding)


def pose_errors(robot: IKRobot, fid: int, q: NDArray[np.float64], T: NDArray[np.float64]) -> tuple[float, float]:
    """Position and orientation errors of the frame at ``q`` against the pose ``T``.

    Parameters
    ----------
    robot : Robot
        The robot.
    fid : int
        Pinocchio frame index.
    q : ndarray, shape (dof,)
        Joint coordinates [rad or m].
    T : ndarray, shape (4, 4)
        The target pose, in the world.

    Returns
    -------
    position_error : float
        ``‖p_T − p(q)‖`` [m].
    orientation_error : float
        Angle [rad] of the rotation between the two orientations.
    """
    H = robot.fk_batch(q[None], robot.model.frames[fid].name)[0]
    dp = T[:3, 3] - H[:3, 3]
    return hypot(*dp.tolist()), float(np.linalg.norm(pin.log3(T[:3, :3] @ H[:3, :3].T)))  # hypot: no overflow
