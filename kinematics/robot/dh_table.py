"""A Denavit–Hartenberg table read off a serial chain of a URDF robot (chapter §3.7.1).

``robot_to_dh`` (also known as ``dh_from_robot``) takes the movable joints on the path from a base frame to a tip frame,
finds their axis lines at the zero configuration and assigns DH frames by the chapter's
procedure. Standard convention (Eq. 3.162), frame {i} for i = 1 … n−1:

* ẑ_{i−1} is the axis of joint i (its positive direction, so a positive q turns or moves
  positively), and ẑ_0 goes through the origin of {0};
* skew axes: the origin of {i} is the foot on ẑ_i of the common normal of ẑ_{i−1} and ẑ_i,
  and x̂_i points along that normal away from ẑ_{i−1}, so ``a_i > 0``;
* intersecting axes: the origin is the intersection and x̂_i = ẑ_{i−1} × ẑ_i / |…| (the sign
  choice of step 3b, fixed here), so ``a_i = 0`` (below ``intersect_tol``) and ``0 < α_i < π``;
* parallel axes: the common normal through the origin of {i−1}, so ``d_i = 0``, ``a_i > 0``;
  coincident axes: the same origin, x̂_i = x̂_{i−1}, so ``a_i = d_i = θ_i = 0`` at q = 0.

Frame {0}: its origin is the point of joint 1's axis nearest the base frame's origin, x̂_0 is
the base x̂ projected on the plane normal to ẑ_0 (the base ŷ if x̂ lies along ẑ_0). Frame {n}:
ẑ_n = ẑ_{n−1} (α_n = 0), and x̂_n points from joint n's axis to the tip origin, which is then
the origin of {n} (``a_n`` is the tip's distance from that axis; if it is on the axis,
x̂_n = x̂_{n−1} and the origin is the tip's foot on the axis).

The modified (Craig) table uses the same common normals: its frame {i} has ẑ_i along joint
i's axis, the origin at the foot of the normal on that axis, and the same x̂_i; its row i
holds ``a_{i−1}, α_{i−1}, d_i, θ_i``.

``table.base`` is the pose of {0} in the base frame and ``table.tool`` the pose of the tip in
{n}, so ``table.fk(q) = base_frame⁻¹ · tip_frame`` of the robot. Joint coordinates keep their
zero: the value of θ_i (revolute) or d_i (prismatic) at the robot's q = 0 is the link's
``offset`` (with ``theta = 0`` or ``d = 0``). Lengths in metres, angles in radians.

The tolerances only choose a case; the frames of every case lie exactly on the joint axes,
so the table reproduces the robot to rounding, except for two axes within ``parallel_tol`` of
parallel that are not exactly so, where the error is about ``parallel_tol`` × arm length.
"""

from __future__ import annotations

from itertools import pairwise
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..dh import CONVENTIONS, DHLink, DHTable
from ..errors import KinematicsError
from ..spatial.transforms import invert_transform
from ..validation import NAME_PATTERN, ROBOT, check_choice, check_kind, check_scalar

if TYPE_CHECKING:
    from .robot import Robot

_Axis = tuple[NDArray[np.float64], NDArray[np.float64]]
"""A joint axis line: (point, unit direction) in the base frame."""
_Normal = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]
"""A common normal ``(f, g, x)``: from f on one axis to g on the next, along unit x."""

PARALLEL_TOL = 1e-9
"""Two axes are parallel when the sine of the angle between them is below this."""

INTERSECT_TOL = 1e-9
"""Two axes meet (or coincide, or the tip is on the last axis) when closer than this [m]."""

JOINT_KINDS = {"revolute": "revolute", "continuous": "revolute", "prismatic": "prismatic"}
"""Robot joint kinds (``kinematics.configuration``) → DH joint types."""


