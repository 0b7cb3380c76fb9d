"""The column-by-column manipulator Jacobian of Eqs. 3.213–3.217, for any chain."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array

if TYPE_CHECKING:
    from ..dh import DHTable


def geometric_jacobian(
    axes: ArrayLike, origins: ArrayLike, kinds: Iterable[str], p_end: ArrayLike
) -> NDArray[np.float64]:
    """The column-by-column manipulator Jacobian ``(6, n)`` of Eqs. 3.213–3.217, rows linear first.

    ``axes (n, 3)`` are the unit joint axes ``ẑ_{i−1}`` in world axes, ``origins (n, 3)``
    points on them (``P_{i−1}``) [m], ``kinds`` one of ``"revolute"`` / ``"prismatic"`` per
    joint, ``p_end (3,)`` the point whose velocity is wanted (``P_n``) [m]. A revolute joint
    contributes ``[ẑ × (P_n − P_{i−1}); ẑ]`` (Eq. 3.217), a prismatic one ``[ẑ; 0]`` (Eq. 3.214).
    """
    axes = check_array(axes, "axes", (None, 3), batch=False)
    origins = check_array(origins, "origins", (len(axes), 3), batch=False)
    p_end = check_array(p_end, "p_end", (3,), batch=False)
    kinds = list(kinds)
    if len(kinds) != len(axes) or any(k not in ("revolute", "prismatic") for k in kinds):
        raise KinematicsError(
            f"kinds must give 'revolute' or 'prismatic' for each of the {len(axes)} joints; got {kinds}"
        )
    revolute = np.array([k == "revolute" for k in kinds])[:, None]
    linear = np.where(revolute, np.cross(axes, p_end - origins), axes)
    angular = np.where(revolute, axes, 0.0)
    return np.concatenate([linear, angular], axis=1).T


def dh_geometric_jacobian(table: DHTable, q: ArrayLike) -> NDArray[np.float64]:
    """Eqs. 3.213–3.217 applied to the DH frames of ``table`` at ``q``: ``(6, dof)`` at the end frame.

    Joint i moves about (or along) ``ẑ_{i−1}`` through the origin of DH frame {i−1}
    (standard convention) or about ``ẑ_i`` through frame {i} (modified convention); the
    point is the origin of ``table.fk(q)`` (tool included).
    """
    frames = table.frames(q)
    H_end = table.fk(q)
    movable = [i for i, link in enumerate(table.links) if link.joint != "fixed"]
    shift = 0 if table.convention == "standard" else 1
    joint_frames = [frames[i + shift] for i in movable]
    axes = np.array([H[:3, 2] for H in joint_frames]).reshape(-1, 3)
    origins = np.array([H[:3, 3] for H in joint_frames]).reshape(-1, 3)
    kinds = [table.links[i].joint for i in movable]
    return geometric_jacobian(axes, origins, kinds, H_end[:3, 3])
