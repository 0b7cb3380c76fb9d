"""Manipulability ellipses and ellipsoids (§3.9.3): the velocities {J q̇ : |q̇| ≤ 1} a Jacobian reaches."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_scalar
from ._axes import axes_for, is_3d


def ellipse_axes(J: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(radii, directions)`` of the velocity ellipse (m = 2) or ellipsoid (m = 3) of an m × n Jacobian J.

    The image of the unit ball of joint rates, {J q̇ : |q̇| ≤ 1}, has semi-axes σ_k u_k: ``radii`` (m,) are the
    singular values of J (largest first) and the columns of ``directions`` (m, m) the left singular vectors u_k.
    The product of the radii is the manipulability √det(J Jᵀ); a zero radius is a singular direction.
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
    """Draw the velocity ellipse of a 2 × n Jacobian ``J`` at ``center`` (x, y) [m], scaled by ``scale`` [s]
    (a rate of 1 rad/s then draws ``scale`` metres per m/s). Artists: ``gid`` (the outline, 200 points),
    ``f"{gid}:fill"``, and with ``axes`` ``f"{gid}:axis0"``, ``f"{gid}:axis1"`` (segments centre → centre +
    scale·σ_k u_k, :func:`ellipse_axes`). Returns the axes."""
    if J is None:
        raise KinematicsError("J must be a 2 × n Jacobian; got None")
    radii, U = ellipse_axes(J)
    if len(radii) != 2:
        raise KinematicsError(f"J must have 2 rows for an ellipse (plot_ellipsoid draws 3); got {len(radii)}")
    c = check_array(center, "center", (2,), batch=False)
    scale = check_scalar(scale, "scale", positive=True)
    ax = axes_for(ax, 2)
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
    """Draw the velocity ellipsoid of a 3 × n Jacobian (e.g. the linear rows of ``robot.jacobian``) at ``center``
    [m] on 3D axes, scaled by ``scale`` [s]. Artists: ``gid`` (the surface) and ``f"{gid}:axis0"`` … ``":axis2"``
    (centre → centre + scale·σ_k u_k). Returns the 3D axes."""
    if J is None:
        raise KinematicsError("J must be a 3 × n Jacobian; got None")
    radii, U = ellipse_axes(J)
    if len(radii) != 3:
        raise KinematicsError(f"J must have 3 rows for an ellipsoid (plot_ellipse draws 2); got {len(radii)}")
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
