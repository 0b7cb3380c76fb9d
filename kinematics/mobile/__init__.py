"""Wheeled mobile robots (chapter §3.2) and mobile bases in Pinocchio (§3.6.4).

``import kinematics as kin`` makes this module available as ``kin.mobile``. Configurations
are ``q = (x, y, θ)`` [m, m, rad] with θ the heading of the body x-axis; controls ``u`` are
``(v, ω)`` [m/s, rad/s] for :class:`Unicycle`, :class:`DifferentialDrive` and :class:`Bicycle`,
``(v,)`` for :class:`UnsteeredCart` and ``(v_x, v_y, ω)`` (body frame) for :class:`Omnidirectional`.

* models: ``G(q)`` (Eq. 3.5), ``W(q)`` (Eq. 3.6), ``qdot``, ``satisfies_constraints``,
  ``instantaneous_dof`` / ``reachable_dof`` / ``is_holonomic()`` (Lie algebra rank), exact ``step``;
  :func:`drive_model` — the model of a ``robots/`` mobile base's drive;
* :func:`instantaneous_center` — the common rotation centre of n wheels (Eqs. 3.19–3.24);
* :func:`simulate`, :func:`wrap_angle`; :func:`lie_bracket`, :func:`lie_algebra_rank`;
* :func:`whole_body_jacobian` — a manipulator on a wheeled base, in (base controls, arm rates).

Nothing here imports Pinocchio or matplotlib; the whole-body functions use the Robot they are given.
"""

from .holonomy import lie_algebra_rank, lie_bracket
from .icr import ICRResult, icr_system, instantaneous_center
from .models import Bicycle, DifferentialDrive, Omnidirectional, Unicycle, UnsteeredCart, WheeledRobot, drive_model
from .motion import integrate_body_velocity, simulate, wrap_angle
from .whole_body import whole_body_jacobian, whole_body_names, whole_body_velocity_map

__all__ = [
    "Bicycle",
    "DifferentialDrive",
    "ICRResult",
    "Omnidirectional",
    "Unicycle",
    "UnsteeredCart",
    "WheeledRobot",
    "drive_model",
    "icr_system",
    "instantaneous_center",
    "integrate_body_velocity",
    "lie_algebra_rank",
    "lie_bracket",
    "simulate",
    "whole_body_jacobian",
    "whole_body_names",
    "whole_body_velocity_map",
    "wrap_angle",
]
