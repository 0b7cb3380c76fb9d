"""Planar arms: the geometric inverse kinematics of a 2R arm (Figs. 3.25–3.26) and vectors (velocities, Figs.
3.27–3.29)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..closed_form import planar_2r_ik_geometric
from ..spatial.angles import wrap_angle
from ..validation import check_array, check_scalar
from ._axes import axes_for, is_3d
from .chains import plot_chain

ANGLE_SHOWN = 1e-6
"""Angles [rad] below this are drawn (a zero-length arc) but not labelled: on the boundary of the workspace ψ = 0."""


def _arc_2d(ax: Any, centre: np.ndarray, radius: float, start: float, turn: float, colour: str, gid: str) -> None:
    t = start + np.linspace(0.0, turn, 40)
    ax.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), color=colour, lw=1.5, gid=gid)


def plot_2r_ik_geometry(
    ax: Any = None, l1: float = 0.5, l2: float = 0.5, x: float = 0.6, y: float = 0.4, gid: str = "ik",
) -> Any:
    """Draw the geometric inverse kinematics of a planar 2R arm reaching (x, y), chapter figures 3.25–3.26.

    Both solutions (the alternate one dashed), the triangle base – elbow – hand with sides l1, l2 and
    r = √(x² + y²), and the angles of Eqs. 3.185–3.189 for the solution drawn solid: β = atan2(y, x) (3.187),
    ψ between link 1 and the line to the hand (3.188), and the elbow's inner angle 180° + θ2 (3.185), so that
    θ1 = β ± ψ (3.189). ``closed_form.planar_2r_ik_geometric`` gives the angles.

    Artists: ``f"{gid}:solution0"`` (θ2 ≤ 0, solid) and ``f"{gid}:solution1"`` (the base, elbow and hand of
    each solution; one only on the workspace boundary), ``f"{gid}:reach"`` (base → hand), the arcs
    ``f"{gid}:beta"`` and ``f"{gid}:psi"`` at the base and ``f"{gid}:elbow"`` at the elbow, and the labels
    ``f"{gid}:label:β"``, ``f"{gid}:label:ψ"`` (only of the angles that are not zero: on the boundary of the
    workspace ψ = 0) and ``f"{gid}:label:elbow"``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The 2D axes to draw on; None makes a new figure.
    l1, l2 : float, default 0.5
        Link lengths [m], > 0.
    x, y : float
        The hand's target [m]; default (0.6, 0.4).
    gid : str, default "ik"
        Prefix of the artists' gids.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on, with equal scales and a legend of the solutions' angles [rad].

    Raises
    ------
    UnreachableError
        If (x, y) lies outside the workspace annulus ``|l1 − l2| ≤ r ≤ l1 + l2``.
    KinematicsError
        If a length is not a number > 0, ``x`` or ``y`` is not a finite number, or ``ax`` is not 2D matplotlib
        axes.
    """
    l1, l2 = check_scalar(l1, "l1", positive=True), check_scalar(l2, "l2", positive=True)
    x, y = check_scalar(x, "x"), check_scalar(y, "y")
    solutions = sorted(planar_2r_ik_geometric(l1, l2, x, y), key=lambda s: s[1])  # θ2 ≤ 0 first
    ax = axes_for(ax, 2, planar=True)
    hand = np.array([x, y])
    for k, (t1, t2) in enumerate(solutions):
        elbow = l1 * np.array([np.cos(t1), np.sin(t1)])
        plot_chain(ax, np.array([[0.0, 0.0], elbow, hand]), color="tab:orange", lw=3.0 if k == 0 else 2.0,
                   linestyle="-" if k == 0 else "--", alpha=1.0 if k == 0 else 0.7, gid=f"{gid}:solution{k}",
                   label=f"θ1 = {t1:.3f}, θ2 = {t2:.3f} rad" + (" (alternate)" if k else ""))
    ax.plot([0.0, x], [0.0, y], ":", color="0.3", lw=1.2, gid=f"{gid}:reach")
    r = float(np.hypot(x, y))
    beta = float(np.arctan2(y, x))
    t1, t2 = solutions[0]
    psi = float(wrap_angle(t1 - beta))  # θ1 = β + ψ when θ2 < 0 (Eq. 3.189), ψ the short way round
    _arc_2d(ax, np.zeros(2), 0.25 * r, 0.0, beta, "tab:blue", f"{gid}:beta")
    _arc_2d(ax, np.zeros(2), 0.4 * r, beta, psi, "tab:purple", f"{gid}:psi")
    ax.axhline(0.0, color="0.8", lw=0.8, zorder=0)
    if abs(beta) > ANGLE_SHOWN:  # a zero angle gets no label (it would sit on the arm)
        ax.text(0.3 * r * np.cos(beta / 2), 0.3 * r * np.sin(beta / 2), "β", color="tab:blue", fontsize=12,
                gid=f"{gid}:label:β")
    if abs(psi) > ANGLE_SHOWN:
        ax.text(0.47 * r * np.cos(beta + psi / 2), 0.47 * r * np.sin(beta + psi / 2), "ψ", color="tab:purple",
                fontsize=12, gid=f"{gid}:label:ψ")
    elbow = l1 * np.array([np.cos(t1), np.sin(t1)])
    to_base, to_hand = -elbow, hand - elbow
    start = float(np.arctan2(to_base[1], to_base[0]))
    inner = float(np.arctan2(to_base[0] * to_hand[1] - to_base[1] * to_hand[0], to_base @ to_hand))
    _arc_2d(ax, elbow, 0.18 * min(l1, l2), start, inner, "tab:green", f"{gid}:elbow")
    ax.text(*(elbow + 0.3 * min(l1, l2) * np.array([np.cos(start + inner / 2), np.sin(start + inner / 2)])),
            "180° + θ2", color="tab:green", fontsize=9, ha="center", gid=f"{gid}:label:elbow")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set(xlabel="x [m]", ylabel="y [m]")
    ax.legend(fontsize=8, loc="best")
    return ax


HEAD_LENGTH = 0.2
"""Length of a 3D arrowhead, as a fraction of the arrow (at least :data:`HEAD_MIN` of the axes' span)."""
HEAD_MIN = 0.05
HEAD_WIDTH = 0.35
"""Radius of a 3D arrowhead's cone, as a fraction of its length."""


def _cone_head(ax: Any, origin: np.ndarray, tip: np.ndarray, color: str, gid: str) -> None:
    """A filled cone at ``tip`` pointing from ``origin``: seen from any direction (a quiver's two-line head vanishes
    when the view looks along the arrow's plane). Its length is :data:`HEAD_LENGTH` of the arrow, at least
    :data:`HEAD_MIN` of the axes' current span, at most half the arrow."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]  # no stubs

    v = tip - origin
    length = float(np.linalg.norm(v))
    if length == 0.0:
        return
    span = max(float(np.ptp(lim)) for lim in (ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()))
    head = min(max(HEAD_LENGTH * length, HEAD_MIN * span), 0.5 * length)
    u = v / length
    a = np.cross(u, [1.0, 0.0, 0.0] if abs(u[0]) < 0.9 else [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(u, a)
    t = np.linspace(0.0, 2.0 * np.pi, 13)
    rim = tip - head * u + HEAD_WIDTH * head * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b)
    faces = [[tip, rim[k], rim[k + 1]] for k in range(12)] + [list(rim[:-1])]
    cone = Poly3DCollection(faces, facecolors=color, edgecolors=color, linewidths=0.3, gid=gid)
    ax.add_collection3d(cone, autolim=False)  # the shaft already holds the limits (autolim breaks them in mpl 3.11)


def plot_vector(
    ax: Any = None, origin: ArrayLike = (0.0, 0.0), vector: ArrayLike = (1.0, 0.0), scale: float = 1.0,
    color: str = "tab:red", label: str | None = None, lw: float = 2.0, gid: str = "vector",
) -> Any:
    """Draw a vector (a velocity, an angular velocity, a force …) as an arrow from ``origin``.

    The arrow runs from ``origin`` to ``origin + scale·vector``. On 3D axes it is a segment with a cone for a
    head (a planar vector lies in the plane z = 0); on 2D axes a segment with an arrowhead (a 3D vector shows
    its x, y: a top view).

    Artists: ``gid`` (the segment origin → origin + scale·vector) and, on 3D axes, ``f"{gid}:head"`` (the cone).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The axes to draw on; None makes a new figure, 3D for a 3-component ``origin``.
    origin : array_like, shape (2,) or (3,), default (0, 0)
        Tail of the arrow; its length sets the dimension.
    vector : array_like, shape (2,) or (3,), default (1, 0)
        The vector, of as many components as ``origin``.
    scale : float, default 1.0
        Arrow length per unit of the vector's length (e.g. [m] per [m/s]), > 0.
    color : str, default "tab:red"
        Matplotlib colour of the arrow and its label.
    label : str, optional
        Text written at the tip.
    lw : float, default 2.0
        Line width [pt].
    gid : str, default "vector"
        The segment's gid, prefix of the head's.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``origin`` or ``vector`` is not finite or of a wrong shape, ``scale`` is not a number > 0, or ``ax``
        is not matplotlib axes.
    """
    o = np.asarray(origin, dtype=float)
    dim = 3 if o.shape == (3,) else 2
    o = check_array(o, "origin", (dim,), batch=False)
    v = check_array(vector, "vector", (dim,), batch=False)
    scale = check_scalar(scale, "scale", positive=True)
    ax = axes_for(ax, dim if ax is None else 2)  # given axes of either kind: a 3D vector projects onto 2D ones
    tip = o + scale * v
    if is_3d(ax):
        o3, tip3 = (np.append(o, 0.0), np.append(tip, 0.0)) if dim == 2 else (o, tip)
        ax.plot(*np.column_stack([o3, tip3]), color=color, lw=lw, gid=gid)
        _cone_head(ax, o3, tip3, color, f"{gid}:head")
        if label:
            ax.text(*tip3, label, color=color, fontsize=10)
        return ax
    o, tip = o[:2], tip[:2]  # a 3D vector's top view
    ax.plot([o[0], tip[0]], [o[1], tip[1]], color=color, lw=lw, gid=gid)
    ax.annotate("", xy=tuple(tip), xytext=tuple(o + 0.8 * (tip - o)),
                arrowprops={"arrowstyle": "-|>", "color": color, "lw": lw})
    if label:
        ax.text(*tip, " " + label, color=color, fontsize=10, va="center")
    return ax
