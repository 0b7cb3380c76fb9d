"""Workspaces by sampling (chapter §3.8.1): reachable and dexterous, and a plot of either.

The *reachable* workspace is the set of positions a frame reaches in at least one orientation;
the *dexterous* workspace the positions it reaches in every orientation. Both are estimated
from ``n`` configurations drawn uniformly within the joint limits (``robot.random_q_batch``).

The dexterous estimate bins positions into cubic voxels and asks, per voxel, how much of the
robot's own orientation set it covers: a reference set of orientations is drawn from all
samples (so a planar arm is measured against the rotations about its plane's normal and a 6R
arm against all of SO(3)), and a voxel's *dexterity* is the fraction of references lying within
``angle`` of an orientation reached in that voxel. This is the reachability index of
Zacharias, Borst and Hirzinger (IROS 2007, "Capturing robot workspace structure"), with the
sphere of approach directions replaced by the robot's reachable orientations.

``reachability_map`` (``kinematics.workspace.reachability``) measures the same index by inverse kinematics
instead of by sampling, voxel by voxel over orientations spread evenly over SO(3), on dask.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..spatial.quaternions import matrix_to_quat
from ..validation import ROBOT, check_array, check_count, check_kind, check_rng, check_scalar

if TYPE_CHECKING:  # Pinocchio and matplotlib load on use only
    from matplotlib.axes import Axes

    from ..robot import Robot

DEXTERITY_ANGLE = 0.2
"""[rad] An orientation counts as reached in a voxel if one sample there lies within this angle."""
REFERENCE_ORIENTATIONS = 200
"""Size of the reference set of orientations that a voxel's dexterity is measured against."""


def sample_workspace(
    robot: Robot, n: int, frame: str | None = None, rng: int | np.random.Generator | None = None
) -> NDArray[np.float64]:
    """Positions of a frame at random configurations drawn uniformly within the joint limits.

    Parameters
    ----------
    robot : Robot
        The robot (``random_q_batch`` and ``fk_batch`` are used).
    n : int
        Number of configurations (>= 1).
    frame : str, optional
        The frame whose origin is sampled; None is ``robot.ee_frame``.
    rng : int or numpy.random.Generator, optional
        Draws the configurations.

    Returns
    -------
    ndarray, shape (n, 3)
        The frame's origin [m] in the world at each configuration.

    Raises
    ------
    KinematicsError
        If ``n`` is not an integer >= 1, ``rng`` is invalid or ``frame`` is unknown.
    """
    check_kind(robot, "robot", *ROBOT)
    return robot.fk_batch(robot.random_q_batch(n, rng), frame)[:, :3, 3]


@dataclass(frozen=True)
class DexterityMap:
    """The voxels a frame reached in a sampling, with the dexterity of each, as :func:`dexterity_map` returns them.

    Parameters
    ----------
    centres : ndarray, shape (k, 3)
        Voxel centres [m] in the world, on the grid of edge ``voxel`` through the origin, in lexicographic order.
    dexterity : ndarray, shape (k,)
        Fraction in [0, 1] of the reference orientations reached within the angle in each voxel.
    samples : ndarray of int, shape (k,)
        Number of sampled configurations whose frame position fell in each voxel.
    voxel : float
        The voxels' edge [m].
    """

    centres: NDArray[np.float64]
    dexterity: NDArray[np.float64]
    samples: NDArray[np.intp]
    voxel: float


def dexterity_map(robot: Robot, n: int, voxel: float, frame: str | None = None, angle: float = DEXTERITY_ANGLE,
                  references: int = REFERENCE_ORIENTATIONS,
                  rng: int | np.random.Generator | None = None) -> DexterityMap:
    """Dexterity of every voxel that a frame reaches in ``n`` random configurations.

    See the module docstring for the measure. The voxels are cubes of edge ``voxel`` centred on a grid
    through the world origin. Voxels with few samples cannot reach a dexterity of 1: use ``n`` large
    enough that the voxels of interest hold many more samples than ``references``.

    Parameters
    ----------
    robot : Robot
        The robot (``random_q_batch`` and ``fk_batch`` are used).
    n : int
        Number of configurations drawn uniformly within the joint limits (>= 1).
    voxel : float
        The voxels' edge [m], > 0.
    frame : str, optional
        The frame measured; None is ``robot.ee_frame``.
    angle : float, default 0.2
        Orientation resolution [rad] (``DEXTERITY_ANGLE``), > 0: a reference orientation counts as reached in a
        voxel if a sample there lies within this rotation angle of it.
    references : int, default 200
        Size of the reference set (``REFERENCE_ORIENTATIONS``), drawn without replacement from the sampled
        orientations (all of them if fewer).
    rng : int or numpy.random.Generator, optional
        Draws the configurations and the reference set.

    Returns
    -------
    DexterityMap
        The reached voxels: their centres, dexterity and sample counts.

    Raises
    ------
    KinematicsError
        If ``robot`` is not a Robot, ``voxel`` or ``angle`` is not a positive number, ``n`` or ``references`` is
        not an integer >= 1, ``rng`` is invalid or ``frame`` is unknown.
    """
    check_kind(robot, "robot", *ROBOT)
    voxel = check_scalar(voxel, "voxel", positive=True)
    angle = check_scalar(angle, "angle", positive=True)
    references = check_count(references, "references")
    rng = check_rng(rng)
    H = robot.fk_batch(robot.random_q_batch(n, rng), frame)
    keys = np.floor(H[:, :3, 3] / voxel + 0.5).astype(np.int64)
    quats = matrix_to_quat(H[:, :3, :3])
    ref = quats[rng.choice(len(quats), size=min(int(references), len(quats)), replace=False)]
    # two rotations are within `angle` of each other iff |q1 · q2| >= cos(angle / 2)
    near = np.abs(quats @ ref.T) >= np.cos(angle / 2)
    cells, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    order = np.argsort(inverse.ravel(), kind="stable")
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    covered = np.logical_or.reduceat(near[order], starts, axis=0)
    centres = cast("NDArray[np.float64]", cells * voxel)  # int64 × float is float64; numpy's stubs say `floating`
    return DexterityMap(centres, covered.mean(axis=1), counts, voxel)


