"""Forward kinematics of many configurations at once, vectorised with numpy.

A Python loop over Pinocchio pays the call overhead per configuration; here the chain
from the root to one frame is composed joint by joint over all N configurations at once.
Each joint axis ``k`` is written as ``A ẑ`` with a constant rotation ``A``, so every joint
motion becomes a turn about (or a slide along) z: ``Rot(k, θ) = A R_z(θ) Aᵀ``. Storing
``S = R A`` instead of ``R`` folds the constant factors of consecutive joints into one
3×3 matrix ``C`` per joint: ``S_i = S_{i−1} C_i R_z(θ_i)``.

The columns of ``S`` are kept as ``(3, N)`` arrays (``(3, 1)`` while still constant), so
every step is a few elementwise operations that skip the zeros and ones of ``C``; no
batched matrix product and no BLAS threads are involved.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .._layout import CHUNK
from ..spatial.axis_angle import rotvec_to_matrix

if TYPE_CHECKING:
    from .coordinates import Coordinates

_Column = tuple[int, NDArray[np.float64], NDArray[np.float64] | None]
"""A Jacobian column's (user index, world axis (3, n), origin of the turn (3, n) or None for a slide)."""


class _Robot(Protocol):
    """What is read of a :class:`~kinematics.robot.Robot` (a protocol: the robot module imports this one)."""

    @property
    def model(self) -> pin.Model: ...

    @property
    def coordinates(self) -> Coordinates: ...


@dataclass(frozen=True)
class _Step:
    kind: str  # "revolute" | "prismatic" | "planar" | "free"
    idx_user: int
    C: NDArray[np.float64]  # (3, 3) constant factor
    b: NDArray[np.float64]  # (3,) joint origin offset, in the previous step's S axes


def _frame_to_z(k: NDArray[np.float64]) -> NDArray[np.float64]:
    """A rotation ``A`` with ``A ẑ = k`` (unit k); the identity when k is already ẑ."""
    if np.array_equal(k, [0.0, 0.0, 1.0]):
        return np.eye(3)
    helper = np.array([1.0, 0.0, 0.0]) if abs(k[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, k)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(k, x), k])


