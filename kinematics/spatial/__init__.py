"""Spatial maths (chapter §3.1, §3.3–3.5): rotations, Euler angles, axis-angle, quaternions,
homogeneous transforms, twists (se3: exp, log, adjoint, screw interpolation) and angle
wrapping. Pure numpy: nothing here imports Pinocchio.

Every function takes one item or a batch with a leading dimension and validates its input
(:mod:`kinematics.validation`); the conventions are those of the package docstring.
"""

from .angles import wrap_angle
from .axis_angle import axis_angle_to_matrix, matrix_to_axis_angle, matrix_to_rotvec, rotvec_to_matrix
from .euler import euler_to_matrix, matrix_to_euler
from .quaternions import (
    axis_angle_to_quat,
    matrix_to_quat,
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
)
from .rotations import is_rotation_matrix, project_to_rotation, rot_2d, rot_x, rot_y, rot_z, skew
from .se3 import adjoint, se3_exp, se3_log, transform_interpolate
from .transforms import compose, invert_transform, make_transform, transform_directions, transform_points

__all__ = [
    "adjoint",
    "axis_angle_to_matrix",
    "axis_angle_to_quat",
    "compose",
    "euler_to_matrix",
    "invert_transform",
    "is_rotation_matrix",
    "make_transform",
    "matrix_to_axis_angle",
    "matrix_to_euler",
    "matrix_to_quat",
    "matrix_to_rotvec",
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
