"""Hand-derived closed forms from the chapter: the cross-check side, independent of Pinocchio.

* ``planar`` — planar 2R/3R FK (Eq. 3.198), Jacobian (Eq. 3.212), IK (Eqs. 3.170–3.189);
* ``jacobian`` — the column-by-column Jacobian of Eqs. 3.213–3.217;
* ``ur`` — analytic IK of the Universal Robots arms.
"""

from .jacobian import dh_geometric_jacobian, geometric_jacobian
from .planar import (
    BOUNDARY_TOL,
    SINGULAR_TOL,
    planar_2r_fk,
    planar_2r_ik,
    planar_2r_ik_geometric,
    planar_2r_jacobian,
    planar_2r_singular,
    planar_3r_ik,
)
from .ur import UR_PARAMETERS, UR_RESIDUAL_TOL, ur_fk, ur_ik, ur_ik_batch

__all__ = [
    "BOUNDARY_TOL",
    "SINGULAR_TOL",
    "UR_PARAMETERS",
    "UR_RESIDUAL_TOL",
    "dh_geometric_jacobian",
    "geometric_jacobian",
    "planar_2r_fk",
    "planar_2r_ik",
    "planar_2r_ik_geometric",
    "planar_2r_jacobian",
    "planar_2r_singular",
    "planar_3r_ik",
    "ur_fk",
    "ur_ik",
    "ur_ik_batch",
]
