"""Joints by name: configurations from ``{joint_name: value}`` maps (ROS ``joint_states`` come in their own
order) and the joints a reduced robot holds (:meth:`kinematics.robot.Robot.reduced`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_scalar
from .coordinates import Coordinates
from .source import Reduction


def q_from_names(names: Sequence[str], values: dict[str, float], q0: NDArray[np.float64] | None,
                 ignore_unknown: bool) -> NDArray[np.float64]:
    """User coordinates in the order of ``names`` from ``values`` (any order); missing names from ``q0``."""
    if not isinstance(values, dict):
        raise KinematicsError(f"values must be a dict {{joint_name: value}}; got {type(values).__name__}")
    index = {name: i for i, name in enumerate(names)}
    unknown = [name for name in values if name not in index]
    if unknown and not ignore_unknown:
        raise KinematicsError(f"values names unknown joint(s) {', '.join(map(repr, unknown))[:200]}; "
                              f"the joints are {', '.join(index)}")
    missing = [name for name in index if name not in values]
    if missing and q0 is None:
        raise KinematicsError(f"values must give every joint (or pass q0); missing {', '.join(missing)}")
    q = np.zeros(len(names)) if q0 is None else q0.copy()
    for name, value in values.items():
        if name in index:
            q[index[name]] = check_scalar(value, f"values[{name!r}]")
    return q


def held_joints(model: pin.Model, coordinates: Coordinates, locked: dict[str, Any]) -> Reduction:
    """The :class:`~kinematics.robot.source.Reduction` that holds the joints of ``locked`` ``{joint_name: value}``
    (rad or m; a planar or free joint's name takes its 3 or 6 coordinates) at those values."""
    if not isinstance(locked, dict) or not locked:
        raise KinematicsError(f"locked must be a non-empty dict {{joint_name: value}}; got {locked!r:.80}")
    joints = {joint.name: joint for joint in coordinates.joints}
    pairs = []
    for name, value in locked.items():
        joint = joints.get(name) if isinstance(name, str) else None
        if joint is None:
            raise KinematicsError(f"locked joint must be one of {', '.join(joints)}; got {name!r:.80}")
        values = (check_scalar(value, f"locked[{name!r}]") if joint.size == 1
                  else check_array(value, f"locked[{name!r}]", (joint.size,), batch=False))
        q = np.zeros(coordinates.dof)
        q[joint.idx_user:joint.idx_user + joint.size] = values
        q_pin = coordinates.to_pinocchio(q)
        nq = model.joints[model.getJointId(name)].nq
        pairs.append((name, tuple(float(v) for v in q_pin[joint.idx_q:joint.idx_q + nq])))
    return Reduction(tuple(pairs))
