"""Seed table for numerical IK: random configurations, and the one whose pose is nearest a target.

Two symmetries of serial arms let one entry stand for many configurations.

* Base azimuth. When the first joint on the way to the frame is revolute (or continuous), its
  axis a through c is fixed in the world, and turning the joint by δ turns every pose of the
  frame by δ about that axis. Poses are stored turned back to azimuth 0 about a; a seed is an
  entry with its first joint turned to the target's azimuth.
* Tool roll. When the frame's origin lies on the axis b of its parent joint (the last joint),
  turning that joint by δ turns the frame about its own b and leaves its position alone. Poses
  are then compared by position and by the direction d = R b only, and a seed's last joint is
  turned by the angle δ about d that carries the seed's R e onto the target's, for a unit e ⊥ b:
  δ = atan2(d·(c_seed × c_target), c_seed·c_target) with c = R e.

Distance: ‖Δp‖² + L²‖Δd‖² with roll, ‖Δp‖² + L²‖ΔR‖²_F without (L = ``length`` [m]); position
only when the target has no orientation. When the orientation counts, each entry adds −w·ln m, with
m its manipulability √det(J Jᵀ) (Yoshikawa's measure, zero at the singular configurations of §3.9.3;
√det(JᵀJ) for fewer than six joints) and w = ``conditioning`` [m²]: between entries about as near,
the better-conditioned one starts Newton's method where it converges fastest (on the UR5, 18 % fewer
iterations on average and far fewer long solves; for a position alone the six-row measure does not
help, so it is left out). Both symmetries keep m: they turn the whole arm, or the frame about its own
axis. The entries are sorted by their first position coordinate (the distance from the base axis,
once turned to azimuth 0); a search scans the ``window`` entries nearest the target's in that
coordinate with one matrix product, so the table can be large at a fixed cost. Target arithmetic is
on Python floats: for a dozen numbers it is cheaper than numpy.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from math import atan2, cos, inf, sin

import numpy as np
import pinocchio as pin
from numpy.lib.stride_tricks import as_strided
from numpy.typing import NDArray

from .protocols import IKRobot

RANK_BINS = 4096
"""Resolution of the lookup from a target's first feature to its rank among the sorted entries."""
NEAREST_BLOCK = 32
NEAREST_SPREAD = 1
""":meth:`SeedTable.nearest` scores up to NEAREST_BLOCK targets together in one matrix product, if their windows
start within NEAREST_SPREAD windows of each other (OpenBLAS hands larger products to a second thread, which then
spins on the other core for the rest of the solve: twice the CPU time for no gain in wall time)."""

_BaseAxis = tuple[NDArray[np.float64], NDArray[np.float64], int]
"""(basis [u, v, a] (3, 3), point c (3,), user index) of a base joint: see :func:`_base_axis`."""
_ToolAxis = tuple[NDArray[np.float64], int]
"""(axis b in the frame's own axes (3,), user index) of a tool-roll joint: see :func:`_tool_axis`."""


