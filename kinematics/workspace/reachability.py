"""Reachability maps (chapter §3.8.1) by inverse kinematics, computed in chunks on dask.

The map is the reachability index of Zacharias, Borst and Hirzinger (IROS 2007, "Capturing robot
workspace structure: representing robot capabilities"): the space around the robot is cut into cubic
voxels of edge ``resolution`` [m] (centred on a grid through the world origin), and in each voxel
``orientations`` target orientations spread evenly over SO(3) are tried at the voxel's centre by inverse
kinematics; a voxel's *reachability* is the fraction reached. Voxels with reachability 1 form the
dexterous workspace, those above 0 the reachable one (§3.8.1), sampled at the centres.

The voxels. Configurations drawn uniformly within the limits (``rng``) give the frame positions the arm
attains; every voxel holding one, and its 26 neighbours (so the boundary is not cut off), is tried.

The orientations. A super-Fibonacci spiral (Alexa, CVPR 2022): K unit quaternions whose rotations cover
SO(3) nearly uniformly, deterministic, the same for every voxel.

The solver. ``robot.ik_batch(..., method="analytic")`` where the arm has an analytic decomposition with no
joint held (:mod:`kinematics.ik.analytic`): a query is reached exactly when a branch within the limits exists.
Else (a redundant arm such as the Panda, whose analytic solve would hold a joint, or no decomposition) the
numerical ``robot.ik_batch`` with a bounded budget per query (``max_iter`` steps and ``restarts`` extra
starts): *a numerical failure does not prove a voxel unreachable*, so numerical maps are lower bounds.
On the UR5 both can be compared cell by cell (``benchmarks/ik.py`` does; the agreement is quoted there).

The engine. The queries are split into chunks of voxels (``chunk`` voxels × all orientations each), one
dask task per chunk. ``client=None`` runs them on this machine's cores with dask's process scheduler
(forked, so the workers use the caller's robot as it is, its solvers already built): EAIK's call holds the
GIL, and so does numpy's work on small arrays, so threads (``scheduler="threads"``) do not scale as well —
``benchmarks/ik.py`` measures both. A ``dask.distributed.Client``, or a scheduler address
``"tcp://host:port"``, runs the same chunks on that cluster, whose workers rebuild the robot from its URDF
(once per process). Each chunk's random numbers come from its own child of ``rng``'s SeedSequence, so the map
is identical for the same ``rng`` wherever and in whatever order the chunks run.

Base placement (§3.6.4). A mobile manipulator's base moves in the plane: :meth:`ReachabilityMap.base_placements`
tries base poses (x, y, yaw) on a grid around the targets, expresses every target in the base's frame,
looks up the voxel and the nearest of the K orientations, and ranks the placements from which every target
falls on a reached (voxel, orientation) cell by the least reachability among the targets' voxels (inverse
reachability, after Vahrenkamp, Asfour and Dillmann, ICRA 2013).
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..ik.batch import analytic_batch
from ..ik.collision import check_collision_free
from ..ik.solver import chain
from ..spatial.quaternions import matrix_to_quat, unit_quat_to_matrix
from ..validation import (
    ROBOT,
    check_array,
    check_choice,
    check_count,
    check_kind,
    check_rng,
    check_scalar,
    check_transform,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..robot import Robot

WORKSPACE_SAMPLES = 20000
"""Configurations drawn to find the voxels the frame attains."""
CHUNK_VOXELS = 64
"""Voxels per dask task (each with all orientations)."""
NUMERICAL_MAX_ITER = 40
"""Step budget of one numerical query (per start)."""
NUMERICAL_RESTARTS = 2
"""Extra random starts of one numerical query."""
PROGRESS_FROM = 100_000
"""IK queries from which a progress bar is shown by default."""
_ROBOTS: dict[tuple[int, str | None], Robot] = {}
"""Robots rebuilt in a worker process, by (hash of URDF, frame)."""


def super_fibonacci(n: int) -> NDArray[np.float64]:
    """Unit quaternions spread evenly over SO(3) by Alexa's super-Fibonacci spiral.

    Deterministic: the same ``n`` gives the same set.

    Parameters
    ----------
    n : int
        Number of quaternions (0 gives none).

    Returns
    -------
    ndarray, shape (n, 4)
        Unit quaternions ``[w, x, y, z]``, each with ``w >= 0``.
    """
    phi, psi = np.sqrt(2.0), 1.533751168755204288118041
    i = np.arange(n) + 0.5
    s = i / n
    r, R = np.sqrt(s), np.sqrt(1.0 - s)
    alpha, beta = 2 * np.pi * i / phi, 2 * np.pi * i / psi
    q = np.column_stack([r * np.sin(alpha), r * np.cos(alpha), R * np.sin(beta), R * np.cos(beta)])
    q = q[:, [3, 0, 1, 2]]  # any assignment of the four coordinates gives the same spread
    return np.where(q[:, :1] < 0.0, -q, q)


@dataclass(frozen=True)
class BasePlacements:
    """Base placements from which every target is reachable, best first (``ReachabilityMap.base_placements``).

    ``len()`` is the number of placements P.

    Parameters
    ----------
    poses : ndarray, shape (P, 3)
        Planar base poses (x [m], y [m], yaw [rad]) in the world.
    transforms : ndarray, shape (P, 4, 4)
        The same poses as homogeneous transforms of the base in the world.
    score : ndarray, shape (P,)
        The least reachability, in (0, 1], among the voxels the targets fall in from each placement; sorted
        in decreasing order.
    reached : ndarray of int, shape (P,)
        How many targets fall on a reached (voxel, orientation) cell: all of them for every placement kept.
    """

    poses: NDArray[np.float64]
    transforms: NDArray[np.float64]
    score: NDArray[np.float64]
    reached: NDArray[np.int64]

    def __len__(self) -> int:
        return len(self.poses)


@dataclass(frozen=True)
class ReachabilityMap:
    """A reachability map, as ``reachability_map`` computes it: voxels and the orientations reached in each.

    ``len()`` is the number of voxels M. The voxels are looked up by position (``lookup``) on a dense
    index grid built at construction.

    Parameters
    ----------
    centers : ndarray, shape (M, 3)
        Voxel centres [m] in the robot's world frame, multiples of ``resolution``.
    reachability : ndarray, shape (M,)
        Fraction in [0, 1] of the orientations reached in each voxel.
    reached : ndarray of bool, shape (M, K)
        Whether each orientation was reached at each voxel's centre.
    orientations : ndarray, shape (K, 4)
        The unit quaternions ``[w, x, y, z]`` tried at every voxel.
    resolution : float
        The voxels' edge [m].
    frame : str
        The frame the map is of.
    method : str
        The solver used: ``"analytic"``, ``"dls"``, ``"pinv"`` or ``"transpose"``.
    _grid : dict, optional
        Internal: the index grid, filled at construction; not to be passed.
    """

    centers: NDArray[np.float64]
    reachability: NDArray[np.float64]
    reached: NDArray[np.bool_]
    orientations: NDArray[np.float64]
    resolution: float
    frame: str
    method: str
    _grid: dict[str, NDArray[np.int64]] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:  # a dense grid of voxel indices (−1 where no voxel) for lookups
        keys = np.rint(self.centers / self.resolution).astype(np.int64).reshape(-1, 3)
        low = keys.min(axis=0) if len(keys) else np.zeros(3, dtype=np.int64)
        shape = (keys.max(axis=0) - low + 1) if len(keys) else np.ones(3, dtype=np.int64)
        grid = np.full(tuple(shape.tolist()), -1, dtype=np.int64)
        grid[tuple((keys - low).T)] = np.arange(len(keys))
        self._grid.update(low=low, grid=grid)

    def __len__(self) -> int:
        return len(self.centers)

    def lookup(self, positions: ArrayLike) -> NDArray[np.intp]:
        """Index of the voxel that holds each position, −1 for a position outside the map.

        Parameters
        ----------
        positions : array_like, shape (N, 3)
            Positions [m] in the robot's world frame.

        Returns
        -------
        ndarray of int, shape (N,)
            Row of ``centers`` of the voxel each position falls in, or −1.

        Raises
        ------
        KinematicsError
            If ``positions`` is not an array of finite numbers of shape (N, 3).
        """
        P = check_array(positions, "positions", (None, 3), batch=False)
        grid, low = self._grid["grid"], self._grid["low"]
        k = np.floor(P / self.resolution + 0.5).astype(np.int64) - low
        inside = np.all((k >= 0) & (k < grid.shape), axis=1)
        out = np.full(len(P), -1, dtype=np.intp)
        out[inside] = grid[tuple(k[inside].T)]
        return out

    def nearest_orientation(self, R: ArrayLike) -> NDArray[np.intp]:
        """Index of the tried orientation nearest each rotation, by the angle between the two.

        Parameters
        ----------
        R : array_like, shape (N, 3, 3) or (3, 3)
            Rotation matrices.

        Returns
        -------
        ndarray of int, shape (N,)
            Row of ``orientations`` nearest each rotation.

        Raises
        ------
        KinematicsError
            If an item of ``R`` is not a rotation matrix.
        """
        q = matrix_to_quat(np.asarray(R, dtype=float).reshape(-1, 3, 3))
        return np.argmax(np.abs(q @ self.orientations.T), axis=1)

    def base_placements(self, target_poses: ArrayLike, yaws: int = 16, spacing: float | None = None,
                        height: float = 0.0) -> BasePlacements:
        """Base poses of a mobile manipulator from which every target is reachable, best first.

        See the module docstring. The map is taken as the arm's, relative to the base. Candidates lie on a
        grid of ``spacing`` in x and y, within the arm's reach (the farthest voxel centre plus one
        ``resolution``) of every target, each with ``yaws`` headings about z. A candidate is kept if every
        target, expressed in its frame, falls on a reached (voxel, nearest orientation) cell; the kept ones
        are ranked by the least reachability among the targets' voxels. The cells stand for their centres and
        nearest orientations, so a placement is a candidate to confirm by IK from it (some fail at a coarse
        ``resolution``; finer maps make more of them exact).

        Parameters
        ----------
        target_poses : array_like, shape (N, 4, 4) or (4, 4)
            Target poses of the map's frame, in the world.
        yaws : int, default 16
            Headings tried per grid point, evenly spaced over a full turn (>= 1).
        spacing : float, optional
            Grid step [m], > 0; None is the map's ``resolution``.
        height : float, default 0.0
            Height [m] of the base above the world's x–y plane.

        Returns
        -------
        BasePlacements
            The placements kept, best first (none if no candidate reaches every target).

        Raises
        ------
        KinematicsError
            If ``target_poses`` is not homogeneous transforms, ``yaws`` is not an integer >= 1, ``spacing``
            is not a positive number or ``height`` is not a finite number.
        """
        T = check_transform(target_poses, "target_poses")
        T = T.reshape(-1, 4, 4)
        yaws = check_count(yaws, "yaws")
        spacing = self.resolution if spacing is None else check_scalar(spacing, "spacing", positive=True)
        height = check_scalar(height, "height")
        if not len(self.centers):  # a map without voxels reaches nothing
            return BasePlacements(np.empty((0, 3)), np.empty((0, 4, 4)), np.empty(0), np.empty(0, dtype=np.int64))
        reach = float(np.linalg.norm(self.centers, axis=1).max()) + self.resolution
        lo, hi = T[:, :2, 3].min(axis=0) - reach, T[:, :2, 3].max(axis=0) + reach
        xs = np.arange(np.floor(lo[0] / spacing), np.ceil(hi[0] / spacing) + 1) * spacing
        ys = np.arange(np.floor(lo[1] / spacing), np.ceil(hi[1] / spacing) + 1) * spacing
        X, Y, A = np.meshgrid(xs, ys, np.arange(yaws) * (2 * np.pi / yaws), indexing="ij")
        poses = np.column_stack([X.ravel(), Y.ravel(), A.ravel()])
        # near enough to every target for the arm's reach
        d = np.linalg.norm(poses[:, None, :2] - T[None, :, :2, 3], axis=2)
        poses = poses[(d <= reach).all(axis=1)]
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        B = np.zeros((len(poses), 4, 4))
        B[:, 0, 0], B[:, 0, 1], B[:, 1, 0], B[:, 1, 1] = c, -s, s, c
        B[:, 2, 2] = B[:, 3, 3] = 1.0
        B[:, 0, 3], B[:, 1, 3], B[:, 2, 3] = poses[:, 0], poses[:, 1], height
        B_inv = np.linalg.inv(B)
        local = np.einsum("pij,njk->pnik", B_inv, T)  # every target in every base's frame
        P, N = len(poses), len(T)
        voxel = self.lookup(local[:, :, :3, 3].reshape(-1, 3)).reshape(P, N)
        orientation = self.nearest_orientation(local[:, :, :3, :3]).reshape(P, N)
        inside = voxel >= 0
        hit = np.zeros((P, N), dtype=bool)
        hit[inside] = self.reached[voxel[inside], orientation[inside]]
        level = np.where(inside, self.reachability[np.maximum(voxel, 0)], 0.0)
        count = hit.sum(axis=1)
        good = count == N
        score = level.min(axis=1)
        order = np.flatnonzero(good)[np.argsort(-score[good], kind="stable")]
        return BasePlacements(poses[order], B[order], score[order], count[order])

    def slice(self, axis: str = "z", value: float = 0.0) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The voxels of the layer through ``value`` along ``axis``.

        Parameters
        ----------
        axis : {"x", "y", "z"}, default "z"
            The axis across the layer.
        value : float, default 0.0
            Coordinate [m] along ``axis``; the layer is the one of voxel centres nearest it.

        Returns
        -------
        centres : ndarray, shape (k, 3)
            The layer's voxel centres [m].
        reachability : ndarray, shape (k,)
            Their reachability, in [0, 1].

        Raises
        ------
        KinematicsError
            If ``axis`` is not one of "x", "y", "z" or ``value`` is not a finite number.
        """
        k = "xyz".index(check_choice(axis, "axis", ("x", "y", "z")))
        value = check_scalar(value, "value")
        layer = np.abs(self.centers[:, k] - np.round(value / self.resolution) * self.resolution) < 0.5 * self.resolution
        return self.centers[layer], self.reachability[layer]

    def plot_slice(self, axis: str = "z", value: float = 0.0, ax: Axes | None = None, **scatter: Any) -> Axes:
        """A matplotlib map of the layer through ``value`` along ``axis``, coloured by reachability.

        Imports matplotlib on use. The layer is ``slice``'s, drawn over the other two axes with a colour
        bar from 0 to 1.

        Parameters
        ----------
        axis : {"x", "y", "z"}, default "z"
            The axis across the layer.
        value : float, default 0.0
            Coordinate [m] along ``axis``.
        ax : matplotlib.axes.Axes, optional
            2D axes to draw into; None makes a new figure.
        **scatter
            Keywords for ``ax.scatter`` other than ``c``, ``vmin`` and ``vmax``; ``marker`` defaults to "s"
            and ``cmap`` to "viridis".

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn into.

        Raises
        ------
        KinematicsError
            If ``axis`` is not one of "x", "y", "z", ``value`` is not a finite number, ``ax`` is not 2D matplotlib
            axes, or ``scatter`` holds ``c``, ``vmin`` or ``vmax``.
        """
        import matplotlib.pyplot as plt

        centres, level = self.slice(axis, value)
        others = [i for i in range(3) if i != "xyz".index(axis)]
        if ax is None:
            ax = plt.figure(figsize=(4.8, 4.2)).add_subplot(111)
        check_kind(ax, "ax", ("scatter", "set", "figure"), "2D matplotlib axes or None")
        if hasattr(ax, "zaxis"):  # (kinematics.plotting's axes checks lie a layer above this one)
            raise KinematicsError("ax must be 2D matplotlib axes for a slice; got a 3D axes")
        taken = sorted({"c", "vmin", "vmax"} & scatter.keys())
        if taken:
            raise KinematicsError(f"scatter must not hold c, vmin or vmax (the slice sets them); got {taken}")
        scatter.setdefault("marker", "s")
        scatter.setdefault("cmap", "viridis")
        points = ax.scatter(centres[:, others[0]], centres[:, others[1]], c=level, vmin=0.0, vmax=1.0, **scatter)
        names = "xyz"
        ax.set(xlabel=f"{names[others[0]]} [m]", ylabel=f"{names[others[1]]} [m]", aspect="equal",
               title=f"reachability, {axis} = {value:g} m")
        ax.figure.colorbar(points, ax=ax, label="fraction of orientations reached")
        return ax

    def colors(self) -> NDArray[np.float64]:
        """A colour per voxel by its reachability: red at 0 through yellow to green at 1.

        Returns
        -------
        ndarray, shape (M, 3)
            RGB in [0, 1].
        """
        r = self.reachability
        return np.column_stack([np.clip(2.0 * (1.0 - r), 0, 1), np.clip(2.0 * r, 0, 1), np.zeros_like(r)])

    def show(self, viewer: Any, name: str = "reachability", minimum: float = 1e-9, size: float | None = None) -> None:
        """Draw the voxels with reachability ≥ ``minimum`` as a point cloud in a viewer, coloured by :meth:`colors`.

        Parameters
        ----------
        viewer : kinematics.viewer.Viewer
            The viewer drawn in (its ``show_points``).
        name : str, default "reachability"
            Name of the point cloud in the scene; drawing again under the same name replaces it.
        minimum : float, default 1e-9
            Least reachability drawn: the default leaves out the voxels where nothing was reached.
        size : float, optional
            Point size [m], > 0; None is half the ``resolution``.

        Raises
        ------
        KinematicsError
            If ``viewer`` has no ``show_points``, ``minimum`` is not a finite number or ``size`` is not a positive
            number.
        """
        check_kind(viewer, "viewer", ("show_points",), "a kinematics Viewer (kin.viewer.Viewer(...))")
        keep = self.reachability >= check_scalar(minimum, "minimum")
        size = self.resolution * 0.5 if size is None else check_scalar(size, "size", positive=True)
        viewer.show_points(self.centers[keep], name=name, color=self.colors()[keep], size=size)


