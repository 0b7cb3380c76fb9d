"""``kinematics check``: Pinocchio's FK and Jacobians against independent references.

At many random configurations within the limits, compare
* FK with the pure-numpy DH product (robots made from a DH table) and with yourdfpy's
  own URDF forward kinematics (every robot);
* the Jacobian with the chapter's column-by-column construction (Eqs. 3.213–3.217),
  from DH frames where there is a table and from the joint axes otherwise;
* Pinocchio's Jacobian with finite differences on the manifold (``pin.integrate``), and
  the user-coordinate Jacobian with central differences in user coordinates.

Long chains. yourdfpy computes a pose as a product over the path (through numpy's
``multi_dot``, whose ordering step is cubic in the path length): 0.06 s for 64 joints, 42 s for
500, a RecursionError near 1,000. Its row is therefore skipped, with the reason in the table,
for frames more than :data:`YOURDFPY_MAX_DEPTH` joints below the root; yourdfpy's model is built once
per robot and thread.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin
import yourdfpy
from numpy.typing import ArrayLike, NDArray

from .closed_form import dh_geometric_jacobian, geometric_jacobian
from .validation import check_count, check_rng

if TYPE_CHECKING:
    from .robot import Robot

FD_STEP = 1e-6
"""Finite-difference step [rad or m]."""
YOURDFPY_MAX_DEPTH = 64
"""Deepest frame (joints from the root, fixed ones included) compared with yourdfpy; deeper ones skip the row."""
YOURDFPY_ROW = "FK vs yourdfpy"


@dataclass(frozen=True)
class CheckRow:
    """One comparison: the largest deviation over all samples against its tolerance."""

    name: str
    samples: int
    deviation: float
    tolerance: float
    skipped: str = ""
    """Why the comparison was not made (empty when it was)."""

    @property
    def ok(self) -> bool:
        return bool(self.skipped) or self.deviation <= self.tolerance


def check_robot(robot: Robot, samples: int = 100, rng: int | np.random.Generator | None = 0, frame: str | None = None,
                exact_tol: float = 1e-9, fd_tol: float = 1e-6) -> list[CheckRow]:
    """Run every applicable comparison on ``robot`` at ``frame`` (default ``ee_frame``)."""
    samples = check_count(samples, "samples")
    rng = check_rng(rng)
    frame = robot.ee_frame if frame is None else frame
    robot.frame_id(frame)  # a known frame
    Q = robot.random_q_batch(samples, rng)
    rows = []
    if (dh := robot.dh) is not None and frame == robot.ee_frame:
        rows.append(CheckRow(
            "FK vs DH product (Eq. 3.159, 3.162)", samples, _max(lambda q: robot.fk(q) - dh.fk(q), Q), exact_tol))
        rows.append(CheckRow(
            "Jacobian vs DH construction (Eqs. 3.213-3.217)", samples,
            _max(lambda q: robot.jacobian(q) - dh_geometric_jacobian(dh, q), Q), exact_tol))
    depth = frame_depth(robot, frame)
    if depth > YOURDFPY_MAX_DEPTH:
        rows.append(CheckRow(YOURDFPY_ROW, 0, 0.0, exact_tol, skipped=(
            f"{frame} is {depth} joints deep; yourdfpy's FK is cubic in the depth (limit {YOURDFPY_MAX_DEPTH})")))
    elif (urdf_fk := robot.thread_cache(("crosscheck", "yourdfpy"), _yourdfpy_fk, robot)[0]) is not None:
        rows.append(CheckRow(
            YOURDFPY_ROW, samples, _max(lambda q: robot.fk(q, frame) - urdf_fk(q, frame), Q), exact_tol))
    rows.append(CheckRow(
        "Jacobian vs joint-axis construction (Eq. 3.217)", samples,
        _max(lambda q: robot.jacobian(q, frame) - axis_jacobian(robot, q, frame), Q), exact_tol))
    rows.append(CheckRow(
        "Jacobian vs manifold finite differences", samples,
        _max(lambda q: _manifold_fd_error(robot, q, frame), Q), fd_tol))
    rows.append(CheckRow(
        "Jacobian vs user-coordinate differences", samples,
        _max(lambda q: robot.jacobian(q, frame) - user_fd_jacobian(robot, q, frame), Q), fd_tol))
    return rows


def _max(deviation: Callable[[NDArray[np.float64]], NDArray[np.float64]], Q: NDArray[np.float64]) -> float:
    """The largest |entry| of ``deviation(q)`` over the rows of Q (0 for empty ones: a robot without joints)."""
    return float(max((np.abs(d).max(initial=0.0) for d in map(deviation, Q)), default=0.0))


def frame_depth(robot: Robot, frame: str) -> int:
    """Joints (fixed ones included) on the path from the root to ``frame``."""
    model = robot.model
    f, depth = robot.frame_id(frame), 0
    joint_types = (pin.FrameType.JOINT, pin.FrameType.FIXED_JOINT)
    while f > 0:
        depth += model.frames[f].type in joint_types
        f = model.frames[f].parentFrame
    return depth


def axis_jacobian(robot: Robot, q: NDArray[np.float64], frame: str) -> NDArray[np.float64]:
    """Eqs. 3.214 and 3.217 from each supporting joint's world axis and origin at ``q``."""
    model, data = robot.model, robot.data
    fid = robot.frame_id(frame)
    pin.forwardKinematics(model, data, robot.pinocchio_q(q))
    p_end = pin.updateFramePlacement(model, data, fid).translation
    supports = set(model.supports[model.frames[fid].parentJoint])
    J = np.zeros((6, robot.dof))
    for joint in robot.coordinates.joints:
        j = list(model.names).index(joint.name)
        if j not in supports:
            continue
        M = data.oMi[j]
        if joint.kind == "planar":  # translations along the parent's x, y, then a turn about its z
            R_parent = M.rotation @ pin.rpy.rpyToMatrix(0.0, 0.0, -q[joint.idx_user + 2])
            axes = [R_parent[:, 0], R_parent[:, 1], R_parent[:, 2]]
            kinds = ["prismatic", "prismatic", "revolute"]
        elif joint.kind == "free":  # translations along the parent's axes, turns ω = R J_r(r) ṙ
            r = q[joint.idx_user + 3:joint.idx_user + 6]
            R_parent = M.rotation @ pin.exp3(r).T
            turns = M.rotation @ pin.Jexp3(r)
            axes = [R_parent[:, 0], R_parent[:, 1], R_parent[:, 2], turns[:, 0], turns[:, 1], turns[:, 2]]
            kinds = ["prismatic"] * 3 + ["revolute"] * 3
        else:
            # motion subspace in the joint frame: [linear; angular]
            S = np.asarray(data.joints[j].S).reshape(6, -1)[:, 0]
            kind = "prismatic" if joint.kind == "prismatic" else "revolute"
            axes = [M.rotation @ (S[:3] if kind == "prismatic" else S[3:])]
            kinds = [kind]
        columns = geometric_jacobian(np.array(axes), np.tile(M.translation, (len(axes), 1)), kinds, p_end)
        J[:, joint.idx_user:joint.idx_user + len(axes)] = columns
    return J


