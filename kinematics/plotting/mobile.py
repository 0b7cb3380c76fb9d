"""Wheeled robots in the plane (§3.2): poses, paths, wheels with their axle lines, instantaneous centres of
rotation (Figs. 3.4–3.7), and the differential drive and bicycle with their arcs (Fig. 3.8)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..mobile import Bicycle, DifferentialDrive, Unicycle, instantaneous_center
from ..spatial import rot_2d
from ..validation import check_array, check_count, check_scalar
from ._axes import axes_for

PARALLEL_TOL = 1e-9
"""|sin| of the angle between two axle lines below which they count as parallel."""


def plot_pose_2d(
    ax: Any = None, q: ArrayLike = (0.0, 0.0, 0.0), size: float = 0.25, color: str = "k", alpha: float = 1.0,
    gid: str = "pose",
) -> Any:
    """Draw a planar pose as a filled triangle pointing along the heading.

    The tip lies ``size`` ahead of the position, the base 0.6 ``size`` behind it. Artist ``gid``: the
    triangle's outline, its tip first and last.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    q : array_like, shape (3,), default (0, 0, 0)
        The pose (x [m], y [m], θ [rad]).
    size : float, default 0.25
        Distance from the position to the tip [m], > 0.
    color : str, default "k"
        Matplotlib colour of the triangle.
    alpha : float, default 1.0
        Opacity of the outline, from 0 to 1 (the fill is 0.35 as opaque).
    gid : str, default "pose"
        The outline's gid.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``q`` is not finite or of a wrong shape, or ``size`` is not a number > 0.
    """
    x, y, theta = check_array(q, "q", (3,), batch=False)
    size = check_scalar(size, "size", positive=True)
    ax = axes_for(ax, 2)
    body = np.array([[1.0, 0.0], [-0.6, 0.5], [-0.6, -0.5], [1.0, 0.0]]) * size
    outline = body @ rot_2d(theta).T + [x, y]
    ax.fill(outline[:, 0], outline[:, 1], color=color, alpha=0.35 * alpha, lw=0)
    ax.plot(outline[:, 0], outline[:, 1], color=color, lw=1, alpha=alpha, gid=gid)
    return ax


def plot_path(
    ax: Any = None, path: ArrayLike = ((0.0, 0.0, 0.0),), every: int | None = None, size: float | None = None,
    color: str = "tab:blue", label: str | None = None, gid: str = "path",
) -> Any:
    """Draw a planar path of poses as a line through the positions, with a pose triangle every few samples.

    Artists: ``gid`` (the line) and ``f"{gid}:pose{k}"`` (the k-th triangle drawn, k from 0; see
    :func:`plot_pose_2d`).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    path : array_like, shape (N, 3)
        Poses (x [m], y [m], θ [rad]), N ≥ 1.
    every : int, optional
        A triangle at every ``every``-th pose from the first, ≥ 1; None draws about ten.
    size : float, optional
        Triangle size [m], > 0 (see :func:`plot_pose_2d`); None is 5 % of the path's larger extent in x or y.
    color : str, default "tab:blue"
        Matplotlib colour of the line and triangles.
    label : str, optional
        Legend entry of the line.
    gid : str, default "path"
        The line's gid, prefix of the triangles'.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, with equal scales.

    Raises
    ------
    KinematicsError
        If ``path`` is not finite, of a wrong shape or empty, ``every`` is not an integer ≥ 1, or ``size`` is
        not a number > 0.
    """
    P = check_array(path, "path", (None, 3), batch=False)
    if len(P) == 0:
        raise KinematicsError("path must hold at least one pose; got none")
    every = max(1, len(P) // 10) if every is None else check_count(every, "every")
    extent = max(float(np.ptp(P[:, 0])), float(np.ptp(P[:, 1])), 1e-3)
    size = 0.05 * extent if size is None else check_scalar(size, "size", positive=True)
    ax = axes_for(ax, 2)
    ax.plot(P[:, 0], P[:, 1], color=color, lw=1.5, label=label, gid=gid)
    for k, q in enumerate(P[::every]):
        plot_pose_2d(ax, q, size=size, color=color, gid=f"{gid}:pose{k}")
    ax.set_aspect("equal", adjustable="datalim")
    return ax


def _unit(v: ArrayLike, name: str) -> NDArray[np.float64]:
    v = check_array(v, name, (2,), batch=False)
    n = float(np.linalg.norm(v))
    if n == 0.0:
        raise KinematicsError(f"{name} must be a non-zero direction; got {v.tolist()}")
    return v / n


def plot_wheel(
    ax: Any = None, position: ArrayLike = (0.0, 0.0), y_axis: ArrayLike = (0.0, 1.0), length: float = 0.3,
    width: float = 0.08, color: str = "k", axle: bool = True, extent: float = 4.0, axle_color: str = "0.45",
    name: str | None = None, gid: str = "wheel",
) -> Any:
    """Draw a wheel seen from above, with its axle line: the line of its possible rotation centres.

    The wheel is a ``length`` × ``width`` rectangle along its rolling direction x = (y_y, −y_x); the axle line
    is p + t·y, ``|t| ≤ extent`` (chapter figure 3.6a). Artists: ``gid`` (the rectangle) and, when drawn,
    ``f"{gid}:axle"`` and ``f"{gid}:name"``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    position : array_like, shape (2,), default (0, 0)
        The wheel's contact point p [m].
    y_axis : array_like, shape (2,), default (0, 1)
        Axle direction y, non-zero (normalised here).
    length : float, default 0.3
        Length of the rectangle along the rolling direction [m], > 0.
    width : float, default 0.08
        Width of the rectangle along the axle [m], > 0.
    color : str, default "k"
        Matplotlib colour of the wheel.
    axle : bool, default True
        Draw the axle line (dashed).
    extent : float, default 4.0
        Half length of the axle line [m].
    axle_color : str, default "0.45"
        Matplotlib colour of the axle line.
    name : str, optional
        Text written beside the wheel.
    gid : str, default "wheel"
        The rectangle's gid, prefix of the others'.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``position`` or ``y_axis`` is not finite or of a wrong shape, ``y_axis`` is zero, or ``length`` or
        ``width`` is not a number > 0.
    """
    p = check_array(position, "position", (2,), batch=False)
    y = _unit(y_axis, "y_axis")
    x = np.array([y[1], -y[0]])
    ax = axes_for(ax, 2)
    h, w = 0.5 * check_scalar(length, "length", positive=True), 0.5 * check_scalar(width, "width", positive=True)
    corners = np.array([p - h * x - w * y, p + h * x - w * y, p + h * x + w * y, p - h * x + w * y])
    ax.fill(*np.vstack([corners, corners[:1]]).T, color=color, gid=gid, zorder=3)
    if axle:
        ends = np.array([p - extent * y, p + extent * y])
        ax.plot(ends[:, 0], ends[:, 1], "--", color=axle_color, lw=1, gid=f"{gid}:axle", zorder=1)
    if name:
        ax.text(*(p + 1.3 * h * x + 1.5 * w * y), name, fontsize=9, gid=f"{gid}:name")
    return ax


@dataclass(frozen=True)
class WheelLayout:
    """How a set of wheels may move (§3.2.2), as :func:`wheel_layout` finds it.

    Parameters
    ----------
    kind : {"centre", "axle", "translation", "immobilised"}
        "centre": every axle line passes through ``center`` (chapter figure 3.7a); "axle": all wheels on one
        axle line, any of whose points is a centre (figure 3.6d); "translation": parallel distinct axle lines,
        a rotation about a point at infinity (figure 3.6c); "immobilised": no common point (figure 3.7b).
    center : ndarray, shape (2,), or None
        The common centre [m] when ``kind`` is "centre", else None.
    pairwise : ndarray, shape (k, 2)
        The intersections [m] of the pairs of non-parallel axle lines (k = 0 when all are parallel).
    residual : ndarray, shape (2(n−1),)
        ``A t − b`` [m] of ``kinematics.mobile.instantaneous_center`` (Eqs. 3.19–3.24).
    """

    kind: str
    center: NDArray[np.float64] | None
    pairwise: NDArray[np.float64]
    residual: NDArray[np.float64]


def wheel_layout(positions: ArrayLike, y_axes: ArrayLike, tol: float = PARALLEL_TOL) -> WheelLayout:
    """Classify how wheels at given positions with given axle directions may move.

    The centre and residual are those of ``kinematics.mobile.instantaneous_center`` (Eqs. 3.19–3.24) for the
    normalised axle directions; when every pair of axle lines is parallel the kind is "axle" or "translation"
    and there is no centre.

    Parameters
    ----------
    positions : array_like, shape (n, 2)
        Wheel contact points [m], n ≥ 2.
    y_axes : array_like, shape (n, 2)
        Axle directions, non-zero.
    tol : float, default 1e-9
        ``|sin|`` of the angle between two axle lines below which they count as parallel (``PARALLEL_TOL``).

    Returns
    -------
    WheelLayout
        The kind of motion, the centre, the pairwise intersections and the residual.

    Raises
    ------
    KinematicsError
        If an argument is not finite or of a wrong shape, there are fewer than 2 wheels, or an axle direction
        is zero.
    """
    P = check_array(positions, "positions", (None, 2), batch=False)
    Y = np.array([_unit(y, f"y_axes[{i}]") for i, y in enumerate(check_array(y_axes, "y_axes", (len(P), 2),
                                                                                 batch=False))])
    result = instantaneous_center(P, Y)
    cross = Y[:, 0][:, None] * Y[:, 1][None, :] - Y[:, 1][:, None] * Y[:, 0][None, :]  # sin of the angle i → j
    pairs = []
    for i in range(len(P)):
        for j in range(i + 1, len(P)):
            if abs(cross[i, j]) > tol:
                # p_i − s y_i = p_j − t y_j, solved by Cramer's rule
                d = P[i] - P[j]
                s = (d[0] * Y[j, 1] - d[1] * Y[j, 0]) / cross[i, j]
                pairs.append(P[i] - s * Y[i])
    pairwise = np.array(pairs).reshape(-1, 2)
    parallel = bool(np.all(np.abs(cross) <= tol))
    if parallel:
        offsets = (P - P[0]) @ np.array([Y[0, 1], -Y[0, 0]])  # distances from wheel 1's axle line
        kind = "axle" if np.all(np.abs(offsets) <= 1e-9 * max(1.0, float(np.abs(P).max()))) else "translation"
        return WheelLayout(kind, None, pairwise, result.residual)
    if result.consistent:
        return WheelLayout("centre", result.center, pairwise, result.residual)
    return WheelLayout("immobilised", None, pairwise, result.residual)


_CAPTIONS = {
    "centre": "one common centre: the body turns about it",
    "axle": "one shared axle line: any of its points can be the centre",
    "translation": "parallel axle lines: they meet at infinity — translation only",
    "immobilised": "no common point: the wheels fight, the body cannot move",
}


def plot_icr(
    ax: Any = None, positions: ArrayLike = ((0.0, 0.0), (1.0, 0.0)), y_axes: ArrayLike = ((0.0, 1.0), (0.0, 1.0)),
    extent: float | None = None, body: bool = True, caption: bool = True, gid: str = "icr",
) -> Any:
    """Draw wheels, their axle lines and the instantaneous centre of rotation they share, if any.

    Also drawn: the rigid body joining the wheels and, when they share no centre and are immobilised, the
    pairwise intersections of their axle lines (chapter figures 3.6–3.7, Eqs. 3.19–3.24); the layout
    (:func:`wheel_layout`) is said in the title. Artists: ``f"{gid}:wheel{i}"``, ``f"{gid}:wheel{i}:axle"``
    and ``f"{gid}:wheel{i}:name"`` (i from 1), ``f"{gid}:center"`` (a star) and ``f"{gid}:spoke{i}"`` (wheel →
    centre) when there is one centre, ``f"{gid}:pairs"`` (crosses) when immobilised, and ``f"{gid}:body"``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    positions : array_like, shape (n, 2)
        Wheel contact points [m], n ≥ 2.
    y_axes : array_like, shape (n, 2)
        Axle directions, non-zero.
    extent : float, optional
        Half length of the axle lines [m], > 0; None reaches past the wheels and the centre.
    body : bool, default True
        Draw the body joining the wheels.
    caption : bool, default True
        Say the layout in the title.
    gid : str, default "icr"
        Prefix of the artists' gids.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, with equal scales and limits around the wheels and the centre.

    Raises
    ------
    KinematicsError
        If ``positions`` or ``y_axes`` is not finite or of a wrong shape, there are fewer than 2 wheels, an axle
        direction is zero, ``extent`` is not a number > 0, or ``ax`` is not 2D matplotlib axes.
    """
    P = check_array(positions, "positions", (None, 2), batch=False)
    layout = wheel_layout(P, y_axes)
    Y = np.array([_unit(y, f"y_axes[{i}]") for i, y in enumerate(np.asarray(y_axes, dtype=float))])
    ax = axes_for(ax, 2, planar=True)
    span = float(np.ptp(P, axis=0).max()) if len(P) > 1 else 1.0
    reach = [np.linalg.norm(layout.center - P, axis=1).max()] if layout.center is not None else []
    extent = check_scalar(extent, "extent", positive=True) if extent is not None else max(2.0 * span, *reach, 1.0) * 1.3
    size = 0.18 * max(span, 0.5)
    if body and len(P) > 1:
        ring = np.vstack([P, P[:1]]) if len(P) > 2 else P
        ax.plot(ring[:, 0], ring[:, 1], color="0.7", lw=4, zorder=0, gid=f"{gid}:body")
    for i, (p, y) in enumerate(zip(P, Y, strict=True), start=1):
        plot_wheel(ax, p, y, length=size, width=0.3 * size, extent=extent, name=str(i), gid=f"{gid}:wheel{i}")
    if layout.center is not None:
        for i, p in enumerate(P, start=1):
            ax.plot([p[0], layout.center[0]], [p[1], layout.center[1]], ":", color="tab:red", lw=1,
                    gid=f"{gid}:spoke{i}")
        ax.plot(*layout.center, "*", color="tab:red", ms=16, zorder=4, gid=f"{gid}:center", label="common centre")
    elif layout.kind == "immobilised" and len(layout.pairwise):
        ax.plot(layout.pairwise[:, 0], layout.pairwise[:, 1], "x", color="tab:red", ms=10, mew=2, zorder=4,
                gid=f"{gid}:pairs", label="pairwise intersections")
    if caption:
        ax.set_title(_CAPTIONS[layout.kind], fontsize=10)
    centre = layout.center if layout.center is not None else P.mean(axis=0)
    view = max(span, float(np.linalg.norm(centre - P.mean(axis=0)))) + 2.5 * size
    mid = 0.5 * (P.mean(axis=0) + centre)
    ax.set_xlim(mid[0] - 1.1 * view, mid[0] + 1.1 * view)
    ax.set_ylim(mid[1] - 1.1 * view, mid[1] + 1.1 * view)
    ax.set_aspect("equal")
    ax.set(xlabel="x [m]", ylabel="y [m]")
    return ax


def _view(ax: Any, points: NDArray[np.float64], margin: float) -> None:
    """Square limits around ``points`` (N, 2) plus ``margin`` [m], equal scales."""
    lo, hi = points.min(axis=0) - margin, points.max(axis=0) + margin
    mid, half = 0.5 * (lo + hi), 0.5 * float((hi - lo).max())
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_aspect("equal", adjustable="box")


def arc_center(q: ArrayLike, v: float, omega: float) -> NDArray[np.float64] | None:
    """The centre of the arc a body drives from a pose with constant speed and turn rate.

    Parameters
    ----------
    q : array_like, shape (3,)
        The pose (x [m], y [m], θ [rad]).
    v : float
        Speed along the heading [m/s].
    omega : float
        Turn rate ω [rad/s].

    Returns
    -------
    ndarray, shape (2,), or None
        ``(x, y) + (v/ω)·(−sin θ, cos θ)`` [m]: on the body y-axis at the signed radius r = v/ω = 1/κ
        (Eq. 3.18); None when ω = 0 (a straight line).

    Raises
    ------
    KinematicsError
        If ``q`` is not finite or of a wrong shape, or ``v`` or ``omega`` is not a finite number.
    """
    x, y, theta = check_array(q, "q", (3,), batch=False)
    v, omega = check_scalar(v, "v"), check_scalar(omega, "omega")
    if omega == 0.0:
        return None
    return np.array([x, y]) + v / omega * np.array([-np.sin(theta), np.cos(theta)])


def plot_arc(
    ax: Any = None, q: ArrayLike = (0.0, 0.0, 0.0), v: float = 1.0, omega: float = 0.5, duration: float = 2.0,
    n: int = 100, color: str = "tab:blue", center: bool = True, label: str | None = None, gid: str = "arc",
) -> Any:
    """Draw the path of a body driven from a pose with constant speed and turn rate, and its centre.

    The path is an arc of radius v/ω, a segment when ω = 0, sampled by exact steps of
    ``kinematics.mobile.Unicycle``; the centre is :func:`arc_center`'s. Artists: ``gid`` (the path, ``n``
    points) and, with ``center`` and ω ≠ 0, ``f"{gid}:center"`` and ``f"{gid}:radius"`` (centre → start).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    q : array_like, shape (3,), default (0, 0, 0)
        The start pose (x [m], y [m], θ [rad]).
    v : float, default 1.0
        Speed along the heading [m/s].
    omega : float, default 0.5
        Turn rate ω [rad/s].
    duration : float, default 2.0
        Time driven [s], ≥ 0.
    n : int, default 100
        Number of points of the path, ≥ 1 (at least 2 are drawn).
    color : str, default "tab:blue"
        Matplotlib colour of the path.
    center : bool, default True
        Draw the centre and the radius to the start.
    label : str, optional
        Legend entry of the path.
    gid : str, default "arc"
        The path's gid, prefix of the others'.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``q`` is not finite or of a wrong shape, ``v`` or ``omega`` is not a finite number, ``duration`` is
        negative, or ``n`` is not an integer ≥ 1.
    """
    q0 = check_array(q, "q", (3,), batch=False)
    duration = check_scalar(duration, "duration", nonnegative=True)
    n = check_count(n, "n")
    ax = axes_for(ax, 2)
    model = Unicycle()
    points = np.array([model.step(q0, [v, omega], t) for t in np.linspace(0.0, duration, max(2, n))])
    ax.plot(points[:, 0], points[:, 1], color=color, lw=2, label=label, gid=gid)
    c = arc_center(q0, v, omega)
    if center and c is not None:
        ax.plot(*c, "*", color="tab:red", ms=13, gid=f"{gid}:center")
        ax.plot([c[0], q0[0]], [c[1], q0[1]], ":", color="tab:red", lw=1, gid=f"{gid}:radius")
    return ax


def _default_duration(v: float, omega: float, reach: float) -> float:
    """Long enough to show the shape: a third of a turn, or the time to drive 3 × reach when ω = 0."""
    if abs(omega) > 1e-12:
        return min(2.0 * np.pi / 3.0 / abs(omega), 3.0 * reach / max(abs(v), 1e-9)) if abs(v) > 1e-12 else 1.0
    return 3.0 * reach / max(abs(v), 1e-9) if abs(v) > 1e-12 else 0.0


def plot_differential_drive(
    ax: Any = None, b: float = 0.4, v_l: float = 0.6, v_r: float = 1.0, q: ArrayLike = (0.0, 0.0, 0.0),
    duration: float | None = None, gid: str = "diffdrive",
) -> Any:
    """Draw a differential drive, its centre of rotation and the arcs it drives, chapter figure 3.8a.

    The wheels with their velocities on their common axle line, the centre at r = v/ω on it (Eqs. 3.35–3.41),
    and the arcs that the body origin (radius r) and the wheels (radii r ∓ b/2, Eqs. 3.36–3.37) drive in
    ``duration``. Artists: ``f"{gid}:left"``, ``f"{gid}:right"`` (the wheels), ``f"{gid}:axle"``,
    ``f"{gid}:path"`` (the body origin's), ``f"{gid}:left-path"``, ``f"{gid}:right-path"`` and, when ω ≠ 0,
    ``f"{gid}:center"`` and ``f"{gid}:radius"`` (body origin → centre).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    b : float, default 0.4
        Track width [m], the distance between the wheels; > 0.
    v_l, v_r : float
        Ground speeds of the left and right wheels [m/s]; default 0.6 and 1.0.
    q : array_like, shape (3,), default (0, 0, 0)
        The start pose (x [m], y [m], θ [rad]) of the body origin, midway between the wheels.
    duration : float, optional
        Time driven [s], ≥ 0; None is the shorter of a third of a turn and the time to drive 9 b (1 s when
        turning on the spot, 0 when standing).
    gid : str, default "diffdrive"
        Prefix of the artists' gids.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, with equal scales and a legend.

    Raises
    ------
    KinematicsError
        If ``b`` is not a number > 0, a speed is not a finite number, ``q`` is not finite or of a wrong shape,
        or ``duration`` is negative.
    """
    drive = DifferentialDrive(b)
    q0 = check_array(q, "q", (3,), batch=False)
    v, omega = (float(x) for x in drive.forward(check_scalar(v_l, "v_l"), check_scalar(v_r, "v_r")))
    T = _default_duration(v, omega, b * 3) if duration is None else check_scalar(duration, "duration", nonnegative=True)
    ax = axes_for(ax, 2)
    R = rot_2d(q0[2])
    x_b, y_b = R[:, 0], R[:, 1]
    p = q0[:2]
    body = np.array([p + 0.35 * b * x_b + 0.6 * b * y_b, p - 0.55 * b * x_b + 0.6 * b * y_b,
                     p - 0.55 * b * x_b - 0.6 * b * y_b, p + 0.35 * b * x_b - 0.6 * b * y_b])
    ax.fill(*np.vstack([body, body[:1]]).T, color="0.85", ec="0.4", zorder=0)
    c = arc_center(q0, v, omega)
    extent = max(2.0 * b, abs(v / omega) + b if c is not None else 0.0)
    plot_wheel(ax, p + 0.5 * b * y_b, y_b, length=0.5 * b, width=0.12 * b, axle=False, gid=f"{gid}:left")
    plot_wheel(ax, p - 0.5 * b * y_b, y_b, length=0.5 * b, width=0.12 * b, axle=False, gid=f"{gid}:right")
    ends = np.array([p - 1.1 * extent * y_b, p + 1.1 * extent * y_b])
    ax.plot(ends[:, 0], ends[:, 1], "--", color="0.45", lw=1, gid=f"{gid}:axle")
    top = max(abs(v_l), abs(v_r), 1e-9)
    for sign, speed, colour in ((1.0, v_l, "tab:green"), (-1.0, v_r, "tab:orange")):
        start = p + sign * 0.5 * b * y_b
        if speed != 0.0:  # the wheel's velocity, 0.8 b long for the faster wheel
            ax.annotate("", xy=tuple(start + 0.8 * b * speed / top * x_b), xytext=tuple(start),
                        arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 2})
    model = Unicycle()
    times = np.linspace(0.0, T, 120)
    path = np.array([model.step(q0, [v, omega], t) for t in times])
    ax.plot(path[:, 0], path[:, 1], color="tab:blue", lw=2, gid=f"{gid}:path", label="body origin")
    for side, sign, colour in (("left", 1.0, "tab:green"), ("right", -1.0, "tab:orange")):
        wheel_path = path[:, :2] + sign * 0.5 * b * np.column_stack([-np.sin(path[:, 2]), np.cos(path[:, 2])])
        symbol, speed = ("ℓ", v_l) if side == "left" else ("r", v_r)
        ax.plot(wheel_path[:, 0], wheel_path[:, 1], color=colour, lw=1.2, gid=f"{gid}:{side}-path",
                label=f"{side} wheel ($v_{symbol}$ = {speed:.2f} m/s)")
    if c is not None:
        ax.plot(*c, "*", color="tab:red", ms=14, gid=f"{gid}:center", label=f"centre, r = v/ω = {v / omega:.3f} m")
        ax.plot([p[0], c[0]], [p[1], c[1]], color="tab:red", lw=1, gid=f"{gid}:radius")
    ax.set_title(f"differential drive: v = {v:.3f} m/s, ω = {omega:.3f} rad/s", fontsize=10)
    _view(ax, np.vstack([body, path[:, :2], *([c] if c is not None else [])]), 0.9 * b)
    ax.set(xlabel="x [m]", ylabel="y [m]")
    ax.legend(fontsize=8, loc="best")
    return ax


def plot_bicycle(
    ax: Any = None, b: float = 1.2, v: float = 1.0, alpha: float = 0.4, q: ArrayLike = (0.0, 0.0, 0.0),
    duration: float | None = None, gid: str = "bicycle",
) -> Any:
    """Draw a bicycle (the Ackermann half model), its centre of rotation and the arc it drives, chapter figure 3.8b.

    Both axle lines, their intersection (the centre), the right triangle rear wheel – front wheel – centre
    with legs b and r and hypotenuse h (b = h sin α, r = h cos α, Eqs. 3.44–3.45; the angle at the centre is
    α), and the arc of the rear wheel (ω = v tan α / b, Eq. 3.46) in ``duration``. Artists: ``f"{gid}:rear"``,
    ``f"{gid}:front"`` (the wheels, with ``f"{gid}:rear:axle"``, ``f"{gid}:front:axle"``), ``f"{gid}:path"``
    and, when α ≠ 0, ``f"{gid}:center"``, ``f"{gid}:triangle"`` (rear, front, centre, rear), ``f"{gid}:alpha"``
    (the arc of α at the centre) and the labels ``f"{gid}:label:b"``, ``":r"``, ``":h"``, ``":α"``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    b : float, default 1.2
        Wheelbase [m], from the rear to the front wheel; > 0.
    v : float, default 1.0
        Speed of the rear wheel [m/s].
    alpha : float, default 0.4
        Steering angle of the front wheel [rad], in (−π/2, π/2).
    q : array_like, shape (3,), default (0, 0, 0)
        The start pose (x [m], y [m], θ [rad]) of the rear wheel, the body origin.
    duration : float, optional
        Time driven [s], ≥ 0; None is the shorter of a third of a turn and the time to drive 6 b (0 when
        v = 0).
    gid : str, default "bicycle"
        Prefix of the artists' gids.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, with equal scales and a legend.

    Raises
    ------
    KinematicsError
        If ``b`` is not a number > 0, ``alpha`` is not in (−π/2, π/2), ``v`` is not a finite number, ``q`` is
        not finite or of a wrong shape, ``duration`` is negative, or ``ax`` is not 2D matplotlib axes.
    """
    bike = Bicycle(b)
    alpha = check_scalar(alpha, "alpha")
    if not abs(alpha) < np.pi / 2:
        raise KinematicsError(f"alpha must be a steering angle in (−π/2, π/2) [rad]; got {alpha}")
    q0 = check_array(q, "q", (3,), batch=False)
    v = check_scalar(v, "v")
    omega = float(bike.omega(v, alpha))
    ax = axes_for(ax, 2, planar=True)
    R = rot_2d(q0[2])
    x_b, y_b = R[:, 0], R[:, 1]
    rear, front = q0[:2], q0[:2] + b * x_b
    y_front = R @ np.array([-np.sin(alpha), np.cos(alpha)])
    r = b / np.tan(alpha) if alpha != 0.0 else np.inf
    extent = min(abs(r) * 1.3 + b, 12.0 * b) if np.isfinite(r) else 2.0 * b
    ax.plot(*np.vstack([rear, front]).T, color="tab:red", lw=3, zorder=2)  # the frame joining the wheels
    plot_wheel(ax, rear, y_b, length=0.35 * b, width=0.08 * b, extent=extent, gid=f"{gid}:rear", name="rear")
    plot_wheel(ax, front, y_front, length=0.35 * b, width=0.08 * b, extent=extent * 1.2, gid=f"{gid}:front",
               name="front")
    T = _default_duration(v, omega, 2 * b) if duration is None else check_scalar(duration, "duration", nonnegative=True)
    path = np.array([bike.step(q0, [v, omega], t) for t in np.linspace(0.0, T, 120)])
    ax.plot(path[:, 0], path[:, 1], color="tab:blue", lw=2, gid=f"{gid}:path", label="rear wheel")
    if np.isfinite(r):
        c = rear + r * y_b
        ax.plot(*c, "*", color="tab:red", ms=14, zorder=4, gid=f"{gid}:center",
                label=f"centre: r = b/tan α = {r:.3f} m, ω = {omega:.3f} rad/s")
        triangle = np.array([rear, front, c, rear])
        ax.fill(triangle[:, 0], triangle[:, 1], color="tab:purple", alpha=0.12, lw=0)
        ax.plot(triangle[:, 0], triangle[:, 1], color="tab:purple", lw=1.2, gid=f"{gid}:triangle")
        h = float(np.hypot(b, r))
        centroid = triangle[:3].mean(axis=0)
        for name, (p1, p2) in (("b", (rear, front)), ("r", (rear, c)), ("h", (front, c))):
            mid = 0.5 * (p1 + p2)
            out = mid - centroid
            ax.text(*(mid + 0.12 * b * out / max(float(np.linalg.norm(out)), 1e-12)), name, color="tab:purple",
                    fontsize=12, ha="center", va="center", gid=f"{gid}:label:{name}")
        # α at the centre, between the legs towards the rear wheel (r) and towards the front wheel (h)
        to_rear, to_front = (rear - c) / abs(r), (front - c) / h
        start = np.arctan2(to_rear[1], to_rear[0])
        turn = np.arctan2(to_rear[0] * to_front[1] - to_rear[1] * to_front[0], to_rear @ to_front)
        t = start + np.linspace(0.0, turn, 30)
        radius = 0.25 * min(abs(r), h)
        ax.plot(c[0] + radius * np.cos(t), c[1] + radius * np.sin(t), color="tab:purple", lw=1.5,
                gid=f"{gid}:alpha")
        mid = start + 0.5 * turn
        ax.text(c[0] + 1.5 * radius * np.cos(mid), c[1] + 1.5 * radius * np.sin(mid), "α", color="tab:purple",
                fontsize=12, ha="center", va="center", gid=f"{gid}:label:α")
    ax.set_title(f"bicycle: α = {np.degrees(alpha):.1f}°, v = {v:.2f} m/s → ω = v tan α / b = {omega:.3f} rad/s",
                 fontsize=10)
    shown = [rear, front, path[:, :2]] + ([rear + r * y_b] if np.isfinite(r) and abs(r) < 12.0 * b else [])
    _view(ax, np.vstack(shown), 0.6 * b)
    ax.set(xlabel="x [m]", ylabel="y [m]")
    ax.legend(fontsize=8, loc="best")
    return ax