def dexterous_workspace(robot: Robot, n: int, voxel: float, threshold: float = 1.0, frame: str | None = None,
                        angle: float = DEXTERITY_ANGLE, references: int = REFERENCE_ORIENTATIONS,
                        rng: int | np.random.Generator | None = None) -> NDArray[np.float64]:
    """Centres of the voxels whose dexterity is at least ``threshold``: the dexterous workspace at 1.

    See :func:`dexterity_map`. For a planar 2R arm with ``l1 = l2`` this is the voxel at the base;
    with ``l1 ≠ l2`` it is empty (§3.8.1).

    Parameters
    ----------
    robot : Robot
        The robot (``random_q_batch`` and ``fk_batch`` are used).
    n : int
        Number of configurations drawn uniformly within the joint limits (>= 1).
    voxel : float
        The voxels' edge [m], > 0.
    threshold : float, default 1.0
        Least dexterity kept, > 0; 1 keeps the voxels that reach every reference orientation.
    frame : str, optional
        The frame measured; None is ``robot.ee_frame``.
    angle : float, default 0.2
        Orientation resolution [rad] (``DEXTERITY_ANGLE``), > 0, as in :func:`dexterity_map`.
    references : int, default 200
        Size of the reference set of orientations (``REFERENCE_ORIENTATIONS``), as in :func:`dexterity_map`.
    rng : int or numpy.random.Generator, optional
        Draws the configurations and the reference set.

    Returns
    -------
    ndarray, shape (k, 3)
        The centres [m] in the world of the voxels kept (k may be 0).

    Raises
    ------
    KinematicsError
        If ``robot`` is not a Robot, ``threshold``, ``voxel`` or ``angle`` is not a positive number, ``n`` is not
        an integer >= 1, ``rng`` is invalid or ``frame`` is unknown.
    """
    check_kind(robot, "robot", *ROBOT)
    threshold = check_scalar(threshold, "threshold", positive=True)
    found = dexterity_map(robot, n, voxel, frame, angle, references, rng)
    return found.centres[found.dexterity >= threshold]


def plot_workspace(points: ArrayLike, ax: Axes | None = None, **scatter: Any) -> Axes:
    """Scatter plot of positions: in the x–y plane if they all share one z, else in 3D.

    Imports matplotlib on use. Into a 2D ``ax`` the points are drawn by their x and y only.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Positions [m].
    ax : matplotlib.axes.Axes, optional
        Axes (2D or 3D) to draw into; None makes a new figure, with 3D axes unless the points share one z.
    **scatter
        Keywords for ``ax.scatter`` (e.g. ``c=dexterity``); ``s`` defaults to 2.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into, labelled in metres (equal aspect in 2D).

    Raises
    ------
    KinematicsError
        If ``points`` is not an array of finite numbers of shape (n, 3), or ``ax`` is not matplotlib axes.
    """
    import matplotlib.pyplot as plt

    points = check_array(points, "points", (None, 3), batch=False)
    if ax is not None:  # (kinematics.plotting's axes checks lie a layer above this one)
        check_kind(ax, "ax", ("scatter", "set"), "matplotlib axes or None")
    planar = len(points) == 0 or np.ptp(points[:, 2]) < 1e-12
    if ax is None:
        fig = plt.figure(figsize=(4.5, 4.5))
        ax = fig.add_subplot(111) if planar else fig.add_subplot(111, projection="3d")
    scatter.setdefault("s", 2)
    if hasattr(ax, "zaxis"):
        ax.scatter(points[:, 0], points[:, 1], points[:, 2], **scatter)
        ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    else:
        ax.scatter(points[:, 0], points[:, 1], **scatter)
        ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal")
    return ax


from .reachability import BasePlacements as BasePlacements  # noqa: E402  (§3.8.1 by inverse kinematics, on dask)
from .reachability import ReachabilityMap as ReachabilityMap  # noqa: E402
from .reachability import reachability_map as reachability_map  # noqa: E402

__all__ = ["DEXTERITY_ANGLE", "REFERENCE_ORIENTATIONS", "BasePlacements", "DexterityMap", "ReachabilityMap",
           "dexterity_map", "dexterous_workspace", "plot_workspace", "reachability_map", "sample_workspace"]