def workspace_voxels(robot: Robot, resolution: float, frame: str | None, rng: np.random.Generator,
                     samples: int = WORKSPACE_SAMPLES) -> NDArray[np.float64]:
    """Centres of the voxels a frame attains in random configurations, with their 26 neighbours each.

    Parameters
    ----------
    robot : Robot
        The robot (``random_q_batch`` and ``fk_batch`` are used).
    resolution : float
        The voxels' edge [m], > 0 (not checked here); the voxels are centred on a grid through the origin.
    frame : str or None
        The frame; None is ``robot.ee_frame``.
    rng : numpy.random.Generator
        Draws the configurations, uniformly within the joint limits.
    samples : int, default 20000
        Number of configurations (``WORKSPACE_SAMPLES``), >= 1.

    Returns
    -------
    ndarray, shape (M, 3)
        The voxel centres [m] in the world, without repeats, in lexicographic order.

    Raises
    ------
    KinematicsError
        If ``samples`` is not an integer >= 1, ``rng`` is invalid or ``frame`` is unknown.
    """
    P = robot.fk_batch(robot.random_q_batch(samples, rng), frame)[:, :3, 3]
    keys = np.unique(np.floor(P / resolution + 0.5).astype(np.int64), axis=0)
    offsets = np.array(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1], indexing="ij")).reshape(3, -1).T
    keys = np.unique((keys[:, None, :] + offsets[None]).reshape(-1, 3), axis=0)
    return np.asarray(keys * resolution, dtype=np.float64)


