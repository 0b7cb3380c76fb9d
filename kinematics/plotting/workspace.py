"""Workspaces (§3.8.1): sampled or mapped points, coloured by a quantity with a labelled colour bar; the 2R annulus."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import KinematicsError
from ..validation import check_array, check_scalar
from ._axes import axes_for, fit_3d, is_3d


def plot_workspace(
    ax: Any = None,
    points: Any = None,
    values: ArrayLike | None = None,
    label: str | None = None,
    cmap: str = "viridis",
    size: float = 6.0,
    color: str = "tab:blue",
    alpha: float = 0.8,
    colorbar: bool = True,
    vmin: float | None = None,
    vmax: float | None = None,
    gid: str = "workspace",
) -> Any:
    """Scatter workspace points (N, 2) or (N, 3) [m], coloured by ``values`` (N,) with a colour bar labelled
    ``label`` (e.g. "manipulability" or "reachability"). ``points`` may also be a
    :class:`~kinematics.workspace.ReachabilityMap` (its voxel centres, coloured by reachability in [0, 1]).
    3D points go on 3D axes with equal scales. Artist ``gid``: the scatter. Returns the axes."""
    if points is not None and hasattr(points, "centers") and hasattr(points, "reachability"):
        if values is None:
            values, vmin, vmax = points.reachability, 0.0 if vmin is None else vmin, 1.0 if vmax is None else vmax
            label = "reachability (fraction of orientations)" if label is None else label
        points = points.centers
    if points is None:
        raise KinematicsError("points must be (N, 2) or (N, 3) positions or a ReachabilityMap; got None")
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] not in (2, 3):
        raise KinematicsError(f"points must be (N, 2) or (N, 3) positions; got shape {P.shape}")
    P = check_array(P, "points", (None, P.shape[1]), batch=False)
    ax = axes_for(ax, P.shape[1]) if ax is None else ax
    c = None if values is None else check_array(values, "values", (len(P),), batch=False)
    style = {"s": size, "alpha": alpha, "gid": gid, "linewidths": 0}
    style.update({"c": c, "cmap": cmap, "vmin": vmin, "vmax": vmax} if c is not None else {"color": color})
    if is_3d(ax):
        P3 = np.column_stack([P, np.zeros(len(P))]) if P.shape[1] == 2 else P
        artist = ax.scatter(*P3.T, depthshade=False, **style)
        fit_3d(ax, P3)
        ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    else:
        artist = ax.scatter(P[:, 0], P[:, 1], **style)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set(xlabel="x [m]", ylabel="y [m]")
    if c is not None and colorbar:
        bar = ax.figure.colorbar(artist, ax=ax, shrink=0.8, pad=0.1 if is_3d(ax) else 0.05)
        bar.set_label(label or "value")
    return ax


def plot_annulus(
    ax: Any = None,
    r_inner: float = 0.0,
    r_outer: float = 1.0,
    center: ArrayLike = (0.0, 0.0),
    color: str = "tab:green",
    alpha: float = 0.15,
    label: str | None = None,
    gid: str = "annulus",
) -> Any:
    """Fill the annulus r_inner ≤ |p − center| ≤ r_outer [m] — a disk when r_inner = 0: the workspace of a planar
    2R arm is the annulus |l₁ − l₂| ≤ r ≤ l₁ + l₂, a full disk when l₁ = l₂ (§3.8.1). Artists: ``gid`` (the
    filled region), ``f"{gid}:outer"`` and ``f"{gid}:inner"`` (the boundary circles). Returns the axes."""
    from matplotlib.patches import Wedge

    r_inner = check_scalar(r_inner, "r_inner", nonnegative=True)
    r_outer = check_scalar(r_outer, "r_outer", positive=True)
    if r_inner >= r_outer:
        raise KinematicsError(f"r_inner must be smaller than r_outer; got {r_inner} and {r_outer}")
    c = check_array(center, "center", (2,), batch=False)
    ax = axes_for(ax, 2)
    ax.add_patch(Wedge(tuple(c), r_outer, 0.0, 360.0, width=r_outer - r_inner, color=color, alpha=alpha, lw=0,
                       label=label, gid=gid))
    t = np.linspace(0.0, 2.0 * np.pi, 200)
    ax.plot(c[0] + r_outer * np.cos(t), c[1] + r_outer * np.sin(t), color=color, lw=1, gid=f"{gid}:outer")
    if r_inner > 0:
        ax.plot(c[0] + r_inner * np.cos(t), c[1] + r_inner * np.sin(t), color=color, lw=1, gid=f"{gid}:inner")
    ax.set_aspect("equal", adjustable="datalim")
    return ax