class ChainFK:
    """Batched poses of one frame: ``ChainFK(robot, frame_id)(Q)`` → ``(N, 4, 4)`` for user ``Q (N, dof)``."""

    def __init__(self, robot: _Robot, frame_id: int) -> None:
        model = robot.model
        data = model.createData()
        pin.computeJointJacobians(model, data, pin.neutral(model))
        joints = {joint.name: joint for joint in robot.coordinates.joints}
        frame = model.frames[frame_id]
        steps, A_prev = [], np.eye(3)
        for j in list(model.supports[frame.parentJoint])[1:]:
            joint = joints[model.names[j]]
            S = np.asarray(data.joints[j].S).reshape(6, -1)
            if joint.kind in ("planar", "free"):
                kind, A = joint.kind, np.eye(3)
            else:
                kind = "prismatic" if joint.kind == "prismatic" else "revolute"
                A = _frame_to_z(S[:3, 0] if kind == "prismatic" else S[3:, 0])
            placement = model.jointPlacements[j]
            steps.append(_Step(kind, joint.idx_user, _snap(A_prev.T @ placement.rotation @ A),
                               _snap(A_prev.T @ placement.translation)))
            A_prev = A
        self._steps = tuple(steps)
        self._R_end = A_prev.T @ frame.placement.rotation
        self._p_end = A_prev.T @ frame.placement.translation

    def __call__(self, Q: NDArray[np.float64], chunk: int = CHUNK) -> NDArray[np.float64]:
        H = np.empty((len(Q), 4, 4))
        for start in range(0, len(Q), chunk):
            self._fill(Q[start:start + chunk], H[start:start + chunk])
        return H

    @property
    def has_jacobians(self) -> bool:
        """Whether :meth:`jacobians` applies: no free-flying joint on the chain."""
        return all(step.kind != "free" for step in self._steps)

    def jacobians(self, Q: NDArray[np.float64], chunk: int = CHUNK) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World-axes geometric Jacobians ``(N, 6, dof)`` of the frame (Pinocchio ``LOCAL_WORLD_ALIGNED``,
        columns ∂/∂ user coordinates), and the frame's rotations ``(N, 3, 3)`` from the same pass (see
        :meth:`poses_and_jacobians`)."""
        H, J = self.poses_and_jacobians(Q, chunk)
        return J, H[:, :3, :3]

    def poses_and_jacobians(self, Q: NDArray[np.float64],
                            chunk: int = CHUNK) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The frame's poses ``(N, 4, 4)`` and world-axes geometric Jacobians ``(N, 6, dof)`` in one pass (see
        :meth:`lanes`)."""
        p, R, J = self.lanes(Q, chunk)
        H = np.empty((len(Q), 4, 4))
        H[:, :3, :3] = R.transpose(2, 0, 1)
        H[:, :3, 3] = p.T
        H[:, 3] = (0.0, 0.0, 0.0, 1.0)
        return H, np.ascontiguousarray(J.transpose(2, 0, 1))

    def lanes(self, Q: NDArray[np.float64],
              chunk: int = CHUNK) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """The frame's positions ``(3, N)``, rotations ``(3, 3, N)`` and world-axes geometric Jacobians
        ``(6, dof, N)``, the configurations on the last axis (the layout of the batched solvers' arithmetic).

        A joint with unit axis a through o moves the frame's origin p at a × (p − o) and turns it at a per unit
        rate (Eq. 3.216); a slide along a moves it at a. Chains with a free-flying joint are not covered (see
        :attr:`has_jacobians`).
        """
        n = len(Q)
        p, R, J = np.empty((3, n)), np.empty((3, 3, n)), np.zeros((6, Q.shape[1], n))
        columns: list[_Column]
        for start in range(0, n, chunk):
            part = slice(start, start + chunk)
            columns = []
            rotation, end = self._end(*self._chain(Q[part], columns))
            for j in range(3):
                R[:, j, part] = rotation[j]
            p[:, part] = end
            for index, a, o in columns:
                if o is None:  # a slide moves the origin along its axis
                    J[:3, index, part] = a
                    continue
                r = end - o
                J[0, index, part] = a[1] * r[2] - a[2] * r[1]
                J[1, index, part] = a[2] * r[0] - a[0] * r[2]
                J[2, index, part] = a[0] * r[1] - a[1] * r[0]
                J[3:, index, part] = a
        return p, R, J

    def _fill(self, Q: NDArray[np.float64], H: NDArray[np.float64]) -> None:
        """Poses of the frame into ``H``."""
        rotation, p = self._end(*self._chain(Q))
        for j in range(3):
            H[:, :3, j] = rotation[j].T
        H[:, :3, 3] = p.T
        H[:, 3, :3] = 0.0
        H[:, 3, 3] = 1.0

    def _end(self, S: list[NDArray[np.float64]], p: NDArray[np.float64]
             ) -> tuple[list[NDArray[np.float64]], NDArray[np.float64]]:
        """The frame's rotation columns and origin, each ``(3, n)``, from the last joint's S and p."""
        return [_combine(S, self._R_end[:, j]) for j in range(3)], p + _combine(S, self._p_end)

    def _chain(self, Q: NDArray[np.float64], columns: list[_Column] | None = None
               ) -> tuple[list[NDArray[np.float64]], NDArray[np.float64]]:
        """The columns of S and the origin p of the last joint's frame, each ``(3, n)`` (``(3, 1)`` while still
        constant, so numpy broadcasting does the rest); with ``columns``, also each coordinate's (index, world
        axis, origin of the turn or None for a slide), for the Jacobians."""
        S = [np.eye(3)[:, j:j + 1] for j in range(3)]
        p = np.zeros((3, 1))
        for step in self._steps:
            p = p + _combine(S, step.b)
            S = [_combine(S, step.C[:, j]) for j in range(3)]
            q = Q[:, step.idx_user]
            if step.kind == "prismatic":
                if columns is not None:
                    columns.append((step.idx_user, S[2], None))
                p = p + S[2] * q
                continue
            if step.kind == "free":  # a translation, then the rotation of the rotation vector
                if columns is not None:
                    raise ValueError("jacobians: a free-flying joint is not covered")
                p = p + S[0] * q + S[1] * Q[:, step.idx_user + 1] + S[2] * Q[:, step.idx_user + 2]
                R = rotvec_to_matrix(Q[:, step.idx_user + 3:step.idx_user + 6])
                S = [S[0] * R[:, 0, j] + S[1] * R[:, 1, j] + S[2] * R[:, 2, j] for j in range(3)]
                continue
            index = step.idx_user
            if step.kind == "planar":  # x, y along the parent's axes, then θ about its z
                if columns is not None:
                    columns += [(index, S[0], None), (index + 1, S[1], None)]
                p = p + S[0] * q + S[1] * Q[:, index + 1]
                index += 2
                q = Q[:, index]
            if columns is not None:
                columns.append((index, S[2], p))
            c, s = np.cos(q), np.sin(q)
            S = [c * S[0] + s * S[1], c * S[1] - s * S[0], S[2]]
        return S, p


def _snap(M: NDArray[np.float64]) -> NDArray[np.float64]:
    """``M`` with entries within SNAP of 0 or ±1 set to them: the rounding of a quarter turn (cos(π/2) = 6e-17)
    would otherwise cost a multiplication per entry in :func:`_combine`."""
    M = M.copy()
    M[np.abs(M) < SNAP] = 0.0
    unit = np.abs(np.abs(M) - 1.0) < SNAP
    M[unit] = np.sign(M[unit])
    return M


SNAP = 1e-15
"""Entries of a joint's constant factors within this of 0 or ±1 are taken as exactly that (a change of the
frame's pose below 1e-15 m or rad per joint)."""


def _combine(columns: list[NDArray[np.float64]], weights: NDArray[np.float64]) -> NDArray[np.float64]:
    """``Σ_k weights[k] · columns[k]``, skipping zero weights and multiplying by ±1 for free."""
    total = None
    for column, w in zip(columns, weights.tolist(), strict=True):
        if w == 0.0:
            continue
        term = column if w == 1.0 else -column if w == -1.0 else w * column
        total = term if total is None else total + term
    return np.zeros((3, 1)) if total is None else total
