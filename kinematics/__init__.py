"""kinematics: robot kinematics for students, teachers and practitioners.

Conventions (one place, used everywhere): SI units and radians; quaternions ``[w, x, y, z]``;
Euler ``frame="current"`` postmultiplies, ``frame="fixed"`` premultiplies; homogeneous
transforms ``[[R, p], [0, 1]]``; Jacobian rows linear first.

The subpackages, each importing only those before it:
``spatial`` (rotations and transforms, pure numpy) → ``dh`` (DH tables) and ``urdf`` (reading and
writing URDF) → ``descriptions`` (``robots/*.toml``) → ``robot`` (Pinocchio: Robot, load) with the
algorithms it binds, ``ik`` and ``velocity`` → ``closed_form``, ``workspace``, ``mobile``,
``crosscheck`` → ``viewer`` → ``cli``. Importing ``kinematics`` loads neither Pinocchio nor meshcat:
the names that need them (``Robot``, ``load``, ``viewer`` …) load on first use.
"""

import importlib
from typing import Any

from . import closed_form as closed_form  # kin.closed_form, loaded eagerly (pure numpy)
from .descriptions import load_description
from .dh import DHLink, DHTable, dh_transform
from .errors import CollisionWarning, GimbalLockWarning, KinematicsError, UnreachableError, URDFError
from .spatial import (
    adjoint,
    axis_angle_to_matrix,
    axis_angle_to_quat,
    compose,
    euler_to_matrix,
    invert_transform,
    is_rotation_matrix,
    make_transform,
    matrix_to_axis_angle,
    matrix_to_euler,
    matrix_to_quat,
    matrix_to_rotvec,
    project_to_rotation,
    quat_angle,
    quat_canonical,
    quat_conjugate,
    quat_from_xyzw,
    quat_inverse,
    quat_multiply,
    quat_rotate,
    quat_slerp,
    quat_to_axis_angle,
    quat_to_matrix,
    quat_to_xyzw,
    rot_2d,
    rot_x,
    rot_y,
    rot_z,
    rotvec_to_matrix,
    se3_exp,
    se3_log,
    skew,
    transform_directions,
    transform_interpolate,
    transform_points,
    wrap_angle,
)
from .velocity import inverse_velocity, null_space, point_velocity

__version__ = "0.2.0"

_SUBMODULES = ("mobile", "viewer", "workspace", "ik", "plotting", "exercises")
"""Reachable as ``kin.<name>`` right after ``import kinematics``, imported on first use."""
_LAZY = {
    "Robot": "robot",
    "load": "robot",
    "robot_names": "robot",
    "dh_from_robot": "robot",
    "robot_to_dh": "robot",
    "IKResult": "ik",
    "IKBatchResult": "ik",
}
"""Names whose modules import Pinocchio: imported on first use, so that ``import kinematics`` stays light."""


def __getattr__(name: str) -> Any:
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'kinematics' has no attribute {name!r}")


__all__ = [
    "CollisionWarning",
    "DHLink",
    "DHTable",
    "GimbalLockWarning",
    "IKBatchResult",
    "IKResult",
    "KinematicsError",
    "Robot",
    "URDFError",
    "UnreachableError",
    "adjoint",
    "axis_angle_to_matrix",
    "axis_angle_to_quat",
    "compose",
    "dh_from_robot",
    "dh_transform",
    "euler_to_matrix",
    "inverse_velocity",
    "invert_transform",
    "is_rotation_matrix",
    "load",
    "load_description",
    "make_transform",
    "matrix_to_axis_angle",
    "matrix_to_euler",
    "matrix_to_quat",
    "matrix_to_rotvec",
    "null_space",
    "point_velocity",
    "project_to_rotation",
    "quat_angle",
    "quat_canonical",
    "quat_conjugate",
    "quat_from_xyzw",
    "quat_inverse",
    "quat_multiply",
    "quat_rotate",
    "quat_slerp",
    "quat_to_axis_angle",
    "quat_to_matrix",
    "quat_to_xyzw",
    "robot_names",
    "robot_to_dh",
    "rot_2d",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotvec_to_matrix",
    "se3_exp",
    "se3_log",
    "skew",
    "transform_directions",
    "transform_interpolate",
    "transform_points",
    "wrap_angle",
]