def robot_to_dh(
    robot: Robot,
    tip: str | None = None,
    base: str | None = None,
    convention: str = "standard",
    *,
    parallel_tol: float = PARALLEL_TOL,
    intersect_tol: float = INTERSECT_TOL,
) -> DHTable:
    """The Denavit–Hartenberg table of a robot's chain of movable joints from ``base`` to ``tip``.

    Frames are assigned by the chapter's procedure (§3.7.1; the cases are in the module docstring).
    ``table.fk(q)`` is the pose of ``tip`` in ``base`` for the chain's joint values ``q`` (in
    ``table.joint_names`` order); revolute and continuous joints become revolute links, prismatic joints
    prismatic links, and joint names and limits are copied. Also known as ``dh_from_robot``.

    Parameters
    ----------
    robot : Robot
        The robot.
    tip : str, optional
        The last frame; None is ``robot.ee_frame``.
    base : str, optional
        The first frame, on the path from the root to ``tip``; None is the world (the root).
    convention : {"standard", "modified"}, default "standard"
        The table's convention (chapter Eq. 3.162, or Craig's).
    parallel_tol : float, default 1e-9
        Two axes are parallel when the sine of the angle between them is below this.
    intersect_tol : float, default 1e-9
        Two axes meet (or coincide, or the tip is on the last axis) when closer than this [m].

    Returns
    -------
    DHTable
        The table, with ``base`` the pose of frame {0} in ``base`` and ``tool`` the pose of ``tip`` in {n};
        it reproduces the robot to rounding (to about ``parallel_tol`` × arm length for axes within
        ``parallel_tol`` of parallel).

    Raises
    ------
    KinematicsError
        If a frame is unknown, ``base`` is not on the path to ``tip``, there is no movable joint between them,
        a joint is neither revolute, continuous nor prismatic, or a tolerance is not > 0.

    Examples
    --------
    >>> import kinematics as kin
    >>> table = robot_to_dh(kin.load("ur5"))  # |a|, |d| as in Universal Robots' published table
    >>> [round(abs(link.a), 6) for link in table.links], [round(abs(link.d), 6) for link in table.links]
    ([0.0, 0.425, 0.39225, 0.0, 0.0, 0.0], [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823])
    """
    check_kind(robot, "robot", *ROBOT)
    check_choice(convention, "convention", CONVENTIONS)
    parallel_tol = check_scalar(parallel_tol, "parallel_tol", positive=True)
    intersect_tol = check_scalar(intersect_tol, "intersect_tol", positive=True)
    model, data = robot.model, robot.data
    tip = robot.ee_frame if tip is None else tip
    tip_id = robot.frame_id(tip, "tip")
    base_id = None if base is None else robot.frame_id(base, "base")
    chain = _chain(model, base_id, tip_id, base, tip)
    kinds = [_kind(robot, j) for j in chain]

    pin.framesForwardKinematics(model, data, robot.pinocchio_q(np.zeros(robot.dof)))
    world_base = np.eye(4) if base_id is None else data.oMf[base_id].homogeneous
    base_world = invert_transform(world_base)
    axes = [_axis(data, j, kind, base_world) for j, kind in zip(chain, kinds, strict=True)]
    tip_pose = base_world @ data.oMf[tip_id].homogeneous

    origin0 = _foot(*axes[0], np.zeros(3))
    x0 = _base_x(axes[0][1], parallel_tol)
    normals = _common_normals(axes, origin0, x0, tip_pose[:3, 3], parallel_tol, intersect_tol)
    directions = [u for _, u in axes]
    frames = [_make_frame(origin0, x0, directions[0])]
    if convention == "standard":  # {k} on axis k+1, {n} on axis n
        frames += [
            _make_frame(g, x, z) for (_f, g, x), z in zip(normals, directions[1:] + directions[-1:], strict=True)
        ]
        rows = [_standard_row(invert_transform(A) @ B) for A, B in pairwise(frames)]
    else:  # {k} on axis k
        frames += [_make_frame(f, x, z) for (f, _g, x), z in zip(normals, directions, strict=True)]
        rows = [_modified_row(invert_transform(A) @ B) for A, B in pairwise(frames)]

    links = [_link(robot, j, kind, row) for j, kind, row in zip(chain, kinds, rows, strict=True)]
    name = robot.name if NAME_PATTERN.fullmatch(robot.name) else "dh_robot"
    tool = invert_transform(frames[-1]) @ tip_pose
    return DHTable(links, convention=convention, name=name, base=frames[0], tool=tool)


dh_from_robot = robot_to_dh  # the contract's older name (its docstring is robot_to_dh's)


def _chain(model: pin.Model, base_id: int | None, tip_id: int, base: str | None, tip: str) -> list[int]:
    """Pinocchio joint ids from just after ``base``'s joint down to ``tip``'s joint."""
    path = list(model.supports[model.frames[tip_id].parentJoint])  # root (0) … tip joint
    base_joint = 0 if base_id is None else model.frames[base_id].parentJoint
    if base_joint not in path:
        raise KinematicsError(f"base must be a frame on the path from the root to tip {tip!r:.80}; got {base!r:.80}")
    chain = path[path.index(base_joint) + 1:]
    if not chain:
        raise KinematicsError(f"there is no movable joint between base {base!r:.80} and tip {tip!r:.80}")
    return chain


def _kind(robot: Robot, j: int) -> str:
    joint = robot.coordinates.joints[j - 1]
    if joint.kind not in JOINT_KINDS:
        raise KinematicsError(
            f"joint {joint.name!r} is {joint.kind}; a DH table holds only revolute, continuous and prismatic joints"
        )
    return JOINT_KINDS[joint.kind]


