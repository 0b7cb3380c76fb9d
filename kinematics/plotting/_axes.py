"""Axes for the figures: matplotlib is imported here, on first use, never when ``kinematics`` is imported.

Every plotting function takes ``ax=None`` (a new figure, shown inline in a notebook) or the axes
to draw on, draws, and returns the axes, as pytransform3d's ``plot_transform`` does. Artists carry a
``gid`` naming what they show (``"triad:x"``, ``"ellipse:axis0"`` …) so that tests and explorers can
read the drawn geometry back with :func:`drawn`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DPI = 110
"""Resolution of the package's figures [dots per inch] (inline notebook figures are small at 72–80)."""
STYLE: dict[str, Any] = {
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "font.size": 10,
    "axes.titlesize": 11,
    "legend.fontsize": 9,
    "figure.autolayout": False,
}
"""The rcParams :func:`use_style` sets."""
AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")
"""Colours of a frame's x, y and z axes (RGB, as in every viewer)."""


def use_style() -> None:
    """Set matplotlib's rcParams to ``STYLE`` (dpi ≥ 110, readable fonts): the first cell of a notebook."""
    import matplotlib

    matplotlib.rcParams.update(cast(Any, STYLE))  # the stubs want literal keys


def new_axes(dim: int = 2, figsize: tuple[float, float] | None = None, title: str | None = None) -> Any:
    """A new pyplot figure with one 2D or 3D axes, at ``DPI`` (110).

    Parameters
    ----------
    dim : {2, 3}, default 2
        2 for a 2D axes, 3 for a 3D (mplot3d) axes.
    figsize : tuple of float, optional
        ``(width, height)`` [inch]; None is (5.5, 4.5) in 2D and (5.5, 5.0) in 3D.
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The new axes (an ``Axes3D`` when ``dim`` is 3).

    Raises
    ------
    KinematicsError
        If ``dim`` is not 2 or 3.
    """
    import matplotlib.pyplot as plt

    if dim not in (2, 3):
        raise KinematicsError(f"dim must be 2 or 3; got {dim!r}")
    fig = plt.figure(figsize=figsize or ((5.5, 5.0) if dim == 3 else (5.5, 4.5)), dpi=DPI)
    ax = fig.add_subplot(projection="3d" if dim == 3 else None)
    if title:
        ax.set_title(title)
    return ax


def detached_figure(figsize: tuple[float, float]) -> Figure:
    """A figure that pyplot does not manage (no inline display, no global state): what explorers draw on.

    Parameters
    ----------
    figsize : tuple of float
        ``(width, height)`` [inch].

    Returns
    -------
    matplotlib.figure.Figure
        A figure at ``DPI`` (110), without a canvas until one is attached.
    """
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, dpi=DPI)


def is_3d(ax: Any) -> bool:
    """Whether ``ax`` is a 3D (mplot3d) axes.

    Parameters
    ----------
    ax : object
        Any object; matplotlib axes are told apart by their ``name``.

    Returns
    -------
    bool
        True when ``ax.name`` is ``"3d"``.
    """
    return getattr(ax, "name", "") == "3d"


def axes_for(ax: Any, dim: int, planar: bool = False) -> Any:
    """The axes a plotting function draws on: ``ax``, or new axes when it is None.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        The axes to draw on; None makes a new figure (:func:`new_axes`).
    dim : {2, 3}
        The dimension the drawing needs: 3 requires a 3D axes; 2 accepts either.
    planar : bool, default False
        The drawing has no 3D form (angle arcs, text, filled shapes): a 3D axes is refused too.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``, or the new axes.

    Raises
    ------
    KinematicsError
        If ``ax`` is not None and has no ``plot`` method, ``dim`` is 3 and ``ax`` is a 2D axes, or ``planar`` is
        True and ``ax`` is a 3D axes.
    """
    if ax is None:
        return new_axes(dim)
    if not hasattr(ax, "plot"):
        raise KinematicsError(f"ax must be matplotlib axes or None; got {type(ax).__name__}")
    if dim == 3 and not is_3d(ax):
        raise KinematicsError("ax must be a 3D axes (add_subplot(projection='3d')) for a 3D drawing; got a 2D axes")
    if planar and is_3d(ax):
        raise KinematicsError("ax must be a 2D axes (add_subplot()) for a planar drawing; got a 3D axes")
    return ax


