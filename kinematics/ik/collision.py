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

from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError


class CollisionRobot(Protocol):
    """What the filter uses of a :class:`~kinematics.robot.Robot` (the algorithms never import the robot package)."""

    @property
    def dof(self) -> int: ...

    def in_collision(self, q: ArrayLike) -> bool: ...

    def in_collision_batch(self, Q: ArrayLike) -> NDArray[np.bool_]: ...


def check_collision_free(value: object) -> bool:
    """``collision_free`` validated: True or False (numpy booleans too)."""
    if value is True or value is False or isinstance(value, np.bool_):
        return bool(value)
    raise KinematicsError(f"collision_free must be True or False; got {value!r:.80}")


def collides(robot: CollisionRobot, q: ArrayLike) -> bool:
    """Whether configuration ``q`` (dof,) is in self-collision."""
    return bool(robot.in_collision(q))


def collision_free_mask(robot: CollisionRobot, Q: ArrayLike) -> NDArray[np.bool_]:
    """For configurations ``Q`` (N, dof): (N,) True where a row is free of self-collision."""
    return ~robot.in_collision_batch(Q)


def drop_colliding(robot: CollisionRobot, Q: ArrayLike) -> NDArray[np.float64]:
    """The rows of ``Q`` (N, dof) free of self-collision, in their order: (k, dof), k <= N."""
    mask = collision_free_mask(robot, Q)  # validates Q
    return np.asarray(Q, dtype=np.float64).reshape(-1, robot.dof)[mask]