def _worker_robot(blob: bytes, frame: str | None) -> Robot:
    """The pickled robot ``blob`` in this process, unpickled (rebuilt from its source) on first use."""
    key = (hash(blob), frame)
    robot = _ROBOTS.get(key)
    if robot is None:
        robot = _ROBOTS[key] = pickle.loads(blob)
    return robot


def reach_chunk(blob: bytes, frame: str, centers: NDArray[np.float64], orientations: NDArray[np.float64],
                method: str, seed: Sequence[int] | np.random.SeedSequence, max_iter: int,
                restarts: int, collision_free: bool = False) -> NDArray[np.bool_]:
    """One task of ``reachability_map``: whether each (voxel centre, orientation) pose is reached by IK.

    Runs in a worker. The robot is unpickled from ``blob`` once per process (or is the caller's own, when
    the caller registered it for forked workers).

    Parameters
    ----------
    blob : bytes
        The pickled robot (its source text and edits).
    frame : str
        The frame solved for.
    centers : ndarray, shape (m, 3)
        Voxel centres [m] in the world.
    orientations : ndarray, shape (K, 4)
        Unit quaternions ``[w, x, y, z]`` tried at every centre.
    method : str
        ``"analytic"`` (EAIK, one thread) or a numerical method of ``robot.ik_batch``.
    seed : sequence of int or numpy.random.SeedSequence
        Seeds the random starts of a numerical method.
    max_iter : int
        Steps per start of a numerical method.
    restarts : int
        Extra random starts of a numerical method.
    collision_free : bool, default False
        Count a pose as reached only by a configuration free of self-collision; analytically, any branch
        of ``robot.ik_solutions`` that is free counts.

    Returns
    -------
    ndarray of bool, shape (m, K)
        Whether each pose was reached.

    Raises
    ------
    KinematicsError
        If ``frame`` is unknown, ``method`` is not a method of ``robot.ik_batch``, or ``"analytic"`` has no
        decomposition for the arm.
    """
    robot = _worker_robot(blob, frame)
    m, k = len(centers), len(orientations)
    R = unit_quat_to_matrix(orientations)
    poses = np.zeros((m, k, 4, 4))
    poses[:, :, :3, :3] = R[None]
    poses[:, :, :3, 3] = centers[:, None]
    poses[:, :, 3, 3] = 1.0
    T = poses.reshape(m * k, 4, 4)
    if method == "analytic":  # one EAIK thread per task: the engine spreads the tasks over the cores
        result = analytic_batch(robot, T, robot.frame_id(frame), None, (), threads=1)
        success = result.success.copy()
        if collision_free:  # the nearest branch collides: is any other branch free?
            for i in np.flatnonzero(success & robot.in_collision_batch(result.q)):
                success[i] = len(robot.ik_solutions(T[i], frame, collision_free=True)) > 0
    else:
        success = robot.ik_batch(T, frame, method=method, max_iter=max_iter, restarts=restarts,
                                 rng=np.random.default_rng(seed), collision_free=collision_free).success
    return success.reshape(m, k)


