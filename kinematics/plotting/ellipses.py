"""Manipulability ellipses and ellipsoids (§3.9.3): the velocities {J q̇ : ‖q̇‖ ≤ 1} a Jacobian reaches."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_scalar
from ._axes import axes_for, is_3d


def ellipse_axes(J: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The semi-axes of the velocity ellipse (m = 2) or ellipsoid (m = 3) of an m × n Jacobian.

    The image of the unit ball of joint rates, {J q̇ : ‖q̇‖ ≤ 1}, has semi-axes σ_k u_k, from the singular value
    decomposition of J. The product of the radii is the manipulability √det(J Jᵀ); a zero radius is a
    singular direction.

    Parameters
    ----------
    J : array_like, shape (m, n)
        A velocity Jacobian of m = 2 or 3 rows (e.g. the linear rows of ``robot.jacobian``).

    Returns
    -------
    radii : ndarray, shape (m,)
        The singular values σ_k of J, largest first, with zeros appended when J has fewer columns than rows.
    directions : ndarray, shape (m, m)
        The left singular vectors u_k as columns, in the order of ``radii``.

    Raises
    ------
    KinematicsError
        If ``J`` is not a finite 2D array of 2 or 3 rows.
    """
    J = check_array(J, "J", (None, None), batch=False)
    if J.shape[0] not in (2, 3):
        raise KinematicsError(f"J must have 2 or 3 rows (a planar or spatial velocity Jacobian); got shape {J.shape}")
    U, sigma, _ = np.linalg.svd(J)
    radii = np.zeros(J.shape[0])
    radii[: len(sigma)] = sigma
    return radii, U


def plot_ellipse(
    ax: Any = None,
    J: ArrayLike | None = None,
    center: ArrayLike = (0.0, 0.0),
    scale: float = 1.0,
    color: str = "tab:blue",
    alpha: float = 0.25,
    axes: bool = True,
    label: str | None = None,
    gid: str = "ellipse",
) -> Any:
    """Draw the velocity ellipse {J q̇ : ‖q̇‖ ≤ 1} of a 2 × n Jacobian, filled, at a point.

    Velocities [m/s] are drawn ``scale`` × as long [m]. Artists: ``gid`` (the outline, 200 points),
    ``f"{gid}:fill"`` and, with ``axes``, ``f"{gid}:axis0"``, ``f"{gid}:axis1"`` (segments centre → centre +
    scale·σ_k u_k, :func:`ellipse_axes`).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    J : array_like, shape (2, n)
        The Jacobian (required; None is an error).
    center : array_like, shape (2,), default (0, 0)
        Centre (x, y) [m] of the ellipse, e.g. the hand's position.
    scale : float, default 1.0
        Drawn length per speed [s], > 0.
    color : str, default "tab:blue"
        Matplotlib colour of the outline, fill and semi-axes.
    alpha : float, default 0.25
        Opacity of the fill, from 0 to 1.
    axes : bool, default True
        Draw the semi-axes.
    label : str, optional
        Legend entry of the outline.
    gid : str, default "ellipse"
        The outline's gid, prefix of the others'.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``J`` is None, not finite or not of shape (2, n), ``center`` is not finite or of a wrong shape,
        ``scale`` is not a number > 0, or ``ax`` is not 2D matplotlib axes.
    """
    if J is None:
        raise KinematicsError("J must be a 2 × n Jacobian; got None")
    radii, U = ellipse_axes(check_array(J, "J", (2, None), batch=False))
    c = check_array(center, "center", (2,), batch=False)
    scale = check_scalar(scale, "scale", positive=True)
    ax = axes_for(ax, 2, planar=True)
    t = np.linspace(0.0, 2.0 * np.pi, 200)
    outline = c + scale * (U @ (radii[:, None] * np.vstack([np.cos(t), np.sin(t)]))).T
    ax.fill(outline[:, 0], outline[:, 1], color=color, alpha=alpha, lw=0, gid=f"{gid}:fill")
    ax.plot(outline[:, 0], outline[:, 1], color=color, lw=1.5, label=label, gid=gid)
    if axes:
        for k in range(2):
            tip = c + scale * radii[k] * U[:, k]
            ax.plot([c[0], tip[0]], [c[1], tip[1]], color=color, lw=1.5, ls="--", gid=f"{gid}:axis{k}")
    return ax


def plot_ellipsoid(
    ax: Any = None,
    J: ArrayLike | None = None,
    center: ArrayLike = (0.0, 0.0, 0.0),
    scale: float = 1.0,
    color: str = "tab:blue",
    alpha: float = 0.2,
    axes: bool = True,
    gid: str = "ellipsoid",
) -> Any:
    """Draw the velocity ellipsoid {J q̇ : ‖q̇‖ ≤ 1} of a 3 × n Jacobian, as a surface at a point.

    Velocities [m/s] are drawn ``scale`` × as long [m]. Artists: ``gid`` (the surface) and, with ``axes``,
    ``f"{gid}:axis0"`` … ``f"{gid}:axis2"`` (segments centre → centre + scale·σ_k u_k, :func:`ellipse_axes`).

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        The 3D axes to draw on; None makes a new figure.
    J : array_like, shape (3, n)
        The Jacobian, e.g. the linear rows ``robot.jacobian(q)[:3]`` (required; None is an error).
    center : array_like, shape (3,), default (0, 0, 0)
        Centre [m] of the ellipsoid.
    scale : float, default 1.0
        Drawn length per speed [s], > 0.
    color : str, default "tab:blue"
        Matplotlib colour of the surface and semi-axes.
    alpha : float, default 0.2
        Opacity of the surface, from 0 to 1.
    axes : bool, default True
        Draw the semi-axes.
    gid : str, default "ellipsoid"
        The surface's gid, prefix of the semi-axes'.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``J`` is None, not finite or not of shape (3, n), ``center`` is not finite or of a wrong shape,
        ``scale`` is not a number > 0, or ``ax`` is a 2D axes.
    """
    if J is None:
        raise KinematicsError("J must be a 3 × n Jacobian; got None")
    radii, U = ellipse_axes(check_array(J, "J", (3, None), batch=False))
    c = check_array(center, "center", (3,), batch=False)
    scale = check_scalar(scale, "scale", positive=True)
    ax = axes_for(ax, 3)
    if not is_3d(ax):
        raise KinematicsError("ax must be a 3D axes for an ellipsoid")
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 40), np.linspace(0, np.pi, 20))
    sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])  # (3, 20, 40)
    surface = c[:, None, None] + scale * np.einsum("ij,jkl->ikl", U * radii, sphere)
    ax.plot_surface(*surface, color=color, alpha=alpha, lw=0, gid=gid)
    if axes:
        for k in range(3):
            tip = c + scale * radii[k] * U[:, k]
            ax.plot(*np.column_stack([c, tip]), color=color, lw=1.5, ls="--", gid=f"{gid}:axis{k}")
    return ax
