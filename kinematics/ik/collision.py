"""Self-collision as a filter on inverse-kinematics answers (§3.8: choosing among several solutions).

A configuration that reaches the target but puts the arm through itself is no solution a robot can
take. These functions are what every IK entry point applies with ``collision_free=True``, over a
robot's public interface (``robot.in_collision`` / ``robot.in_collision_batch``, which check the
robot's collision geometry with adjacent and SRDF-disabled link pairs skipped):

* :func:`collides` — one configuration (the numerical solver asks it of each converged start, and
  starts again from elsewhere while the answer is yes);
* :func:`collision_free_mask` — many at once, e.g. the branches of an analytic solver
  (``kin.closed_form.ur_ik``), a batch of solutions or the cells of a reachability map;
* :func:`drop_colliding` — the rows of a batch that are collision-free.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..validation import check_flag
from .protocols import IKRobot


def check_collision_free(value: object) -> bool:
    """The ``collision_free`` argument, validated.

    Parameters
    ----------
    value : object
        What the caller passed as ``collision_free``.

    Returns
    -------
    bool
        ``value`` as a Python bool (numpy booleans are accepted).

    Raises
    ------
    KinematicsError
        If ``value`` is not True or False.
    """
    return check_flag(value, "collision_free")


def collides(robot: IKRobot, q: ArrayLike) -> bool:
    """Whether one configuration is in self-collision.

    Parameters
    ----------
    robot : Robot
        The robot (``robot.in_collision`` is what is asked).
    q : array_like, shape (dof,)
        Joint coordinates [rad or m].

    Returns
    -------
    bool
        True when two links that are neither adjacent nor SRDF-disabled touch.

    Raises
    ------
    KinematicsError
        If ``q`` is not ``dof`` finite numbers.
    """
    return bool(robot.in_collision(q))


def collision_free_mask(robot: IKRobot, Q: ArrayLike) -> NDArray[np.bool_]:
    """Which of many configurations are free of self-collision.

    Parameters
    ----------
    robot : Robot
        The robot (``robot.in_collision_batch`` is what is asked).
    Q : array_like, shape (N, dof)
        Joint coordinates [rad or m], one configuration per row.

    Returns
    -------
    ndarray of bool, shape (N,)
        True where a row is free of self-collision.

    Raises
    ------
    KinematicsError
        If ``Q`` is not an (N, dof) array of finite numbers.
    """
    return ~robot.in_collision_batch(Q)


def drop_colliding(robot: IKRobot, Q: ArrayLike) -> NDArray[np.float64]:
    """The rows of ``Q`` that are free of self-collision, in their order.

    Parameters
    ----------
    robot : Robot
        The robot.
    Q : array_like, shape (N, dof)
        Joint coordinates [rad or m], one configuration per row.

    Returns
    -------
    ndarray, shape (k, dof)
        The collision-free rows, ``k <= N``.

    Raises
    ------
    KinematicsError
        If ``Q`` is not an (N, dof) array of finite numbers.
    """
    mask = collision_free_mask(robot, Q)  # validates Q
    return np.asarray(Q, dtype=np.float64).reshape(-1, robot.dof)[mask]