def _analytic_held(robot: Robot, frame: str | None) -> tuple[int, ...] | None:
    """The chain joints an analytic solve of ``frame`` holds (none for a chain of at most six joints), or None
    where no analytic decomposition is known."""
    from ..ik.analytic import analytic_chain, chain_joints, redundant_hold

    fid = robot.frame_id(frame)
    try:
        held = tuple(redundant_hold(chain_joints(robot, fid), []))
        chain = analytic_chain(robot, fid, held)
        chain.solver(tuple(0.0 for _ in held))
    except KinematicsError:
        return None
    return held


def reachability_map(robot: Robot, resolution: float = 0.05, orientations: int = 50, frame: str | None = None,
                     client: Any = None, rng: int | np.random.Generator | None = None, *, method: str = "auto",
                     chunk: int = CHUNK_VOXELS, max_iter: int = NUMERICAL_MAX_ITER,
                     restarts: int = NUMERICAL_RESTARTS, progress: bool | None = None,
                     scheduler: str = "processes", workers: int | None = None,
                     collision_free: bool = False) -> ReachabilityMap:
    """The reachability map of a frame: per voxel, the fraction of orientations over SO(3) reached by IK.

    See the module docstring. The voxels are those the frame attains in ``WORKSPACE_SAMPLES`` random
    configurations, with their neighbours; each is tried at its centre in the same ``orientations``
    orientations (``super_fibonacci``). A numerical map is a lower bound: a numerical failure does
    not prove a pose unreachable.

    Parameters
    ----------
    robot : Robot
        The robot.
    resolution : float, default 0.05
        The voxels' edge [m], > 0.
    orientations : int, default 50
        Orientations tried per voxel (>= 1).
    frame : str, optional
        The frame mapped; None is ``robot.ee_frame``.
    client : dask.distributed.Client or str, optional
        None runs the tasks on this machine with dask's ``scheduler``; a Client, or a scheduler address
        ``"tcp://host:port"`` (connected to and closed here), runs them on that cluster.
    rng : int or numpy.random.Generator, optional
        Draws the voxels and the seeds of the numerical restarts: the same ``rng`` (and ``chunk``) gives the
        same map on any engine.
    method : {"auto", "analytic", "dls", "pinv", "transpose"}, default "auto"
        ``"auto"`` is ``"analytic"`` where the arm has an analytic decomposition with no joint held (a chain
        of at most six joints), else ``"dls"``. ``"analytic"`` on a redundant arm holds its last chain joints
        at the value within their limits nearest 0, so its map is then a lower bound too.
    chunk : int, default 64
        Voxels per task (``CHUNK_VOXELS``), >= 1, each with all orientations.
    max_iter : int, default 40
        Steps per start of a numerical query (``NUMERICAL_MAX_ITER``), >= 1.
    restarts : int, default 2
        Extra random starts of a numerical query (``NUMERICAL_RESTARTS``), >= 0.
    progress : bool, optional
        Show a progress bar; None shows one from ``PROGRESS_FROM`` (100 000) queries on.
    scheduler : {"processes", "threads", "sync"}, default "processes"
        Dask's local scheduler when ``client`` is None; processes are forked where the system can, so they
        use the caller's robot as it is.
    workers : int, optional
        Local workers (>= 1) when ``client`` is None; None is the number of cores.
    collision_free : bool, default False
        Count an orientation as reached only by a configuration free of self-collision
        (``robot.in_collision``).

    Returns
    -------
    ReachabilityMap
        The voxels, their reachability and the orientations reached in each.

    Raises
    ------
    KinematicsError
        If a number or count is out of range, ``method``, ``scheduler`` or ``client`` is not one of the choices
        (or no scheduler answers at the address ``client``), ``frame`` is unknown or moved by fewer than 6
        degrees of freedom, ``rng`` is invalid,
        ``collision_free`` is not a bool, or ``method="analytic"`` and the arm has no analytic decomposition for
        ``frame``.
    """
    import dask

    check_kind(robot, "robot", *ROBOT)
    resolution = check_scalar(resolution, "resolution", positive=True)
    orientations = check_count(orientations, "orientations")
    chunk = check_count(chunk, "chunk")
    max_iter, restarts = check_count(max_iter, "max_iter"), check_count(restarts, "restarts", 0)
    collision_free = check_collision_free(collision_free)
    if method not in ("auto", "analytic", "dls", "pinv", "transpose"):
        raise KinematicsError(f"method must be one of auto, analytic, dls, pinv, transpose; got {method!r}")
    if scheduler not in ("processes", "threads", "sync"):
        raise KinematicsError(f"scheduler must be one of processes, threads, sync; got {scheduler!r}")
    fid = robot.frame_id(frame)
    name = robot.model.frames[fid].name
    moving = robot.dof - len(chain(robot, fid).off_chain)  # the IK chain's count (it refuses 0 itself)
    if moving < 6:  # its poses are a set of measure zero in SE(3): every voxel would score 0
        raise KinematicsError(
            f"{robot.name}: {moving} degrees of freedom move {name!r}; the reachability index counts orientations "
            "over SO(3) reached at each voxel and needs at least 6 (with fewer, every voxel scores 0): "
            "kin.workspace.sample_workspace gives the positions this frame reaches"
        )
    generator = check_rng(rng)
    held = _analytic_held(robot, name) if method in ("auto", "analytic") else None
    if method == "auto":  # analytic only where it is exact: no chain joint held
        method = "analytic" if held == () else "dls"
    elif method == "analytic" and held is None:
        raise KinematicsError(f"{robot.name}: no analytic solution is known for {name!r}; use method='dls'")
    centers = workspace_voxels(robot, resolution, name, generator)
    quats = super_fibonacci(orientations)
    seeds = np.random.SeedSequence(generator.integers(2**63)).spawn((len(centers) + chunk - 1) // chunk)
    blob = pickle.dumps(robot)  # what a worker rebuilds the robot from: its source text and edits
    parts = [(centers[i * chunk:(i + 1) * chunk], seed) for i, seed in enumerate(seeds)]
    queries = len(centers) * orientations
    show = queries >= PROGRESS_FROM if progress is None else bool(progress)
    if client is None:
        # forked workers and threads use this very robot (already built, its solvers cached); only workers of a
        # distributed cluster rebuild it from the URDF
        _ROBOTS[(hash(blob), name)] = robot
        tasks = [dask.delayed(reach_chunk)(blob, name, c, quats, method, s, max_iter, restarts, collision_free)
                 for c, s in parts]
        n_workers = (os.cpu_count() or 1) if workers is None else check_count(workers, "workers")
        options: dict[str, Any] = {"scheduler": scheduler, "num_workers": n_workers}
        if scheduler == "processes" and "fork" in multiprocessing.get_all_start_methods():
            # forked workers start at once and need no `if __name__ == "__main__":` guard in the caller's script
            options["config"] = {"multiprocessing.context": "fork"}
        try:
            if show:
                from dask.diagnostics import ProgressBar

                with ProgressBar(), dask.config.set(options.pop("config", {})):
                    results = dask.compute(*tasks, **options)
            else:
                with dask.config.set(options.pop("config", {})):
                    results = dask.compute(*tasks, **options)
        finally:
            _ROBOTS.pop((hash(blob), name), None)  # the caller's robot is not kept here
    else:
        results = _on_cluster(client, blob, name, parts, quats, method, max_iter, restarts, show, collision_free)
    reached = np.concatenate(results, axis=0) if results else np.zeros((0, orientations), dtype=bool)
    return ReachabilityMap(centers, reached.mean(axis=1), reached, quats, resolution, name, method)


def _on_cluster(client: Any, blob: bytes, frame: str, parts: list[tuple[NDArray[np.float64], Any]],
                quats: NDArray[np.float64], method: str, max_iter: int, restarts: int,
                show: bool, collision_free: bool) -> list[NDArray[np.bool_]]:
    """The chunks on a dask.distributed cluster: ``client`` a Client or a scheduler address."""
    from dask.distributed import Client, progress

    own = isinstance(client, str)
    if own:
        address = client
        try:
            client = Client(address)
        except (ValueError, OSError) as error:  # a malformed address, or no scheduler there
            raise KinematicsError(f"client: no dask scheduler at {address!r:.80} ({error})") from None
    elif not isinstance(client, Client):
        raise KinematicsError(f"client must be None, a dask.distributed.Client or an address 'tcp://host:port'; "
                              f"got {client!r:.80}")
    try:
        futures = [client.submit(reach_chunk, blob, frame, c, quats, method, s, max_iter, restarts, collision_free,
                                 pure=False) for c, s in parts]
        if show:
            progress(futures)
        return list(client.gather(futures))
    finally:
        if own:
            client.close()
