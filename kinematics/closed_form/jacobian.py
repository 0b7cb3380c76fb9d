"""The column-by-column manipulator Jacobian of Eqs. 3.213–3.217, for any chain."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_kind

if TYPE_CHECKING:
    from ..dh import DHTable


def geometric_jacobian(
    axes: ArrayLike, origins: ArrayLike, kinds: Iterable[str], p_end: ArrayLike
) -> NDArray[np.float64]:
    """The column-by-column manipulator Jacobian of any chain, rows linear first.

    Chapter Eqs. 3.213–3.217: a revolute joint contributes ``[ẑ × (P_n − P_{i−1}); ẑ]`` (Eq. 3.217), a
    prismatic one ``[ẑ; 0]`` (Eq. 3.214).

    Parameters
    ----------
    axes : array_like, shape (n, 3)
        Unit joint axes ``ẑ_{i−1}`` in world axes.
    origins : array_like, shape (n, 3)
        A point ``P_{i−1}`` [m] on each axis.
    kinds : iterable of str
        ``"revolute"`` or ``"prismatic"``, one per joint.
    p_end : array_like, shape (3,)
        The point ``P_n`` [m] whose velocity is wanted.

    Returns
    -------
    ndarray, shape (6, n)
        The Jacobian, rows ``[vx, vy, vz, ωx, ωy, ωz]``.

    Raises
    ------
    KinematicsError
        If the shapes do not match or ``kinds`` holds another kind.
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
    """The column-by-column Jacobian of a DH table at its end frame.

    Chapter Eqs. 3.213–3.217 on the DH frames: joint i moves about (or along) ``ẑ_{i−1}`` through the
    origin of DH frame {i−1} (standard convention) or about ``ẑ_i`` through frame {i} (modified convention);
    the point is the origin of ``table.fk(q)`` (tool included).

    Parameters
    ----------
    table : DHTable
        The arm.
    q : array_like, shape (dof,)
        Joint coordinates [rad or m].

    Returns
    -------
    ndarray, shape (6, dof)
        The world Jacobian, rows ``[vx, vy, vz, ωx, ωy, ωz]``.

    Raises
    ------
    KinematicsError
        If ``q`` is not ``dof`` finite numbers.
    """
    check_kind(table, "table", ("links", "frames", "fk"), "a DHTable")
    frames = table.frames(q)
    H_end = table.fk(q)
    movable = [i for i, link in enumerate(table.links) if link.joint != "fixed"]
    shift = 0 if table.convention == "standard" else 1
    joint_frames = [frames[i + shift] for i in movable]
    axes = np.array([H[:3, 2] for H in joint_frames]).reshape(-1, 3)
    origins = np.array([H[:3, 3] for H in joint_frames]).reshape(-1, 3)
    kinds = [table.links[i].joint for i in movable]
    return geometric_jacobian(axes, origins, kinds, H_end[:3, 3])
