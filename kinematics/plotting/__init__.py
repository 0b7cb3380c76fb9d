"""Figures for kinematics: frames, chains, ellipses, workspaces and wheeled robots (matplotlib), and interactive
explorers (ipywidgets). Neither is imported before a function needs it, so ``import kinematics.plotting`` is light.

Every ``plot_*`` function takes the axes to draw on (``ax=None`` makes a new figure, shown inline in a
notebook), draws, and returns the axes, as pytransform3d's ``plot_transform`` does::

    import kinematics as kin
    from kinematics import plotting

    ax = plotting.plot_transform(H=kin.make_transform(kin.rot_z(0.5), [0.2, 0, 0]), s=0.3, name="{B}")
    plotting.plot_transform(ax, s=0.3, name="{G}")
    plotting.set_axes_equal(ax)

Artists carry a ``gid`` naming what they show, and :func:`drawn` reads the drawn coordinates back, so a test
(or a student) can check a figure against the numbers it claims to show.

* axes: ``DPI`` (110), :func:`use_style`, :func:`new_axes`, :func:`set_axes_equal`, :func:`drawn`;
* frames: :func:`plot_transform` (3D triad), :func:`plot_frame_2d`;
* chains: :func:`plot_chain`, :func:`plot_robot` (a Robot's skeleton, :func:`skeleton_points`),
  :func:`plot_dh_frames`, :func:`plot_dh_construction` (Fig. 3.21, :func:`dh_steps`);
* planar arms and vectors: :func:`plot_2r_ik_geometry` (Figs. 3.25–3.26, β and ψ), :func:`plot_vector`;
* ellipses: :func:`ellipse_axes`, :func:`plot_ellipse`, :func:`plot_ellipsoid` (§3.9.3);
* workspaces: :func:`plot_workspace` (points or a ReachabilityMap, with a colour bar), :func:`plot_annulus`;
* wheeled robots (§3.2): :func:`plot_pose_2d`, :func:`plot_path`, :func:`plot_wheel`, :func:`plot_icr`
  (:func:`wheel_layout`), :func:`plot_arc` (:func:`arc_center`), :func:`plot_differential_drive`,
  :func:`plot_bicycle` (Fig. 3.8);
* explorers (:class:`Explorer`): :func:`euler_explorer`, :func:`dh_explorer`, :func:`ik_2r_explorer`,
  :func:`icr_explorer`, :func:`differential_drive_explorer`, :func:`bicycle_explorer`.
"""

from ._axes import AXIS_COLORS, DPI, STYLE, drawn, gids, new_axes, set_axes_equal, use_style
from .arms import plot_2r_ik_geometry, plot_vector
from .chains import dh_steps, plot_chain, plot_dh_construction, plot_dh_frames, plot_robot, skeleton_points
from .ellipses import ellipse_axes, plot_ellipse, plot_ellipsoid
from .explorers import (
    Control,
    Explorer,
    bicycle_explorer,
    dh_explorer,
    differential_drive_explorer,
    euler_explorer,
    euler_rate_map,
    icr_explorer,
    ik_2r_explorer,
)
from .frames import plot_frame_2d, plot_transform
from .mobile import (
    WheelLayout,
    arc_center,
    plot_arc,
    plot_bicycle,
    plot_differential_drive,
    plot_icr,
    plot_path,
    plot_pose_2d,
    plot_wheel,
    wheel_layout,
)
from .workspace import plot_annulus, plot_workspace

__all__ = [
    "AXIS_COLORS",
    "DPI",
    "STYLE",
    "Control",
    "Explorer",
    "WheelLayout",
    "arc_center",
    "bicycle_explorer",
    "dh_explorer",
    "dh_steps",
    "differential_drive_explorer",
    "drawn",
    "ellipse_axes",
    "euler_explorer",
    "euler_rate_map",
    "gids",
    "icr_explorer",
    "ik_2r_explorer",
    "new_axes",
    "plot_2r_ik_geometry",
    "plot_annulus",
    "plot_arc",
    "plot_bicycle",
    "plot_chain",
    "plot_dh_construction",
    "plot_dh_frames",
    "plot_differential_drive",
    "plot_ellipse",
    "plot_ellipsoid",
    "plot_frame_2d",
    "plot_icr",
    "plot_path",
    "plot_pose_2d",
    "plot_robot",
    "plot_transform",
    "plot_vector",
    "plot_wheel",
    "plot_workspace",
    "set_axes_equal",
    "skeleton_points",
    "use_style",
    "wheel_layout",
]
