"""Coordinate frames as triads: ``plot_transform`` in 3D (like pytransform3d's) and ``plot_frame_2d`` in the plane."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_rotation, check_scalar, check_transform
from ._axes import AXIS_COLORS, axes_for, is_3d


def as_transform(H: ArrayLike | None, name: str = "H") -> NDArray[np.float64]:
    """A 4×4 homogeneous transform from None, a rotation or a transform, chapter equation 3.133.

    Parameters
    ----------
    H : array_like, shape (3, 3) or (4, 4), or None
        None (the identity), a rotation matrix (placed at the origin) or a homogeneous transform.
    name : str, default "H"
        The argument named in error messages.

    Returns
    -------
    ndarray, shape (4, 4)
        The transform ``[[R, p], [0, 1]]``.

    Raises
    ------
    KinematicsError
        If ``H`` is of another shape, or is not a valid rotation or transform.
    """
    if H is None:
        return np.eye(4)
    array = np.asarray(H, dtype=float) if not isinstance(H, np.ndarray) else H
    if array.shape == (3, 3):
        out = np.eye(4)
        out[:3, :3] = check_rotation(array, name)
        return out
    if array.shape == (4, 4):
        return check_transform(array, name).astype(float)
    raise KinematicsError(f"{name} must be a 3×3 rotation or a 4×4 transform; got an array of shape {array.shape}")


def plot_transform(
    ax: Any = None,
    H: ArrayLike | None = None,
    s: float = 1.0,
    name: str | None = None,
    colors: tuple[str, str, str] = AXIS_COLORS,
    lw: float = 2.5,
    alpha: float = 1.0,
    labels: bool = False,
    gid: str = "triad",
) -> Any:
    """Draw a frame as a triad on 3D axes.

    The axes x, y, z are the columns of R (Eq. 3.48), drawn as segments of length ``s`` from the origin p.
    Artists: ``f"{gid}:x"``, ``f"{gid}:y"``, ``f"{gid}:z"`` (segments p → p + s·R[:, k]), with ``labels``
    ``f"{gid}:x-label"`` …, and with ``name`` ``f"{gid}:name"``.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        The 3D axes to draw on; None makes a new figure.
    H : array_like, shape (4, 4) or (3, 3), optional
        The frame: a homogeneous transform, or a rotation (at the origin); None is the world frame.
    s : float, default 1.0
        Length of the axes [m], > 0.
    name : str, optional
        Text written at the origin, e.g. ``"{B}"``.
    colors : tuple of str, default ("tab:red", "tab:green", "tab:blue")
        Matplotlib colours of x, y and z (``AXIS_COLORS``).
    lw : float, default 2.5
        Line width [pt].
    alpha : float, default 1.0
        Opacity, from 0 to 1.
    labels : bool, default False
        Write x, y, z at the tips.
    gid : str, default "triad"
        Prefix of the artists' gids.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``H`` is not a valid rotation or transform, ``s`` is not a number > 0, or ``ax`` is a 2D axes.
    """
    ax = axes_for(ax, 3)
    T = as_transform(H)
    s = check_scalar(s, "s", positive=True)
    p, R = T[:3, 3], T[:3, :3]
    for k, axis in enumerate("xyz"):
        tip = p + s * R[:, k]
        ax.plot(*np.column_stack([p, tip]), color=colors[k], lw=lw, alpha=alpha, gid=f"{gid}:{axis}",
                solid_capstyle="round")
        if labels:
            ax.text(*(p + 1.12 * s * R[:, k]), axis, color=colors[k], fontsize=9, ha="center", va="center",
                    gid=f"{gid}:{axis}-label")
    if name:
        ax.text(*(p - 0.12 * s * (R[:, 0] + R[:, 1] + R[:, 2])), name, fontsize=9, ha="center", va="center",
                gid=f"{gid}:name")
    return ax


def planar_transform(pose: ArrayLike | None, name: str = "pose") -> NDArray[np.float64]:
    """A 3×3 planar transform ``[[R(θ), p], [0, 1]]`` from None, a pose, a rotation or a transform.

    Parameters
    ----------
    pose : array_like, shape (3,), (2, 2) or (3, 3), or None
        None (the identity), a pose (x [m], y [m], θ [rad]), a 2×2 rotation (at the origin) or a 3×3 planar
        transform.
    name : str, default "pose"
        The argument named in error messages.

    Returns
    -------
    ndarray, shape (3, 3)
        The planar transform.

    Raises
    ------
    KinematicsError
        If ``pose`` is of another shape or not finite, its rotation is not one, or a 3×3 transform's last row is
        not [0, 0, 1].
    """
    if pose is None:
        return np.eye(3)
    array = np.asarray(pose, dtype=float)
    T = np.eye(3)
    if array.shape == (3,):
        x, y, theta = check_array(array, name, (3,), batch=False)
        c, s = np.cos(theta), np.sin(theta)
        T[:2] = [[c, -s, x], [s, c, y]]
    elif array.shape == (2, 2):
        T[:2, :2] = check_rotation(array, name, dim=2)
    elif array.shape == (3, 3):
        check_array(array, name, (3, 3), batch=False)
        T[:2, :2] = check_rotation(array[:2, :2], f"{name}[:2, :2]", dim=2)
        T[:2, 2] = array[:2, 2]
        if not np.allclose(array[2], [0, 0, 1]):
            raise KinematicsError(f"{name} must have the last row [0, 0, 1]; got {array[2].tolist()}")
    else:
        raise KinematicsError(
            f"{name} must be a pose (x, y, θ), a 2×2 rotation or a 3×3 planar transform; got shape {array.shape}"
        )
    return T


def plot_frame_2d(
    ax: Any = None,
    pose: ArrayLike | None = None,
    s: float = 1.0,
    name: str | None = None,
    colors: tuple[str, str] = AXIS_COLORS[:2],
    lw: float = 2.0,
    alpha: float = 1.0,
    gid: str = "frame",
) -> Any:
    """Draw a planar frame as two arrows.

    On 3D axes the frame lies in the plane z = 0, without arrowheads. Artists: ``f"{gid}:x"`` and
    ``f"{gid}:y"`` (segments p → p + s·R[:, k]) and, with ``name``, ``f"{gid}:name"``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D or 3D axes to draw on; None makes a new 2D figure.
    pose : array_like, shape (3,), (2, 2) or (3, 3), optional
        The frame: a pose (x [m], y [m], θ [rad]), a 2×2 rotation (at the origin) or a 3×3 planar transform;
        None is the world frame.
    s : float, default 1.0
        Length of the axes [m], > 0.
    name : str, optional
        Text written near the origin.
    colors : tuple of str, default ("tab:red", "tab:green")
        Matplotlib colours of x and y.
    lw : float, default 2.0
        Line width [pt].
    alpha : float, default 1.0
        Opacity, from 0 to 1.
    gid : str, default "frame"
        Prefix of the artists' gids.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``pose`` is not a valid pose, rotation or planar transform, or ``s`` is not a number > 0.
    """
    ax = axes_for(ax, 2) if ax is None or not is_3d(ax) else ax
    T = planar_transform(pose)
    s = check_scalar(s, "s", positive=True)
    p, R = T[:2, 2], T[:2, :2]
    for k, axis in enumerate("xy"):
        tip = p + s * R[:, k]
        if is_3d(ax):
            ax.plot([p[0], tip[0]], [p[1], tip[1]], [0.0, 0.0], color=colors[k], lw=lw, alpha=alpha,
                    gid=f"{gid}:{axis}")
            continue
        ax.plot([p[0], tip[0]], [p[1], tip[1]], color=colors[k], lw=lw, alpha=alpha, gid=f"{gid}:{axis}")
        ax.annotate("", xy=tuple(tip), xytext=tuple(p + 0.7 * s * R[:, k]),
                    arrowprops={"arrowstyle": "-|>", "color": colors[k], "lw": lw, "alpha": alpha})
    if name:
        ax.text(*(p - 0.18 * s * (R[:, 0] + R[:, 1])), name, fontsize=9, ha="center", va="center", gid=f"{gid}:name")
    return ax
