"""Browser 3D preview on meshcat: a Robot at q, its frames, animations, point clouds and planar paths.

``Viewer(robot, q)`` starts a meshcat server bound to 127.0.0.1 (the first free port from 7000,
or ``port``), prints its URL and draws the robot's URDF visuals — STL, DAE and OBJ meshes, and
the boxes, cylinders and spheres that DH robots get — with every link at its pose at ``q``; a
robot loaded from MJCF shows its geoms (:mod:`kinematics.viewer.mjcf_visuals`: primitives, and
meshes where their files are found).
``Viewer(..., serve=False)`` draws without a server, for :meth:`Viewer.static_html` (a
self-contained page) and inline notebook output. Close the viewer (``close()`` or ``with``) to
end the server; it also ends when the program exits.

Scene paths (under meshcat's ``/meshcat``)::

    robot/<link>/visual_<i>        the link's URDF visuals; <link> carries the link pose
    frames/world                   RGB triads (x red, y green, z blue): the world frame,
    frames/joints/<joint>          every joint frame,
    frames/ee                      and the end effector
    frames/user/<name>             the frames added with robot.add_frame (a TCP, a camera)
    path/ee                        the end-effector path of the last animation
    (show_collisions paints the visuals of links in self-collision, robot/<link>/visual_<i>, red)
    points/<name>                  point clouds (e.g. workspace samples)
    mobile/<name>/...              a planar path (x, y, θ), headings, and the instantaneous centre
"""

from __future__ import annotations

import html
import io
import os
import warnings
import webbrowser
from collections.abc import Sequence

import meshcat
import meshcat.geometry as g
import numpy as np
import pinocchio as pin
import yourdfpy
from meshcat.animation import Animation
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError, URDFError
from ..robot import Robot, load
from ..validation import check_array, check_choice, check_count, check_fraction, check_scalar
from .meshes import BAD_MESH, STAND_IN_SIZE, MeshBudget, MeshWarning, mesh_geometry
from .mjcf_visuals import mjcf_visuals
from .scene import Window
from .server import Server, check_port

FRAME_SCALE = 0.1
"""[m] Length of the axes of a frame triad in a scene without a robot."""
FRAME_SCALE_FRACTION = 0.1
FRAME_SCALE_RANGE = (0.02, 0.1)
"""With a robot, triads are this fraction of its reach at the first configuration, clipped to this range [m]."""
DEFAULT_COLOR = (0.7, 0.7, 0.72, 1.0)
"""RGBA of visuals whose URDF gives no colour."""
PATH_COLOR = 0xE69F00
POINT_COLOR = (0.0, 0.45, 0.7)
CENTER_COLOR = 0xD55E00
COLLISION_COLOR = (0.9, 0.1, 0.1, 1.0)
"""RGBA that :meth:`Viewer.show_collisions` paints the visuals of colliding links."""
CAMERA_DIRECTION = np.array([1.6, 1.2, 1.0])
"""Camera position, in units of the robot's size, for a first view from the front right and above."""
CAMERA_MIN_SIZE = 0.3
"""[m] Smallest robot size the first camera position assumes."""
HEADINGS = 10
"""Largest number of heading triads drawn along a planar path."""
MAX_REPETITIONS = 2**31 - 1
"""Most repetitions of an animation (the browser's animation player counts them in 32 bits)."""
MAX_HEIGHT = 100_000
"""[px] Tallest inline view."""
# meshcat's cylinders stand on their y axis, URDF's on z: turn y onto z
_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])