def _axis(data: pin.Data, j: int, kind: str, base_world: NDArray[np.float64]) -> _Axis:
    """Point and unit direction of joint j's axis line in the base frame.

    From the joint's motion subspace S = (v, ω) in its own frame: a revolute axis has
    direction ω through ω × v / |ω|²; a prismatic axis has direction v, through the joint origin.
    """
    S = np.asarray(data.joints[j].S).reshape(6, -1)[:, 0]
    v, w = S[:3], S[3:]
    if kind == "revolute":
        direction, point = w, np.cross(w, v) / (w @ w)
    else:
        direction, point = v, np.zeros(3)
    H = base_world @ data.oMi[j].homogeneous
    direction = H[:3, :3] @ direction
    return H[:3, :3] @ point + H[:3, 3], direction / np.linalg.norm(direction)


def _foot(point: NDArray[np.float64], direction: NDArray[np.float64], p: NDArray[np.float64]) -> NDArray[np.float64]:
    """The point of the line (point, unit direction) nearest p."""
    return point + ((p - point) @ direction) * direction


def _unit_normal_to(v: NDArray[np.float64], z: NDArray[np.float64]) -> NDArray[np.float64]:
    """v with its component along unit z removed (twice, for rounding), normalised."""
    for _ in range(2):
        v = v - (v @ z) * z
        v = v / np.linalg.norm(v)
    return v


def _base_x(z0: NDArray[np.float64], parallel_tol: float) -> NDArray[np.float64]:
    ex, ey = np.eye(3)[0], np.eye(3)[1]
    return _unit_normal_to(ex if np.linalg.norm(np.cross(ex, z0)) > parallel_tol else ey, z0)


def _common_normals(
    axes: list[_Axis],
    origin0: NDArray[np.float64],
    x0: NDArray[np.float64],
    tip: NDArray[np.float64],
    parallel_tol: float,
    intersect_tol: float,
) -> list[_Normal]:
    """``(f_k, g_k, x_k)`` for k = 1 … n: the common normal of axes k and k+1 runs from f_k on
    axis k to g_k on axis k+1 along x_k; for k = n, from axis n to the tip point."""
    out, prev, prev_x = [], origin0, x0
    for (p, u), (r, w) in pairwise(axes):
        c = np.cross(u, w)
        s = np.linalg.norm(c)
        if s > parallel_tol:  # skew or intersecting: x along ±c, exactly normal to both axes
            f = p + (np.cross(r - p, w) @ c) / (s * s) * u
            g = r + (np.cross(r - p, u) @ c) / (s * s) * w
            distance = (r - p) @ c / s  # signed, along c
            x = -c / s if distance < -intersect_tol else c / s
        else:  # parallel: the normal through the previous origin; g in the plane normal to u, so d = 0
            f = prev
            g = r + ((f - r) @ u) / (w @ u) * w
            gap = g - f
            x = gap if np.linalg.norm(gap) > intersect_tol else prev_x
        x = _unit_normal_to(x, w)
        out.append((f, g, x))
        prev, prev_x = g, x
    p, u = axes[-1]
    f = _foot(p, u, tip)
    gap = tip - f
    if np.linalg.norm(gap) > intersect_tol:
        out.append((f, tip, _unit_normal_to(gap, u)))
    else:
        out.append((f, f, _unit_normal_to(prev_x, u)))
    return out


def _make_frame(origin: NDArray[np.float64], x: NDArray[np.float64], z: NDArray[np.float64]) -> NDArray[np.float64]:
    """The 4×4 pose with axes x̂, ẑ × x̂, ẑ at ``origin``."""
    H = np.eye(4)
    H[:3, 0], H[:3, 1], H[:3, 2], H[:3, 3] = x, np.cross(z, x), z, origin
    return H


def _standard_row(T: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """(a, α, d, θ) with T = Rz(θ) Tz(d) Tx(a) Rx(α) (Eq. 3.162)."""
    theta = np.arctan2(T[1, 0], T[0, 0])
    alpha = np.arctan2(T[2, 1], T[2, 2])
    a = T[0, 3] * np.cos(theta) + T[1, 3] * np.sin(theta)
    return float(a), float(alpha), float(T[2, 3]), float(theta)


def _modified_row(T: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """(a, α, d, θ) with T = Rx(α) Tx(a) Rz(θ) Tz(d) (Craig)."""
    alpha = np.arctan2(-T[1, 2], T[2, 2])
    theta = np.arctan2(-T[0, 1], T[0, 0])
    d = -T[1, 3] * np.sin(alpha) + T[2, 3] * np.cos(alpha)
    return float(T[0, 3]), float(alpha), float(d), float(theta)


def _link(robot: Robot, j: int, kind: str, row: tuple[float, float, float, float]) -> DHLink:
    a, alpha, d, theta = row
    joint = robot.coordinates.joints[j - 1]
    bounds = robot.lower[joint.idx_user], robot.upper[joint.idx_user]
    lower, upper = (float(v) if np.isfinite(v) else None for v in bounds)
    if kind == "revolute":
        return DHLink(a, alpha, d, 0.0, "revolute", offset=theta, lower=lower, upper=upper, name=joint.name)
    return DHLink(a, alpha, 0.0, theta, "prismatic", offset=d, lower=lower, upper=upper, name=joint.name)