class SeedTable:
    """Configurations in user coordinates and the normalised poses of one frame, searchable by target.

    Parameters
    ----------
    robot : Robot
        The robot.
    fid : int
        Pinocchio frame index of the frame.
    Q : ndarray, shape (K, dof)
        The configurations [rad or m].
    length : float
        L [m], the weight of orientation against position in the distance.
    window : int
        Entries scanned per search.
    conditioning : float
        The weight w [m²] of the entries' −w·ln(manipulability) term in the distance.
    """

    def __init__(self, robot: IKRobot, fid: int, Q: NDArray[np.float64], length: float, window: int,
                 conditioning: float) -> None:
        self.length, self.window = length, window
        H = robot.fk_batch(Q, robot.model.frames[fid].name)
        self.base = _base_axis(robot, fid)
        self.roll = _tool_axis(robot, fid, self.base)
        # the vectors that describe a pose: its position, then d = R b and c = R e, or R's columns
        if self.roll is not None:
            b, e = self.roll[0], _normal(self.roll[0])
            self._b, self._e = b.tolist(), e.tolist()
            vectors = np.stack([H[:, :3, 3], H[:, :3, :3] @ b, H[:, :3, :3] @ e], axis=1)
        else:
            vectors = np.concatenate([H[:, None, :3, 3], H[:, :3, :3].transpose(0, 2, 1)], axis=1)
        azimuth = np.zeros(len(Q))
        if self.base is not None:
            B, c, _ = self.base
            vectors[:, 0] -= c
            vectors = vectors @ B  # in the axis basis [u, v, a]
            azimuth = np.arctan2(vectors[:, 0, 1], vectors[:, 0, 0])
            cs, sn = np.cos(azimuth)[:, None], np.sin(azimuth)[:, None]
            x, y = vectors[:, :, 0].copy(), vectors[:, :, 1].copy()
            vectors[:, :, 0], vectors[:, :, 1] = cs * x + sn * y, cs * y - sn * x
            self._Bt, self._c = B.T.tolist(), c.tolist()
            self._world_z = bool(np.allclose(B, np.eye(3), atol=1e-12) and np.allclose(c, 0.0, atol=1e-12))
        compared = vectors[:, 1:2] if self.roll is not None else vectors[:, 1:4]  # d, or R's columns
        # turned to azimuth 0, a position is (ρ, 0, z): its y is left out
        self._position = [0, 2] if self.base is not None else [0, 1, 2]
        features = np.concatenate([vectors[:, 0, self._position], length * compared.reshape(len(Q), -1)], axis=1)
        order = np.argsort(features[:, 0], kind="stable")  # sorted by the first position coordinate
        self.Q, self.features = Q[order], features[order]
        self._penalty = -conditioning * _log_manipulability(robot, fid, self.Q)
        # per entry, in one row (one memory read): q, its azimuth, then d and c when there is a roll axis
        parts = [self.Q, azimuth[order, None]] + (
            [vectors[order, 1:3].reshape(len(Q), 6)] if self.roll is not None else []
        )
        self._rows = np.ascontiguousarray(np.concatenate(parts, axis=1))
        self._dof = Q.shape[1]
        keys = self.features[:, 0]  # sorted; a coarse table of ranks finds a key's place in O(1)
        self._key0, self._key_scale = float(keys[0]), (RANK_BINS - 1) / max(float(keys[-1] - keys[0]), 1e-12)
        ranks = np.searchsorted(keys, keys[0] + np.arange(RANK_BINS) / self._key_scale)
        self._starts = np.clip(ranks - window // 2, 0, max(len(Q) - window, 0)).tolist()  # of the window centred there
        self._ranks = ranks
        self._scorers: dict[tuple[bool, bool], NDArray[np.float32]] = {}
        self._pose_scorer = self._scorer(True, True)
        self._width = self.features.shape[1] + 1  # of a target's features (and the constant 1)
        self._local = threading.local()  # .features: each thread's own buffer for a target's features, reused

    def _scorer(self, position: bool, rotation: bool) -> NDArray[np.float32]:
        """S with S[k] @ [f, 1] = ‖f_k − f‖²_W − ‖f‖²_W for every entry k (for a target's features f), in
        single precision (it only ranks the entries): 384 kB for 16000 entries and 6 features, so a search
        reads its ``window`` contiguous rows from cache."""
        key = (position, rotation)
        if key not in self._scorers:
            w = np.zeros(self.features.shape[1])
            n = len(self._position)
            w[:n], w[n:] = float(position), float(rotation)
            F = self.features
            S = np.column_stack([-2.0 * (F * w), np.square(F) @ w + (self._penalty if rotation else 0.0)])
            self._scorers[key] = np.ascontiguousarray(S, dtype=np.float32)
        return self._scorers[key]

    def seeds(
        self, target: NDArray[np.float64], position: bool = True, rotation: bool = True
    ) -> Iterator[NDArray[np.float64]]:
        """User configurations of the entries nearest a target, nearest first.

        Parameters
        ----------
        target : ndarray, shape (4, 4) or (3,)
            A pose in the world, or a position [m].
        position : bool, default True
            Whether the target's position counts in the distance.
        rotation : bool, default True
            Whether the target's orientation counts (ignored for a position).

        Yields
        ------
        ndarray, shape (dof,)
            The next nearest entry [rad or m], turned by the base and tool symmetries onto the target (a new
            array each time).
        """
        if target.shape == (4, 4):
            (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz), _ = target.tolist()
        else:
            (px, py, pz), rotation = target.tolist(), False
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
        if self.roll is not None:  # p, d = R b, c = R e
            (b0, b1, b2), (e0, e1, e2) = self._b, self._e
            vectors = [[px, py, pz],
                       [r00 * b0 + r01 * b1 + r02 * b2, r10 * b0 + r11 * b1 + r12 * b2, r20 * b0 + r21 * b1 + r22 * b2],
                       [r00 * e0 + r01 * e1 + r02 * e2, r10 * e0 + r11 * e1 + r12 * e2, r20 * e0 + r21 * e1 + r22 * e2]]
        else:  # p and R's columns
            vectors = [[px, py, pz], [r00, r10, r20], [r01, r11, r21], [r02, r12, r22]]
        azimuth = 0.0
        if self.base is not None:
            vectors, azimuth = self._normalise(vectors)
        length = self.length
        p = vectors[0]
        f = [p[0], p[2]] if self.base is not None else list(p)
        if self.roll is not None:
            d0, d1, d2 = vectors[1]
            f += [length * d0, length * d1, length * d2, 1.0]
        else:
            f += [length * x for v in vectors[1:] for x in v] + [1.0]
        scorer = self._pose_scorer if position and rotation else self._scorer(position, rotation)
        start, stop = 0, len(self.Q)
        if position:  # the window of entries centred on the target's first feature
            start = self._starts[min(max(int((f[0] - self._key0) * self._key_scale), 0), RANK_BINS - 1)]
            stop = start + self.window
        try:
            features = self._local.features
        except AttributeError:  # the thread's first search: the table is shared, the buffer is not
            features = self._local.features = np.empty(self._width, dtype=np.float32)
        features[:] = f
        distances = np.dot(scorer[start:stop], features)
        base = self.base[2] if self.base is not None else None
        roll = self.roll[1] if self.roll is not None and rotation else None
        dof = self._dof
        while True:
            k = int(distances.argmin())
            row = self._rows[start + k].tolist()
            q = row[:dof]
            if base is not None:
                q[base] += azimuth - row[dof]
            if roll is not None:
                d0, d1, d2, c0, c1, c2 = row[dof + 1:]
                t0, t1, t2 = vectors[2]
                cross = d0 * (c1 * t2 - c2 * t1) + d1 * (c2 * t0 - c0 * t2) + d2 * (c0 * t1 - c1 * t0)
                q[roll] += atan2(cross, c0 * t0 + c1 * t1 + c2 * t2)
            yield np.array(q)
            distances[k] = inf  # the next seed is the next nearest

    def nearest(self, targets: NDArray[np.float64], position: bool = True, rotation: bool = True,
                window: int | None = None, count: int = 1) -> NDArray[np.float64]:
        """The first ``count`` seeds that :meth:`seeds` gives, for N targets at once.

        The same features, symmetries and distance, vectorised over the targets.

        Parameters
        ----------
        targets : ndarray, shape (N, 4, 4) or (N, 3)
            Poses in the world, or positions [m].
        position : bool, default True
            Whether the targets' positions count.
        rotation : bool, default True
            Whether their orientations count (ignored for positions).
        window : int, optional
            Entries each target scans, nearest it in the first feature; None is the table's.
        count : int, default 1
            Seeds per target.

        Returns
        -------
        ndarray, shape (count, N, dof)
            User configurations [rad or m], nearest first.
        """
        n, dof = len(targets), self._dof
        if targets.ndim == 3:
            p, R = targets[:, :3, 3], targets[:, :3, :3]
        else:
            p, R, rotation = targets, np.broadcast_to(np.eye(3), (n, 3, 3)), False
        if self.roll is not None:
            V = np.stack([p, R @ np.asarray(self._b), R @ np.asarray(self._e)], axis=1)
        else:
            V = np.concatenate([p[:, None], R.transpose(0, 2, 1)], axis=1)
        azimuth = np.zeros(n)
        if self.base is not None:
            B, c, _ = self.base
            V = V.copy()
            V[:, 0] -= c
            V = V @ B
            azimuth = np.arctan2(V[:, 0, 1], V[:, 0, 0])
            cs, sn = np.cos(azimuth)[:, None], np.sin(azimuth)[:, None]
            x, y = V[:, :, 0].copy(), V[:, :, 1].copy()
            V[:, :, 0], V[:, :, 1] = cs * x + sn * y, cs * y - sn * x
        compared = V[:, 1:2] if self.roll is not None else V[:, 1:4]
        f = np.concatenate([V[:, 0, self._position], self.length * compared.reshape(n, -1), np.ones((n, 1))], axis=1)
        scorer = self._pose_scorer if position and rotation else self._scorer(position, rotation)
        window = min(self.window if window is None else window, len(self.Q))
        if position:
            bins = np.clip(((f[:, 0] - self._key0) * self._key_scale).astype(np.intp), 0, RANK_BINS - 1)
            starts = np.clip(self._ranks[bins] - window // 2, 0, len(self.Q) - window)  # centred on the target
        else:
            starts, window = np.zeros(n, dtype=np.intp), len(self.Q)
        count = min(count, window)
        best = np.empty((count, n), dtype=np.intp)
        f32 = f.astype(np.float32)
        # targets sorted by window; a block of them whose windows overlap is scored against the union of their
        # windows in one matrix product, then each target's own window is cut out of its row
        order = np.argsort(starts, kind="stable")
        sorted_starts = starts[order]
        lo = 0
        while lo < n:
            hi = min(int(np.searchsorted(sorted_starts, sorted_starts[lo] + NEAREST_SPREAD * window, "right")),
                     lo + NEAREST_BLOCK)
            members, first = order[lo:hi], int(sorted_starts[lo])
            offset = sorted_starts[lo:hi] - first
            union = f32[members] @ scorer[first:int(sorted_starts[hi - 1]) + window].T
            lanes = np.arange(hi - lo)
            rows, step = union.strides
            windows = as_strided(union, (hi - lo, union.shape[1] - window + 1, window), (rows, step, step))
            distances = windows[lanes, offset]  # (targets, window), a copy
            for rank in range(count):  # the nearest, then the next nearest, ...
                k = distances.argmin(axis=1)
                best[rank, members] = sorted_starts[lo:hi] + k
                distances[lanes, k] = inf
            lo = hi
        rows = self._rows[best]  # (count, n, row)
        Q = rows[..., :dof].copy()
        if self.base is not None:
            Q[..., self.base[2]] += azimuth - rows[..., dof]
        if self.roll is not None and rotation:
            d, cc, t = rows[..., dof + 1:dof + 4], rows[..., dof + 4:dof + 7], V[:, 2]
            cross = np.einsum("kni,kni->kn", d, np.cross(cc, t))
            Q[..., self.roll[1]] += np.arctan2(cross, np.einsum("kni,ni->kn", cc, t))
        return Q

    def _normalise(self, vectors: list[list[float]]) -> tuple[list[list[float]], float]:
        """Vectors of a target (its position first) in the base axis basis, turned back to azimuth 0; the azimuth."""
        if not self._world_z:
            Bt, c = self._Bt, self._c
            p = vectors[0]
            vectors = [[p[0] - c[0], p[1] - c[1], p[2] - c[2]], *vectors[1:]]
            vectors = [[b[0] * v[0] + b[1] * v[1] + b[2] * v[2] for b in Bt] for v in vectors]
        azimuth = atan2(vectors[0][1], vectors[0][0])
        cs, sn = cos(azimuth), sin(azimuth)
        return [[cs * x + sn * y, cs * y - sn * x, z] for x, y, z in vectors], azimuth


def _log_manipulability(robot: IKRobot, fid: int, Q: NDArray[np.float64]) -> NDArray[np.float64]:
    """ln m (K,) at the user configurations ``Q`` (K, dof), m = √det(J Jᵀ) of the frame's Jacobian
    (√det(JᵀJ) with fewer than six joints); at a singularity, a floor of ln 1e-12."""
    J = robot.jacobian_batch(Q, robot.model.frames[fid].name)
    if J.shape[2] == 6:  # square: m = |det J|
        sign, log_m = np.linalg.slogdet(J)
    else:
        Jt = J.transpose(0, 2, 1)
        sign, log_m = np.linalg.slogdet(J @ Jt if J.shape[2] > 6 else Jt @ J)
        log_m *= 0.5
    return np.maximum(np.where(sign != 0, log_m, -np.inf), np.log(1e-12))


def _normal(b: NDArray[np.float64]) -> NDArray[np.float64]:
    """A unit vector normal to the unit vector b."""
    e = np.cross(b, np.eye(3)[int(np.argmin(np.abs(b)))])
    return e / np.linalg.norm(e)


def _chain_ends(robot: IKRobot, fid: int) -> tuple[int, int]:
    """Pinocchio indices of the first and the last joint on the way from the root to frame ``fid`` (0, 0 if none)."""
    model = robot.model
    last = first = model.frames[fid].parentJoint
    while first != 0 and model.parents[first] != 0:
        first = model.parents[first]
    return first, last


def _base_axis(robot: IKRobot, fid: int) -> _BaseAxis | None:
    """(basis [u, v, a] (3, 3), point c (3,), user index) of the first joint on the way to frame ``fid``
    if it is revolute or continuous (its axis a through c is fixed in the world), else None."""
    first, _ = _chain_ends(robot, fid)
    if first == 0:
        return None
    joint = robot.coordinates.joints[first - 1]
    if joint.kind not in ("revolute", "continuous"):
        return None
    model = robot.model
    data = model.createData()
    pin.computeJointJacobians(model, data, pin.neutral(model))
    a = pin.getJointJacobian(model, data, first, pin.LOCAL_WORLD_ALIGNED).reshape(6, -1)[3:, joint.idx_v]
    a = a / np.linalg.norm(a)
    x = np.eye(3)[0] if abs(a[0]) < 0.9 else np.eye(3)[1]
    u = x - x.dot(a) * a  # world x (or y) in the plane normal to a: u = x, v = y when a = z
    u /= np.linalg.norm(u)
    c = data.oMi[first].translation
    c = c - c.dot(a) * a  # the point of the axis nearest the world origin
    return np.column_stack([u, np.cross(a, u), a]), c, joint.idx_user


def _tool_axis(robot: IKRobot, fid: int, base: _BaseAxis | None) -> _ToolAxis | None:
    """(axis b in the frame's own axes (3,), user index) of the frame's parent joint if it is revolute
    or continuous, is not the base joint, and its axis passes through the frame's origin; else None."""
    first, last = _chain_ends(robot, fid)
    joint = robot.coordinates.joints[last - 1] if last else None
    if joint is None or joint.kind not in ("revolute", "continuous") or (base is not None and last == first):
        return None
    model = robot.model
    data = model.createData()
    pin.computeJointJacobians(model, data, pin.neutral(model))
    pin.updateFramePlacements(model, data)
    column = pin.getFrameJacobian(model, data, fid, pin.LOCAL).reshape(6, -1)[:, joint.idx_v]  # (6,) if nv = 1
    if np.linalg.norm(column[:3]) > 1e-9:  # the origin moves: the axis misses it
        return None
    return column[3:] / np.linalg.norm(column[3:]), joint.idx_user