def _manifold_fd_error(robot: Robot, q: NDArray[np.float64], frame: str) -> NDArray[np.float64]:
    """Pinocchio's LOCAL Jacobian minus ``log6(M(q)⁻¹ M(q ⊕ h e_k)) / h`` (central, via ``pin.integrate``)."""
    model, data = robot.model, robot.data
    fid = robot.frame_id(frame)
    q_pin = robot.pinocchio_q(q)
    J = np.asarray(pin.computeFrameJacobian(model, data, q_pin, fid, pin.LOCAL)).reshape(6, -1)  # (6,) for nv = 1
    pin.forwardKinematics(model, data, q_pin)
    M0 = pin.updateFramePlacement(model, data, fid).copy()
    J_fd = np.empty_like(J)
    for k in range(model.nv):
        e = np.zeros(model.nv)
        e[k] = FD_STEP
        twists = []
        for sign in (1.0, -1.0):
            pin.forwardKinematics(model, data, pin.integrate(model, q_pin, sign * e))
            twists.append(pin.log6(M0.actInv(pin.updateFramePlacement(model, data, fid))).vector)
        J_fd[:, k] = (twists[0] - twists[1]) / (2.0 * FD_STEP)
    return J - J_fd


def user_fd_jacobian(robot: Robot, q: NDArray[np.float64], frame: str) -> NDArray[np.float64]:
    """Central differences of the pose in user coordinates: world linear velocity over ``log3(R₊ R₋ᵀ)``."""
    J = np.empty((6, robot.dof))
    for k in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[k] = FD_STEP
        H_plus, H_minus = robot.fk(q + dq, frame), robot.fk(q - dq, frame)
        J[:3, k] = (H_plus[:3, 3] - H_minus[:3, 3]) / (2.0 * FD_STEP)
        J[3:, k] = pin.log3(H_plus[:3, :3] @ H_minus[:3, :3].T) / (2.0 * FD_STEP)
    return J


def _yourdfpy_fk(robot: Robot) -> tuple[Callable[[ArrayLike, str], NDArray[np.float64]] | None]:
    """(FK by yourdfpy on the same URDF text,), or (None,) where yourdfpy cannot model the robot."""
    try:
        urdf = yourdfpy.URDF.load(
            io.BytesIO(robot.to_urdf().encode("utf-8")), load_meshes=False, build_collision_scene_graph=False
        )
    except Exception:  # yourdfpy raises assorted errors on URDF features it lacks
        return (None,)
    if any(j.type in ("planar", "floating") for j in urdf.robot.joints):
        return (None,)
    index = {name: i for i, name in enumerate(robot.joint_names)}
    actuated = [name for name in urdf.actuated_joint_names if name in index]
    mimic = {j.name: j.mimic for j in urdf.robot.joints if j.mimic is not None and j.name in index}
    root = urdf.base_link

    def fk(q: ArrayLike, frame: str) -> NDArray[np.float64]:
        q = np.array(q, dtype=float)
        for name, m in mimic.items():  # Pinocchio treats mimic joints as free: drive them as yourdfpy does
            q[index[name]] = m.multiplier * q[index[m.joint]] + m.offset
        urdf.update_cfg({name: q[index[name]] for name in actuated})
        return urdf.get_transform(frame, root)

    return (fk,)


def format_rows(rows: list[CheckRow]) -> str:
    """An aligned text table of the comparisons."""
    width = max(len(r.name) for r in rows)
    lines = [f"{'comparison':<{width}}  samples  max deviation  tolerance  result"]
    for r in rows:
        if r.skipped:
            lines.append(f"{r.name:<{width}}  skipped: {r.skipped}")
            continue
        lines.append(
            f"{r.name:<{width}}  {r.samples:7d}  {r.deviation:13.3e}  {r.tolerance:9.1e}  "
            f"{'ok' if r.ok else 'MISMATCH'}"
        )
    return "\n".join(lines)