def set_axes_equal(ax: Any, margin: float = 0.05) -> Any:
    """Give every axis the same scale, so that a circle looks round and a right angle looks right.

    A 2D axes gets aspect "equal" (the data limits adjust). A 3D axes gets a cube of limits centred on its
    current limits, as wide as their largest range plus ``margin`` of it on each side, and a cubic box.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        A 2D or 3D axes.
    margin : float, default 0.05
        Fraction of the largest range added on each side (3D only).

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.

    Raises
    ------
    KinematicsError
        If ``ax`` is not matplotlib axes.
    """
    if not hasattr(ax, "set_aspect"):
        raise KinematicsError(f"ax must be matplotlib axes; got {type(ax).__name__}")
    if not is_3d(ax):
        ax.set_aspect("equal", adjustable="datalim")
        return ax
    limits = np.array([ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()])
    centre = limits.mean(axis=1)
    half = 0.5 * max(float(np.ptp(limits, axis=1).max()), 1e-9) * (1.0 + 2.0 * margin)
    ax.set_xlim3d(centre[0] - half, centre[0] + half)
    ax.set_ylim3d(centre[1] - half, centre[1] + half)
    ax.set_zlim3d(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1.0, 1.0, 1.0))
    return ax


def fit_3d(ax: Any, points: NDArray[np.float64], margin: float = 0.05) -> Any:
    """Set 3D limits that hold ``points``, equal on every axis (see :func:`set_axes_equal`).

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        A 3D axes.
    points : array_like, shape (N, 3)
        Points [m] the limits must hold (reshaped to (N, 3)).
    margin : float, default 0.05
        Fraction of the largest range added on each side.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        ``ax``.

    Raises
    ------
    KinematicsError
        If ``ax`` is not a 3D axes.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    if not is_3d(ax):
        raise KinematicsError(f"ax must be a 3D axes (add_subplot(projection='3d')); got {type(ax).__name__}")
    lo, hi = points.min(axis=0), points.max(axis=0)
    ax.set_xlim3d(lo[0], hi[0])
    ax.set_ylim3d(lo[1], hi[1])
    ax.set_zlim3d(lo[2], hi[2])
    return set_axes_equal(ax, margin)


def drawn(ax: Any, gid: str) -> NDArray[np.float64]:
    """The coordinates that the artist with ``gid`` on ``ax`` draws, read back from matplotlib (not recomputed).

    When several artists share the gid, the first of ``artists(ax)`` is read.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        A 2D or 3D axes.
    gid : str
        The artist's gid, e.g. ``"triad:x"`` (see each plotting function's list of artists).

    Returns
    -------
    ndarray
        A line's points, shape (N, 2) or (N, 3); a patch's outline in data coordinates, shape (N, 2); a
        scatter's points, shape (N, 2) or (N, 3); a text's anchor, shape (2,) or (3,). Any other collection
        gives its offsets, which for a 3D surface or polygon (an ellipsoid, an arrowhead cone) are not its
        vertices.

    Raises
    ------
    KinematicsError
        If ``ax`` is not matplotlib axes, no artist on it has ``gid`` (the message lists the gids there), or the
        artist has no coordinates to read.
    """
    for artist in artists(ax):
        if artist.get_gid() == gid:
            return _coordinates(artist)
    raise KinematicsError(f"gid must name an artist on the axes, one of {gids(ax)}; got {gid!r}")


def _coordinates(artist: Any) -> NDArray[np.float64]:
    if hasattr(artist, "get_data_3d"):  # Line3D
        return np.column_stack([np.asarray(c, dtype=float) for c in artist.get_data_3d()])
    if hasattr(artist, "get_xydata"):  # Line2D
        return np.asarray(artist.get_xydata(), dtype=float)
    if hasattr(artist, "_offsets3d"):  # a 3D scatter
        return np.column_stack([np.asarray(c, dtype=float) for c in artist._offsets3d])
    if hasattr(artist, "get_patch_transform"):  # Polygon, Rectangle, Circle, Wedge …
        return np.asarray(artist.get_patch_transform().transform(artist.get_path().vertices), dtype=float)
    if hasattr(artist, "get_position_3d"):  # Text3D
        return np.asarray(artist.get_position_3d(), dtype=float)
    if hasattr(artist, "get_position"):  # Text
        return np.asarray(artist.get_position(), dtype=float)
    if hasattr(artist, "get_offsets"):  # a 2D scatter
        return np.asarray(artist.get_offsets(), dtype=float)
    raise KinematicsError(f"the artist {artist!r} has no coordinates to read")


def artists(ax: Any) -> list[Any]:
    """Every artist of ``ax``: its lines, then patches, collections and texts.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        A 2D or 3D axes.

    Returns
    -------
    list
        The artists, in the order above (each kind in the order it was added).

    Raises
    ------
    KinematicsError
        If ``ax`` is not matplotlib axes.
    """
    if not hasattr(ax, "lines") or not hasattr(ax, "texts"):
        raise KinematicsError(f"ax must be matplotlib axes; got {type(ax).__name__}")
    return [*ax.lines, *ax.patches, *ax.collections, *ax.texts]


def gids(ax: Any) -> list[str]:
    """The gids of the artists on ``ax``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        A 2D or 3D axes.

    Returns
    -------
    list of str
        The gids, in the order of ``artists(ax)``; artists without a gid are left out.

    Raises
    ------
    KinematicsError
        If ``ax`` is not matplotlib axes.
    """
    return [str(a.get_gid()) for a in artists(ax) if a.get_gid()]
