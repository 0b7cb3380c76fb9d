"""Workspaces (§3.8.1): sampled or mapped points, coloured by a quantity with a labelled colour bar; the 2R annulus."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import KinematicsError
from ..validation import check_array, check_fraction, check_scalar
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
    """Scatter workspace points, coloured by a quantity with a labelled colour bar.

    3D points go on 3D axes, with limits fitted to them and equal scales; 2D points on 2D axes, with equal
    scales (2D points on 3D axes lie in the plane z = 0). Artist ``gid``: the scatter.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The axes to draw on; None makes a new figure of the points' dimension.
    points : array_like, shape (N, 2) or (N, 3), or ReachabilityMap
        Positions [m], or a ``kinematics.workspace.ReachabilityMap``: its voxel centres, coloured by their
        reachability (values in [0, 1], unless ``values`` is given).
    values : array_like, shape (N,), optional
        A quantity per point (e.g. the manipulability) to colour by; None draws every point in ``color``.
    label : str, optional
        Label of the colour bar; None is "value" (for a ReachabilityMap coloured by its reachability,
        "reachability (fraction of orientations)").
    cmap : str, default "viridis"
        Matplotlib colour map of ``values``.
    size : float, default 6.0
        Marker area [pt²].
    color : str, default "tab:blue"
        Matplotlib colour of the points without ``values``.
    alpha : float, default 0.8
        Opacity, from 0 to 1.
    colorbar : bool, default True
        Add a colour bar when the points are coloured by values.
    vmin, vmax : float, optional
        Range of the colour map; None is the range of the values (0 and 1 for a ReachabilityMap's reachability).
    gid : str, default "workspace"
        The scatter's gid.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``points`` is None, empty, not finite or of a wrong shape, ``values`` does not hold one finite number
        per point, ``cmap`` is not a matplotlib colour map, ``size`` is not a positive number, ``alpha`` is not
        in [0, 1], or ``ax`` is not matplotlib axes.
    """
    from matplotlib import colormaps
    from matplotlib.colors import Colormap

    if points is not None and hasattr(points, "centers") and hasattr(points, "reachability"):
        if values is None:
            values, vmin, vmax = points.reachability, 0.0 if vmin is None else vmin, 1.0 if vmax is None else vmax
            label = "reachability (fraction of orientations)" if label is None else label
        points = points.centers
    if points is None:
        raise KinematicsError("points must be (N, 2) or (N, 3) positions or a ReachabilityMap; got None")
    P = check_array(points, "points", (None, None), batch=False)
    if P.shape[1] not in (2, 3) or not len(P):
        raise KinematicsError(f"points must be (N, 2) or (N, 3) positions, N >= 1; got shape {P.shape}")
    if not isinstance(cmap, Colormap) and (not isinstance(cmap, str) or cmap not in colormaps):
        raise KinematicsError(f"cmap must be a matplotlib colour map, a name in matplotlib.colormaps; got {cmap!r:.80}")
    size = check_scalar(size, "size", positive=True)
    alpha = float(check_fraction(check_scalar(alpha, "alpha"), "alpha"))
    ax = axes_for(ax, P.shape[1] if ax is None else 2)  # given axes of either kind: a 2D one shows x and y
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
    """Fill the annulus r_inner ≤ ‖p − center‖ ≤ r_outer, a disk when r_inner = 0.

    The workspace of a planar 2R arm is the annulus ``|l₁ − l₂| ≤ r ≤ l₁ + l₂``, a full disk when l₁ = l₂
    (§3.8.1). Artists: ``gid`` (the filled region), ``f"{gid}:outer"`` and, when r_inner > 0,
    ``f"{gid}:inner"`` (the boundary circles).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    r_inner : float, default 0.0
        Inner radius [m], ≥ 0 and smaller than ``r_outer``.
    r_outer : float, default 1.0
        Outer radius [m], > 0.
    center : array_like, shape (2,), default (0, 0)
        Centre [m].
    color : str, default "tab:green"
        Matplotlib colour of the region and its boundary.
    alpha : float, default 0.15
        Opacity of the region, from 0 to 1.
    label : str, optional
        Legend entry of the region.
    gid : str, default "annulus"
        The region's gid, prefix of the circles'.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, with equal scales.

    Raises
    ------
    KinematicsError
        If a radius is not a finite number, ``r_inner`` is negative or not below ``r_outer``, ``r_outer`` is not
        > 0, or ``center`` is not finite or of a wrong shape.
    """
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
