"""Kinematic chains: a robot's skeleton at q, a DH table's frames, and the four steps of one DH link (Fig. 3.21)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..spatial import make_transform, rot_x, rot_z
from ..validation import ROBOT, check_array, check_kind, check_scalar
from ._axes import axes_for, fit_3d, is_3d
from .frames import plot_transform

if TYPE_CHECKING:
    from ..dh import DHTable
    from ..robot import Robot


def _points(points: ArrayLike, name: str = "points") -> NDArray[np.float64]:
    """(n, 2) or (n, 3) points, or the origins of (n, 4, 4) transforms."""
    array = np.asarray(points, dtype=float)
    if array.ndim == 3 and array.shape[1:] == (4, 4):
        return check_array(array, name, (None, 4, 4), batch=False)[:, :3, 3]
    if array.ndim == 2 and array.shape[1] in (2, 3):
        return check_array(array, name, (None, array.shape[1]), batch=False)
    raise KinematicsError(f"{name} must be (n, 2) or (n, 3) points or (n, 4, 4) transforms; got shape {array.shape}")


def plot_chain(
    ax: Any = None,
    points: ArrayLike = ((0.0, 0.0),),
    color: str = "tab:orange",
    lw: float = 3.0,
    joints: bool = True,
    alpha: float = 1.0,
    label: str | None = None,
    linestyle: str = "-",
    gid: str = "chain",
) -> Any:
    """Draw a chain of links through joint positions as one polyline with a dot at every joint.

    2D points go on 2D axes and 3D points on 3D axes; 3D points on 2D axes draw their x, y (a top view), 2D
    points on 3D axes lie in the plane z = 0. Artist ``gid``: the polyline.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The axes to draw on; None makes a new figure of the points' dimension.
    points : array_like, shape (n, 2), (n, 3) or (n, 4, 4)
        Joint positions [m], or frames (their origins are used).
    color : str, default "tab:orange"
        Matplotlib colour of the links.
    lw : float, default 3.0
        Line width [pt]; the joint dots are twice as large.
    joints : bool, default True
        Draw a dot at every point.
    alpha : float, default 1.0
        Opacity, from 0 to 1.
    label : str, optional
        Legend entry.
    linestyle : str, default "-"
        Matplotlib line style, e.g. ``"--"``.
    gid : str, default "chain"
        The polyline's gid.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``points`` is not finite or not of one of the shapes above, or ``ax`` is not matplotlib axes.
    """
    P = _points(points)
    ax = axes_for(ax, P.shape[1] if ax is None else 2)  # given axes of either kind: 3D points project onto 2D ones
    marker = "o" if joints else None
    if is_3d(ax):
        P3 = np.column_stack([P, np.zeros(len(P))]) if P.shape[1] == 2 else P
        ax.plot(*P3.T, linestyle, color=color, lw=lw, marker=marker, ms=2 * lw, alpha=alpha, label=label, gid=gid,
                markerfacecolor="white", markeredgecolor="0.2")
    else:
        ax.plot(P[:, 0], P[:, 1], linestyle, color=color, lw=lw, marker=marker, ms=2 * lw, alpha=alpha, label=label,
                gid=gid, markerfacecolor="white", markeredgecolor="0.2")
    return ax


def skeleton_points(robot: Robot, q: ArrayLike, frame: str | None = None) -> NDArray[np.float64]:
    """The polyline a skeleton drawing of a robot follows, from the world origin to a frame.

    Parameters
    ----------
    robot : Robot
        The robot.
    q : array_like, shape (dof,)
        Joint coordinates [rad or m].
    frame : str, optional
        The last point's frame; None is ``robot.ee_frame``.

    Returns
    -------
    ndarray, shape (k, 3)
        [m] The world origin, the origin of every joint on the path from the root to ``frame`` (root first),
        and the origin of ``frame``, in world coordinates; a point that coincides with the one before (a
        wrist's joints) is kept once.

    Raises
    ------
    KinematicsError
        If ``frame`` is not a frame of the robot or ``q`` is not a valid configuration.
    """
    model = check_kind(robot, "robot", *ROBOT).model
    frame = robot.ee_frame if frame is None else frame
    fid = robot.frame_id(frame)
    pin_frame = model.frames[fid]
    joint = int(pin_frame.parentJoint if hasattr(pin_frame, "parentJoint") else pin_frame.parent)
    path = []
    while joint > 0:
        path.append(joint)
        joint = int(model.parents[joint])
    poses = robot.fk_frames(q)
    points = [np.zeros(3)]
    for j in reversed(path):
        name = str(model.names[j])
        p = poses[name][:3, 3] if name in poses else robot.fk(q, name)[:3, 3]
        points.append(p)
    points.append(poses[frame][:3, 3])
    out = [points[0]]
    for p in points[1:]:
        if np.linalg.norm(p - out[-1]) > 1e-12:  # coincident origins (a wrist's joints) drawn once
            out.append(p)
    return np.array(out)


def plot_robot(
    ax: Any = None,
    robot: Robot | None = None,
    q: ArrayLike | None = None,
    frame: str | None = None,
    triads: bool = True,
    s: float | None = None,
    color: str = "tab:orange",
    lw: float = 3.0,
    alpha: float = 1.0,
    label: str | None = None,
    gid: str = "robot",
) -> Any:
    """Draw a robot at a configuration as a skeleton (:func:`skeleton_points`), with the world and ``frame`` triads.

    On 3D axes (the default) the robot is drawn in space, and the limits are fitted to it when the axes
    autoscale; on 2D axes its top view (x, y) is drawn, without triads. Artists: ``gid`` (the skeleton),
    ``f"{gid}:base:x"`` … (the world triad) and ``f"{gid}:ee:x"`` … (the triad of ``frame``).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        The axes to draw on; None makes a new 3D figure.
    robot : Robot
        The robot to draw (required; None or a name is an error: ``kin.load(name)`` makes the Robot).
    q : array_like, shape (dof,), optional
        Joint coordinates [rad or m]; None is ``robot.neutral()``.
    frame : str, optional
        The skeleton's last frame, which gets a triad; None is ``robot.ee_frame``.
    triads : bool, default True
        Draw the world and ``frame`` triads (3D axes only).
    s : float, optional
        Triad length [m], > 0; None is a tenth of the skeleton's length (at least 1 mm).
    color : str, default "tab:orange"
        Matplotlib colour of the skeleton.
    lw : float, default 3.0
        Line width of the skeleton [pt].
    alpha : float, default 1.0
        Opacity of the skeleton and triads, from 0 to 1.
    label : str, optional
        Legend entry of the skeleton.
    gid : str, default "robot"
        The skeleton's gid, prefix of the triads'.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``robot`` is not a Robot, ``q`` is not a valid configuration, ``frame`` is unknown, ``s`` is not a
        number > 0, or ``ax`` is not matplotlib axes.
    """
    check_kind(robot, "robot", *ROBOT)
    assert robot is not None  # for mypy: check_kind refused None
    q = robot.neutral() if q is None else q
    P = skeleton_points(robot, q, frame)
    ax = axes_for(ax, 3 if ax is None else 2)  # given axes of either kind: a 2D one shows the x-y projection
    plot_chain(ax, P if is_3d(ax) else P[:, :2], color=color, lw=lw, alpha=alpha, label=label, gid=gid)
    length = float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum())
    s = check_scalar(s, "s", positive=True) if s is not None else max(0.1 * length, 1e-3)
    if triads and is_3d(ax):
        plot_transform(ax, np.eye(4), s=s, gid=f"{gid}:base", alpha=alpha)
        plot_transform(ax, robot.fk(q, frame), s=s, gid=f"{gid}:ee", alpha=alpha)
    if is_3d(ax) and ax.get_autoscale_on():
        fit_3d(ax, np.vstack([P, P + s, P - s]))
    return ax


def plot_dh_frames(
    ax: Any = None, table: DHTable | None = None, q: ArrayLike | None = None, s: float = 0.1,
    names: bool = True, color: str = "tab:orange", gid: str = "dh",
) -> Any:
    """Draw the frames {0} … {n} of a DH table as triads joined by the links, chapter equation 3.159.

    The frames are ``table.frames(q)`` (the base applied, the tool not); the limits are fitted to them when
    the axes autoscale. Artists: ``gid`` (the chain of origins) and ``f"{gid}:frame{i}:x"`` … (the triads).

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        The 3D axes to draw on; None makes a new figure.
    table : DHTable
        The DH table (required; None, a name or a Robot is an error: ``kin.robot_to_dh(robot)`` gives a Robot's).
    q : array_like, shape (dof,), optional
        Joint coordinates [rad or m]; None is zeros.
    s : float, default 0.1
        Triad length [m], > 0.
    names : bool, default True
        Write {i} at the origin of frame i.
    color : str, default "tab:orange"
        Matplotlib colour of the links.
    gid : str, default "dh"
        The chain's gid, prefix of the triads'.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``table`` is not a DHTable, ``q`` is not finite or does not hold ``table.dof`` values, ``s`` is not
        a number > 0, or ``ax`` is a 2D axes.
    """
    check_kind(table, "table", ("links", "dof", "frames"), "a DHTable (a Robot's: kin.robot_to_dh(robot))")
    assert table is not None  # for mypy: check_kind refused None
    q = np.zeros(table.dof) if q is None else q
    frames = table.frames(q)
    ax = axes_for(ax, 3)
    plot_chain(ax, np.array(frames), color=color, gid=gid, lw=2.0)
    for i, H in enumerate(frames):
        plot_transform(ax, H, s=s, name=f"{{{i}}}" if names else None, gid=f"{gid}:frame{i}")
    if ax.get_autoscale_on():
        P = np.array([H[:3, 3] for H in frames])
        fit_3d(ax, np.vstack([P, P + s, P - s]))
    return ax


def dh_steps(a: float, alpha: float, d: float, theta: float) -> list[NDArray[np.float64]]:
    """The five frames of the standard DH construction (chapter equation 3.162), from frame {i−1} to {i}.

    The four steps: turn about z_{i−1} by θ, slide along it by d, slide along the new x (the common normal)
    by a, turn about that x by α.

    Parameters
    ----------
    a : float
        Link length [m], along the common normal.
    alpha : float
        Link twist [rad], about the common normal.
    d : float
        Link offset [m], along z_{i−1}.
    theta : float
        Joint angle [rad], about z_{i−1}.

    Returns
    -------
    list of ndarray, shape (4, 4)
        ``[I, Rz(θ), Rz(θ)Tz(d), Rz(θ)Tz(d)Tx(a), Rz(θ)Tz(d)Tx(a)Rx(α)]``, each in frame {i−1} (the first is
        {i−1} itself, the last the link's transform, frame {i}).

    Raises
    ------
    KinematicsError
        If a parameter is not a finite number.
    """
    a, alpha = check_scalar(a, "a"), check_scalar(alpha, "alpha")
    d, theta = check_scalar(d, "d"), check_scalar(theta, "theta")
    steps = [make_transform(rot_z(theta)), make_transform(p=[0.0, 0.0, d]), make_transform(p=[a, 0.0, 0.0]),
             make_transform(rot_x(alpha))]
    frames = [np.eye(4)]
    for H in steps:
        frames.append(frames[-1] @ H)
    return frames


def _arc(centre: NDArray[np.float64], u: NDArray[np.float64], w: NDArray[np.float64], angle: float,
         radius: float, n: int = 40) -> NDArray[np.float64]:
    """(n, 3) points of the arc centre + radius (cos t u + sin t w), t from 0 to angle (u ⟂ w unit vectors)."""
    t = np.linspace(0.0, angle, n)[:, None]
    return centre + radius * (np.cos(t) * u + np.sin(t) * w)


def plot_dh_construction(
    ax: Any = None, a: float = 0.4, alpha: float = 0.8, d: float = 0.3, theta: float = 0.6, s: float = 0.2,
    upto: int = 4, intermediate: bool = True, gid: str = "dh",
) -> Any:
    """Draw the construction of one standard DH link (chapter figure 3.21), step by step.

    The axes z_{i−1} and z_i of two joints (skew lines in general), their common normal x_i, and the four
    parameters: θ (turn about z_{i−1} from x_{i−1} to x_i), d (slide along z_{i−1}), a (length of the common
    normal) and α (turn about x_i from z_{i−1} to z_i). The frames {i−1} and the last step's are drawn as
    triads of length ``s`` with their axis letters, and, if ``intermediate``, the frames between them thin;
    the limits are fitted to the construction when the axes autoscale.

    Artists: ``f"{gid}:frame0:x"`` … ``f"{gid}:frame{upto}:z"`` (the frames of :func:`dh_steps`),
    ``f"{gid}:z_prev"`` and ``f"{gid}:z_next"`` (the joint axes; z_next once α is applied), ``f"{gid}:theta"``,
    ``f"{gid}:d"``, ``f"{gid}:a"``, ``f"{gid}:alpha"`` (arcs and segments, each once its step is done), and
    the labels ``f"{gid}:label:θ"`` ….

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        The 3D axes to draw on; None makes a new figure.
    a : float, default 0.4
        Link length [m].
    alpha : float, default 0.8
        Link twist [rad].
    d : float, default 0.3
        Link offset [m].
    theta : float, default 0.6
        Joint angle [rad].
    s : float, default 0.2
        Triad length [m], > 0.
    upto : int, default 4
        The number of steps drawn, from 0 (frame {i−1} only) to 4 (the whole link).
    intermediate : bool, default True
        Draw the frames between {i−1} and the last step's.
    gid : str, default "dh"
        Prefix of the artists' gids.

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The axes drawn on.

    Raises
    ------
    KinematicsError
        If ``upto`` is not an integer from 0 to 4, a parameter is not a finite number, ``s`` is not > 0, or
        ``ax`` is a 2D axes.
    """
    ax = axes_for(ax, 3)
    if isinstance(upto, bool) or not isinstance(upto, (int, np.integer)) or not 0 <= upto <= 4:
        raise KinematicsError(f"upto must be an integer step from 0 to 4; got {upto!r}")
    frames = dh_steps(a, alpha, d, theta)
    s = check_scalar(s, "s", positive=True)
    reach = max(abs(a), abs(d), s, 0.2)
    o0, o2, o4 = frames[0][:3, 3], frames[2][:3, 3], frames[4][:3, 3]
    z0, z4, x4 = frames[0][:3, 2], frames[4][:3, 2], frames[4][:3, 0]
    x_prev = frames[0][:3, 0]
    r = 0.6 * s
    ax.plot(*np.column_stack([o0 - 0.6 * reach * z0, o0 + (d + 0.8 * reach) * z0]), "--", color="0.35", lw=1.2,
            gid=f"{gid}:z_prev")
    ax.text(*(o0 + (d + 0.85 * reach) * z0), "joint i axis ($z_{i-1}$)", fontsize=8, color="0.3")
    if upto >= 1:  # θ: about z_{i−1}, drawn at height d, from x_{i−1} to x_i
        theta_arc = _arc(o2, x_prev, np.cross(z0, x_prev), theta, r)
        ax.plot(*theta_arc.T, color="tab:olive", lw=2, gid=f"{gid}:theta")
        ax.plot(*np.column_stack([o2, o2 + r * x_prev]), ":", color="tab:red", lw=1)
        ax.text(*(theta_arc[len(theta_arc) // 2] + 0.15 * r * x_prev), "θ", color="tab:olive", fontsize=12,
                gid=f"{gid}:label:θ")
    if upto >= 2:
        ax.plot(*np.column_stack([o0, o2]), color="tab:purple", lw=3, gid=f"{gid}:d")
        ax.text(*(0.5 * (o0 + o2) + 0.05 * reach * x_prev), "d", color="tab:purple", fontsize=12,
                gid=f"{gid}:label:d")
    if upto >= 3:
        ax.plot(*np.column_stack([o2, o4]), color="tab:brown", lw=3, gid=f"{gid}:a")
        ax.text(*(0.5 * (o2 + o4) + 0.06 * reach * z0), "a", color="tab:brown", fontsize=12, gid=f"{gid}:label:a")
    if upto >= 4:  # α: about x_i, at the origin of {i}, from z_{i−1} (carried along) to z_i
        alpha_arc = _arc(o4, z0, np.cross(x4, z0), alpha, r)
        ax.plot(*alpha_arc.T, color="tab:cyan", lw=2, gid=f"{gid}:alpha")
        ax.plot(*np.column_stack([o4, o4 + r * z0]), ":", color="tab:blue", lw=1)
        ax.text(*(alpha_arc[len(alpha_arc) // 2] + 0.15 * r * z0), "α", color="tab:cyan", fontsize=12,
                gid=f"{gid}:label:α")
        ax.plot(*np.column_stack([o4 - 1.0 * reach * z4, o4 + 1.0 * reach * z4]), "--", color="0.35", lw=1.2,
                gid=f"{gid}:z_next")
        ax.text(*(o4 + 1.05 * reach * z4), "joint i+1 axis ($z_i$)", fontsize=8, color="0.3")
    for k, H in enumerate(frames[: upto + 1]):
        if k in (0, upto):
            name = "{i−1}" if k == 0 else ("{i}" if k == 4 else f"step {k}")
            shared = k > 0 and np.linalg.norm(H[:3, 3] - o0) < 0.3 * s  # its origin is {i−1}'s: names would overlap
            plot_transform(ax, H, s=s, name=None if shared else name, gid=f"{gid}:frame{k}", labels=True)
            if shared:  # name it beside its own x axis instead
                ax.text(*(H[:3, 3] + 1.3 * s * H[:3, 0] - 0.25 * s * H[:3, 2]), name, fontsize=9, ha="left",
                        va="center", gid=f"{gid}:frame{k}:name")
        elif intermediate:
            plot_transform(ax, H, s=0.6 * s, lw=1.0, alpha=0.45, gid=f"{gid}:frame{k}")
    if ax.get_autoscale_on():
        P = np.array([H[:3, 3] for H in frames])
        fit_3d(ax, np.vstack([P + reach * z0, P - 0.6 * reach * z0, o4 + reach * z4, o4 - reach * z4, P + s, P - s]))
    return ax