class Viewer:
    """A meshcat scene of one robot (or none), shown in the browser at ``url`` while it is open.

    The scene is recorded on the Python side, so it exports to static HTML with or without a server
    (:meth:`static_html`, :meth:`inline_html`). With a server, its URL is printed. Close the viewer
    (:meth:`close`, or a ``with`` block) to end the server; it also ends when the program exits.

    Parameters
    ----------
    robot : Robot, str, os.PathLike or None, optional
        The robot; a name or path is loaded with :func:`kinematics.load` (``Viewer("panda")``); None draws
        only the world frame.
    q : array_like, shape (dof,), optional
        The first configuration [rad or m]; None takes ``robot.neutral()``.
    serve : bool, default True
        Start a meshcat server; False records the scene only.
    port : int, optional
        The HTTP port, exactly; None takes the first free one from 7000.
    open_browser : bool, default False
        Open the page in the default web browser (with a server).
    frame_scale : float, optional
        The length of the triads' axes [m]; None takes a tenth of how far the robot reaches from the origin
        at ``q``, clipped to 2 to 10 cm (10 cm without a robot).
    bad_mesh : {"raise", "warn"}, default "raise"
        What a mesh file that cannot be read does (missing, too large, not what its suffix says; see
        ``kinematics.viewer.meshes``): raise a URDFError, or warn (``MeshWarning``) and draw a 5 cm box
        in its place.

    Raises
    ------
    KinematicsError
        If ``robot`` is of another type, ``q`` is not ``robot.dof`` finite numbers, ``frame_scale`` is not
        positive, ``bad_mesh`` is another value, ``port`` is not an integer in 1..65535 or is taken, or the
        server does not start; also from :func:`kinematics.load`, for an invalid description file.
    URDFError
        If ``robot`` names no robot or its description does not give a valid model, its visuals cannot be
        read, or (with ``bad_mesh="raise"``) one of its mesh files cannot be read.
    """

    def __init__(self, robot: Robot | str | os.PathLike[str] | None = None, q: ArrayLike | None = None, *,
                 serve: bool = True, port: int | None = None, open_browser: bool = False,
                 frame_scale: float | None = None, bad_mesh: str = "raise") -> None:
        if isinstance(robot, (str, os.PathLike)):
            robot = load(robot)
        elif robot is not None and not isinstance(robot, Robot):
            raise KinematicsError(f"robot must be a Robot, anything kinematics.load takes (a name, a path) or None; "
                                  f"got {type(robot).__name__}")
        self.robot = robot
        self.frame_scale = None if frame_scale is None else check_scalar(frame_scale, "frame_scale", positive=True)
        self._bad_mesh = check_choice(bad_mesh, "bad_mesh", BAD_MESH)
        port = check_port(port)
        self.server: Server | None = None
        if serve:
            self.server = Server(port)
        self.window = Window(self.server.zmq_url if self.server else None)
        self.vis = meshcat.Visualizer(window=self.window)
        try:
            self._build(q)
        except BaseException:
            self.close()
            raise
        if self.server:
            print(f"kinematics viewer: {self.url}", flush=True)
            if open_browser:
                webbrowser.open(self.server.url, new=2)

    def __repr__(self) -> str:
        return f"Viewer(robot={self.robot.name if self.robot else None!r}, url={self.url!r})"

    @property
    def url(self) -> str | None:
        """The page's address, ``http://127.0.0.1:PORT/static/``, or None without a server."""
        return self.server.url if self.server else None

    # -- the scene ---------------------------------------------------------------------------
    def _build(self, q: ArrayLike | None) -> None:
        self.vis["/Axes"].set_property("visible", False)  # frames/world replaces meshcat's own axes
        if self.robot is None:
            self.frame_scale = FRAME_SCALE if self.frame_scale is None else self.frame_scale
            self.vis["frames/world"].set_object(g.triad(self.frame_scale))
            return
        model = self.robot.model
        visuals = mjcf_visuals(self.robot) if self.robot.source.kind == "mjcf" else _visuals(self.robot, self._bad_mesh)
        self._links: dict[str, int | None] = {}
        for link in visuals:
            fid = model.getFrameId(link, pin.FrameType.BODY)
            # None: a link Pinocchio merged into the world
            self._links[link] = fid if fid < len(model.frames) else None
        poses = self._poses(self.robot.neutral() if q is None else q)
        size = max(np.linalg.norm(H[:3, 3]) for H in poses.values())  # [m] how far the robot reaches from the origin
        if self.frame_scale is None:
            self.frame_scale = float(np.clip(FRAME_SCALE_FRACTION * size, *FRAME_SCALE_RANGE))
        self.vis["frames/world"].set_object(g.triad(self.frame_scale))
        self._colors: dict[str, list[list[float]]] = {}  # link → the RGBA of each visual, to restore
        for link, shapes in visuals.items():
            for i, (geometry, material, H) in enumerate(shapes):
                node = self.vis["robot"][link][f"visual_{i}"]
                node.set_object(geometry, material)
                node.set_transform(H)
                self._colors.setdefault(link, []).append([*_rgb(material.color), float(material.opacity)])
        self._painted: set[str] = set()
        self._paint: list[float] = []
        for j in range(1, model.njoints):
            self.vis["frames/joints"][model.names[j]].set_object(g.triad(self.frame_scale))
        self.vis["frames/ee"].set_object(g.triad(1.5 * self.frame_scale))
        self._user_frames: set[str] = set()
        self._draw_user_frames()
        for path, H in poses.items():
            self.vis[path].set_transform(H)
        self.set_camera(max(CAMERA_MIN_SIZE, size) * CAMERA_DIRECTION)

    def _poses(self, q: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Scene path → world pose (4×4) of every link, joint frame and the end effector at ``q``."""
        robot = self.robot
        assert robot is not None  # only called with a robot (_build, display, animate)
        model, data = robot.model, robot.data
        pin.framesForwardKinematics(model, data, robot.pinocchio_q(q))
        poses = {f"robot/{link}": np.eye(4) if fid is None else data.oMf[fid].homogeneous
                 for link, fid in self._links.items()}
        poses.update({f"frames/joints/{model.names[j]}": data.oMi[j].homogeneous for j in range(1, model.njoints)})
        poses.update({f"frames/user/{name}": data.oMf[robot.frame_id(name)].homogeneous for name in robot.added_frames})
        poses["frames/ee"] = robot.fk(q)
        return poses

    def _draw_user_frames(self) -> None:
        """Give a triad to every frame added with robot.add_frame that has none yet (added after the build too)."""
        assert self.robot is not None  # only called with a robot (_build, display)
        for name in self.robot.added_frames:
            if name not in self._user_frames:
                self.vis["frames/user"][name].set_object(g.triad(self.frame_scale))
                self._user_frames.add(name)

    def _need_robot(self, what: str) -> Robot:
        if self.robot is None:
            raise KinematicsError(f"{what} needs a robot: Viewer(robot)")
        return self.robot

    def display(self, q: ArrayLike) -> None:
        """Show the robot at configuration ``q``, with a triad for every frame added to it, since the build too.

        Parameters
        ----------
        q : array_like, shape (dof,)
            The configuration [rad or m], in ``robot.joint_names`` order.

        Raises
        ------
        KinematicsError
            If the viewer has no robot, ``q`` is not ``robot.dof`` finite numbers, or the server does not
            answer.
        """
        self._need_robot("display")
        poses = self._poses(q)
        self._draw_user_frames()
        for path, H in poses.items():
            self.vis[path].set_transform(H)

    def show_collisions(self, q: ArrayLike, color: ArrayLike = COLLISION_COLOR) -> list[tuple[str, str, float]]:
        """Show the robot at ``q`` with the links in self-collision painted ``color``, the others in their own.

        The paint stays (through :meth:`display` too) until the next call, which repaints only the links that
        started or stopped colliding (all the colliding ones when ``color`` changed).

        Parameters
        ----------
        q : array_like, shape (dof,)
            The configuration [rad or m].
        color : array_like, shape (4,), default (0.9, 0.1, 0.1, 1.0)
            RGBA in [0, 1] of the colliding links.

        Returns
        -------
        list of tuple of (str, str, float)
            ``robot.collision_pairs(q)``: the colliding link pairs ``(link_a, link_b, distance)``, ``distance``
            [m] ≤ 0.

        Raises
        ------
        KinematicsError
            If the viewer has no robot, ``q`` is not ``robot.dof`` finite numbers, ``color`` is not four
            numbers in [0, 1], or the server does not answer.
        """
        robot = self._need_robot("show_collisions")
        rgba = check_array(color, "color", (4,), batch=False)
        if np.any((rgba < 0) | (rgba > 1)):
            raise KinematicsError(f"color must be RGBA in [0, 1]; got {rgba.tolist()}")
        pairs = robot.collision_pairs(q)
        self.display(q)
        for path, shown in self.collision_paint(pairs, rgba.tolist()):
            self.vis[path].set_property("color", shown)
        return pairs

    def collision_paint(self, pairs: Sequence[tuple[str, str, float]],
                        color: Sequence[float] = COLLISION_COLOR) -> list[tuple[str, list[float]]]:
        """The colour changes that paint the links of colliding ``pairs`` and give the others back their own.

        Only the links that started or stopped colliding since the last call are in it (every colliding link
        when ``color`` differs from the last call's); the colliding links and ``color`` are remembered for
        the next. The caller applies the changes (:meth:`show_collisions`, the teach page).

        Parameters
        ----------
        pairs : sequence of tuple of (str, str, float)
            The colliding link pairs, as ``robot.collision_pairs`` returns them.
        color : sequence of float, default (0.9, 0.1, 0.1, 1.0)
            RGBA in [0, 1] of the colliding links (not checked here).

        Returns
        -------
        list of tuple of (str, list of float)
            ``(scene path of a visual, RGBA)`` for every visual of those links.

        Raises
        ------
        KinematicsError
            If the viewer has no robot.
        """
        self._need_robot("collision_paint")
        colliding = {link for a, b, _ in pairs for link in (a, b)} & set(self._colors)
        paint = [float(c) for c in color]
        changed = colliding ^ self._painted if paint == self._paint else colliding | self._painted
        changes = [(f"robot/{link}/visual_{i}", paint if link in colliding else own)
                   for link in sorted(changed) for i, own in enumerate(self._colors[link])]
        self._painted, self._paint = colliding, paint
        return changes

    def set_camera(self, position: ArrayLike) -> None:
        """Put the camera at a position in world coordinates, looking at the world origin.

        Parameters
        ----------
        position : array_like, shape (3,)
            The camera's position [m].

        Raises
        ------
        KinematicsError
            If ``position`` is not three finite numbers, or the server does not answer.
        """
        x, y, z = check_array(position, "position", (3,), batch=False)
        # meshcat's camera hangs below a node turned by Rx(π/2): its own axes are (x, z, -y) of the world
        self.vis["/Cameras/default/rotated/<object>"].set_property("position", [x, z, -y])

    def show_frames(self, world: bool | None = None, joints: bool | None = None, ee: bool | None = None) -> None:
        """Show or hide the triads of the world frame, the joint frames and the end effector.

        Parameters
        ----------
        world, joints, ee : bool, optional
            True shows that group of triads, False hides it, None leaves it as it is.

        Raises
        ------
        KinematicsError
            If an argument is not True, False or None, or the server does not answer.
        """
        groups = {"world": world, "joints": joints, "ee": ee}
        for group, visible in groups.items():
            if visible is not None and not isinstance(visible, (bool, np.bool_)):
                raise KinematicsError(f"{group} must be True, False or None; got {visible!r:.80}")
        for group, visible in groups.items():
            if visible is not None:
                self.vis["frames"][group].set_property("visible", bool(visible))

    def animate(
        self, trajectory: ArrayLike, dt: float = 0.05, repetitions: int = 1, play: bool = True
    ) -> NDArray[np.float64]:
        """Play configurations as an animation in the browser, and draw the end-effector path.

        The path is drawn at ``path/ee``, replacing the last one; the robot is left at the last
        configuration.

        Parameters
        ----------
        trajectory : array_like, shape (N, dof)
            The configurations [rad or m], at least one.
        dt : float, default 0.05
            The time from one configuration to the next [s]; positive.
        repetitions : int, default 1
            How many times the animation plays, 1 to 2**31 − 1.
        play : bool, default True
            Start playing at once; False leaves it to the page's animation controls.

        Returns
        -------
        ndarray, shape (N, 3)
            The end-effector positions [m] of the drawn path.

        Raises
        ------
        KinematicsError
            If the viewer has no robot, ``trajectory`` is not N ≥ 1 rows of ``robot.dof`` finite numbers,
            ``dt`` is not positive, ``repetitions`` is not an integer in range, or the server does not answer.
        """
        robot = self._need_robot("animate")
        Q = check_array(trajectory, "trajectory", (None, robot.dof), batch=False)
        if len(Q) == 0:
            raise KinematicsError("trajectory must hold at least one configuration; got none")
        dt = check_scalar(dt, "dt", positive=True)
        animation = Animation(default_framerate=1.0 / dt)
        path = np.empty((len(Q), 3))
        for k, q in enumerate(Q):
            poses = self._poses(q)
            with animation.at_frame(self.vis, k) as frame:
                for node, H in poses.items():
                    frame[node].set_transform(H)
            path[k] = poses["frames/ee"][:3, 3]
        self.display(Q[-1])
        self.show_line("path/ee", path)
        self.vis.set_animation(animation, play=play,
                               repetitions=check_count(repetitions, "repetitions", maximum=MAX_REPETITIONS))
        return path

    def show_line(self, name: str, points: ArrayLike, color: int = PATH_COLOR) -> None:
        """Draw a polyline through points, replacing whatever was drawn at scene path ``name``.

        Parameters
        ----------
        name : str
            The scene path under ``/meshcat`` (``"path/ee"``), not empty (that would be the scene's root).
        points : array_like, shape (N, 3)
            The points [m] in world coordinates, in order.
        color : int, default 0xE69F00
            The line's colour, 0xRRGGBB.

        Raises
        ------
        KinematicsError
            If ``name`` is not a non-empty scene path, ``points`` is not N rows of three finite numbers,
            ``color`` is not an integer in 0..0xFFFFFF, or the server does not answer.
        """
        name = _scene_name(name)
        points = check_array(points, "points", (None, 3), batch=False)
        if isinstance(color, (bool, np.bool_)) or not isinstance(color, (int, np.integer)) or not 0 <= color < 2**24:
            raise KinematicsError(f"color must be an integer 0xRRGGBB in 0..0xFFFFFF; got {color!r:.40}")
        line = g.Line(g.PointsGeometry(points.T.astype(np.float32)), g.LineBasicMaterial(color=int(color)))
        self.vis[name].set_object(line)

    def show_points(
        self, points: ArrayLike, name: str = "workspace", color: ArrayLike = POINT_COLOR, size: float = 0.01
    ) -> None:
        """Draw a point cloud at scene path ``points/<name>``, replacing the one drawn there.

        Parameters
        ----------
        points : array_like, shape (N, 3)
            The positions [m] in world coordinates (workspace samples, say).
        name : str, default "workspace"
            The cloud's name, not empty.
        color : array_like, shape (3,) or (N, 3), default (0.0, 0.45, 0.7)
            RGB in [0, 1]: one colour for every point, or one per point.
        size : float, default 0.01
            The points' size [m]; positive.

        Raises
        ------
        KinematicsError
            If ``name`` is not a non-empty string, ``points`` is not N rows of three finite numbers, ``color``
            has another shape or values outside [0, 1], ``size`` is not positive, or the server does not answer.
        """
        name = _scene_name(name)
        points = check_array(points, "points", (None, 3), batch=False)
        colors = check_array(color, "color", (3,), batch=True)
        if colors.shape not in ((3,), points.shape):
            raise KinematicsError(f"color must have shape (3,) or {points.shape} (RGB); got shape {colors.shape}")
        check_fraction(colors.reshape(-1), "color")
        colors = np.broadcast_to(colors, points.shape)
        size = check_scalar(size, "size", positive=True)
        cloud = g.PointCloud(points.T.astype(np.float32), colors.T.astype(np.float32), size=size)
        self.vis["points"][name].set_object(cloud)

    def show_mobile(self, path: ArrayLike, center: ArrayLike | None = None, name: str = "base") -> None:
        """Draw a planar path of a mobile base on the ground, its headings as triads, and its centre of rotation.

        Everything is drawn under ``mobile/<name>``, replacing what was drawn there: the path as a line
        through the positions, and up to ``HEADINGS`` (10) evenly spaced poses as triads.

        Parameters
        ----------
        path : array_like, shape (N, 3)
            The poses ``(x, y, θ)`` [m, m, rad] in the ground plane, at least one.
        center : array_like, shape (2,), optional
            The instantaneous centre of rotation ``(x, y)`` [m], drawn as a sphere with a line to the last
            pose; None draws none.
        name : str, default "base"
            The drawing's name, not empty.

        Raises
        ------
        KinematicsError
            If ``path`` is not N ≥ 1 rows of three finite numbers, ``center`` is not two finite numbers,
            ``name`` is not a non-empty string, or the server does not answer.
        """
        name = _scene_name(name)
        X = check_array(path, "path", (None, 3), batch=False)
        if len(X) == 0:
            raise KinematicsError("path must hold at least one pose; got none")
        node = self.vis["mobile"][name]
        ground = np.column_stack([X[:, :2], np.zeros(len(X))])
        self.show_line(f"mobile/{name}/path", ground)
        node["headings"].delete()
        shown = np.unique(np.linspace(0, len(X) - 1, min(len(X), HEADINGS)).round().astype(int))
        for k, i in enumerate(shown):
            heading = node["headings"][str(k)]
            heading.set_object(g.triad(self.frame_scale))
            heading.set_transform(_planar_pose(*X[i]))
        node["center"].delete()
        node["radius"].delete()
        if center is not None:
            c = check_array(center, "center", (2,), batch=False)
            assert self.frame_scale is not None  # set by _build
            node["center"].set_object(g.Sphere(0.4 * self.frame_scale), g.MeshLambertMaterial(color=CENTER_COLOR))
            node["center"].set_transform(_planar_pose(c[0], c[1], 0.0))
            self.show_line(f"mobile/{name}/radius", [[*c, 0.0], ground[-1]], color=CENTER_COLOR)

    # -- export and lifetime -----------------------------------------------------------------
    def static_html(self) -> str:
        """The scene as one self-contained HTML page (meshcat's JavaScript and every mesh inlined).

        Returns
        -------
        str
            The page, titled with the robot's name; it needs no server.
        """
        return self.window.static_html(f"kinematics viewer: {self.robot.name}" if self.robot else "kinematics viewer")

    def save_html(self, path: str | os.PathLike[str]) -> None:
        """Write the page of :meth:`static_html` to a file.

        Parameters
        ----------
        path : str or os.PathLike
            The file, written as UTF-8 (replaced if it exists).

        Raises
        ------
        KinematicsError
            If ``path`` is not a str or os.PathLike, or the file cannot be written.
        """
        if not isinstance(path, (str, os.PathLike)):  # open() takes an int as a file descriptor
            raise KinematicsError(f"path must be a file path (str or os.PathLike); got {type(path).__name__}")
        try:
            with open(path, "w", encoding="utf-8") as file:
                file.write(self.static_html())
        except OSError as error:
            raise KinematicsError(f"path: cannot write {str(path)!r}: {error.strerror or error}") from None

    def inline_html(self, height: int = 400) -> str:
        """The page of :meth:`static_html` in an ``<iframe srcdoc>``, for a notebook cell: it needs no server.

        A notebook shows a Viewer as this (``_repr_html_``), and still does once the notebook is saved.

        Parameters
        ----------
        height : int, default 400
            The frame's height [px], positive and at most ``MAX_HEIGHT`` (100 000); rounded to a whole pixel.

        Returns
        -------
        str
            The ``<iframe>`` element, the full width of the cell.

        Raises
        ------
        KinematicsError
            If ``height`` is not a positive number of at most ``MAX_HEIGHT``.
        """
        pixels = check_scalar(height, "height", positive=True)
        if pixels > MAX_HEIGHT:
            raise KinematicsError(f"height must be at most {MAX_HEIGHT} pixels; got {pixels:g}")
        return (f'<iframe srcdoc="{html.escape(self.static_html(), quote=True)}" '
                f'style="width: 100%; height: {max(round(pixels), 1)}px; border: none"></iframe>')

    def _repr_html_(self) -> str:
        return self.inline_html()

    def close(self) -> None:
        """End the server (and everything it started); the recorded scene stays exportable."""
        self.window.close()
        if self.server is not None:
            self.server.close()

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _scene_name(name: object) -> str:
    """``name`` if it is a string with a key between its slashes: an empty one would address the node above."""
    if not isinstance(name, str) or not any(name.split("/")):
        raise KinematicsError(f"name must be a non-empty string (a scene path such as 'path/ee'); got {name!r:.80}")
    return name


def _rgb(color: int) -> list[float]:
    """A meshcat colour 0xRRGGBB as RGB in [0, 1]."""
    return [((color >> shift) & 0xFF) / 255.0 for shift in (16, 8, 0)]


def _planar_pose(x: float, y: float, theta: float) -> NDArray[np.float64]:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _visuals(
    robot: Robot, bad_mesh: str = "raise"
) -> dict[str, list[tuple[g.Geometry, g.Material, NDArray[np.float64]]]]:
    """Link name → [(meshcat geometry, material, 4×4 pose in the link frame)] from the robot's URDF; an unreadable
    mesh raises URDFError (``bad_mesh="raise"``) or becomes a box with a MeshWarning (``"warn"``)."""
    try:
        urdf = yourdfpy.URDF.load(io.BytesIO(robot.source.text.encode("utf-8")), load_meshes=False,
                                  build_scene_graph=False, build_collision_scene_graph=False)
    except Exception as error:  # yourdfpy raises assorted errors on what it cannot read
        raise URDFError(f"the visuals of robot {robot.name!r} cannot be read: {error}") from None
    colors = {m.name: m.color.rgba for m in urdf.robot.materials if m.color is not None}
    meshes: dict[str, g.MeshGeometry] = {}
    budget = MeshBudget()
    out: dict[str, list[tuple[g.Geometry, g.Material, NDArray[np.float64]]]] = {}
    for link in urdf.robot.links:
        out[link.name] = []
        for visual in link.visuals:
            geometry, H_shape = _geometry(visual.geometry, robot, meshes, budget, bad_mesh)
            origin = np.eye(4) if visual.origin is None else np.asarray(visual.origin, dtype=float)
            out[link.name].append((geometry, _material(visual.material, colors), origin @ H_shape))
    return out


def _geometry(
    geometry: yourdfpy.Geometry, robot: Robot, meshes: dict[str, g.MeshGeometry], budget: MeshBudget, bad_mesh: str
) -> tuple[g.Geometry, NDArray[np.float64]]:
    """A meshcat geometry for a URDF geometry, and the shape's pose (and scale) in the visual frame."""
    if geometry.box is not None:
        return g.Box(list(map(float, geometry.box.size))), np.eye(4)
    if geometry.cylinder is not None:
        return g.Cylinder(float(geometry.cylinder.length), float(geometry.cylinder.radius)), _Y_TO_Z
    if geometry.sphere is not None:
        return g.Sphere(float(geometry.sphere.radius)), np.eye(4)
    if geometry.mesh is not None:
        filename = geometry.mesh.filename
        try:
            path = robot.mesh_path(filename)
            if str(path) not in meshes:
                meshes[str(path)] = mesh_geometry(path, f"{filename!r:.80}", budget)
        except URDFError as error:
            if bad_mesh == "raise":
                raise
            warnings.warn(MeshWarning(f"{error}; drawn as a {STAND_IN_SIZE:g} m box instead"), stacklevel=5)
            return g.Box([STAND_IN_SIZE] * 3), np.eye(4)
        given = geometry.mesh.scale
        scale = np.ones(3) if given is None else np.broadcast_to(np.asarray(given, float), (3,))
        cached = meshes[str(path)]  # one contents object per file, a new uuid per visual
        return g.MeshGeometry(cached.contents, cached.mesh_format), np.diag([*scale, 1.0])
    raise URDFError("a visual has no box, cylinder, sphere or mesh geometry")


def _material(material: yourdfpy.Material | None, colors: dict[str, NDArray[np.float64]]) -> g.MeshPhongMaterial:
    rgba: Sequence[float] | NDArray[np.float64] = DEFAULT_COLOR
    if material is not None:
        if material.color is not None:
            rgba = material.color.rgba
        elif material.name in colors:
            rgba = colors[material.name]
    r, gr, b, a = (min(max(float(v), 0.0), 1.0) for v in rgba)  # URDF colours outside [0, 1] clipped
    color = (round(255 * r) << 16) + (round(255 * gr) << 8) + round(255 * b)
    return g.MeshPhongMaterial(color=color, opacity=a, transparent=a < 1.0)
