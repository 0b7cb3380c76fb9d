"""User joint coordinates ↔ Pinocchio configurations, and sampling within the joint limits.

Users give one number per degree of freedom: radians for revolute and continuous joints,
metres for prismatic ones, ``(x, y, θ)`` in the parent's axes for a planar joint, and
``(x, y, z, rx, ry, rz)`` for a free-flying (URDF ``floating``) joint: the position in the
parent's axes and the rotation vector ``θ k`` of the orientation (§3.3.3).
Pinocchio stores continuous joints as ``(cos q, sin q)`` (nq = 2, nv = 1) and planar
joints as ``(x, y, cos θ, sin θ)`` with a velocity ``(vx, vy, ω)`` in the joint's own axes,
free flyers as ``(x, y, z, qx, qy, qz, qw)`` with a velocity ``(v, ω)`` in the joint's own axes.
``Coordinates`` converts both ways, vectorised over a leading batch dimension, and turns
Pinocchio Jacobian columns into derivatives with respect to the user's coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError, URDFError
from ..spatial.quaternions import quat_to_axis_angle
from ..validation import check_array

NO_LIMIT_READ = 1e300
"""Pinocchio limits at or beyond this magnitude mean "no limit" (URDF writers put the largest double,
:data:`kinematics.urdf.write.NO_LIMIT`; Pinocchio's own default is as large)."""
SAMPLE_SPAN = {"S": np.pi, "R": 1.0}
"""Half-width of the range an unbounded coordinate is sampled from: angles in [−π, π], lengths in [−1, 1] m."""


@dataclass(frozen=True)
class JointCoordinates:
    """How one Pinocchio joint appears to users."""

    name: str
    kind: str  # "revolute" | "prismatic" | "continuous" | "planar" | "free"
    idx_q: int
    idx_v: int
    idx_user: int

    @property
    def size(self) -> int:
        return {"planar": 3, "free": 6}.get(self.kind, 1)

    @property
    def coordinate_names(self) -> list[str]:
        if self.kind == "planar":
            return [f"{self.name}_x", f"{self.name}_y", f"{self.name}_theta"]
        if self.kind == "free":
            return [f"{self.name}_{c}" for c in ("x", "y", "z", "rx", "ry", "rz")]
        return [self.name]

    @property
    def spaces(self) -> list[str]:
        """The factor of the configuration space for each coordinate (§3.6.1): ℝ, 𝕊, or one third of SO(3)."""
        return {"planar": ["R", "R", "S"], "prismatic": ["R"], "free": ["R"] * 3 + ["SO3"] * 3}.get(self.kind, ["S"])


_KINDS = {
    "JointModelRX": "revolute",
    "JointModelRY": "revolute",
    "JointModelRZ": "revolute",
    "JointModelRevoluteUnaligned": "revolute",
    "JointModelPX": "prismatic",
    "JointModelPY": "prismatic",
    "JointModelPZ": "prismatic",
    "JointModelPrismaticUnaligned": "prismatic",
    "JointModelRUBX": "continuous",
    "JointModelRUBY": "continuous",
    "JointModelRUBZ": "continuous",
    "JointModelRevoluteUnboundedUnaligned": "continuous",
    "JointModelPlanar": "planar",
    "JointModelFreeFlyer": "free",
}


class Coordinates:
    """The map between user coordinates ``q`` (``dof``) and Pinocchio's ``(nq,)`` / ``(nv,)`` vectors."""

    def __init__(self, model: pin.Model) -> None:
        joints: list[JointCoordinates] = []
        user = 0
        for j in range(1, model.njoints):
            shortname = model.joints[j].shortname()
            kind = _KINDS.get(shortname)
            if kind is None:
                raise URDFError(
                    f"joint {model.names[j]!r} is a Pinocchio {shortname}, which has no one-number-per-"
                    "degree-of-freedom coordinates here; supported: revolute, continuous, prismatic, planar, floating, "
                    "fixed"
                )
            joint = JointCoordinates(model.names[j], kind, model.joints[j].idx_q, model.joints[j].idx_v, user)
            joints.append(joint)
            user += joint.size
        self.joints = tuple(joints)
        self.dof = user
        self.nq, self.nv = model.nq, model.nv
        self.names = [n for joint in joints for n in joint.coordinate_names]
        self.lower, self.upper = self._limits(model)
        spaces = np.array([s for joint in joints for s in joint.spaces])
        span = np.array([SAMPLE_SPAN.get(s, 0.0) for s in spaces])
        self._sample_lower = np.where(np.isfinite(self.lower), self.lower, -span)
        self._sample_span = np.where(np.isfinite(self.upper), self.upper, span) - self._sample_lower
        self._free = [joint.idx_user + 3 for joint in joints if joint.kind == "free"]

    def _limits(self, model: pin.Model) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        lower, upper = np.full(self.dof, -np.inf), np.full(self.dof, np.inf)
        for joint in self.joints:
            if joint.kind in ("revolute", "prismatic"):
                lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
                lower[joint.idx_user] = lo if abs(lo) < NO_LIMIT_READ else -np.inf
                upper[joint.idx_user] = hi if abs(hi) < NO_LIMIT_READ else np.inf
            elif joint.kind in ("planar", "free"):
                for k in range(2 if joint.kind == "planar" else 3):
                    lo, hi = model.lowerPositionLimit[joint.idx_q + k], model.upperPositionLimit[joint.idx_q + k]
                    lower[joint.idx_user + k] = lo if abs(lo) < NO_LIMIT_READ else -np.inf
                    upper[joint.idx_user + k] = hi if abs(hi) < NO_LIMIT_READ else np.inf
        return lower + 0.0, upper + 0.0  # -0.0 + 0.0 is +0.0: upper="-0" must not read as below lower="0"

    def check(self, q: ArrayLike, name: str = "q") -> NDArray[np.float64]:
        """Validate user coordinates: ``(dof,)`` or ``(N, dof)``, finite."""
        try:
            return check_array(q, name, (self.dof,))
        except KinematicsError as error:
            raise KinematicsError(f"{error}{self.nq_hint(q)}") from None

    def nq_hint(self, q: ArrayLike) -> str:
        """What to add to a refusal of ``q`` when it holds Pinocchio's nq values instead of the dof coordinates."""
        try:
            n = np.shape(q)[-1]
        except (ValueError, IndexError):  # ragged or a scalar
            return ""
        if n != self.nq or self.nq == self.dof:
            return ""
        return (f" ({self.nq} is Pinocchio's nq; robot.coordinates.from_pinocchio(q) gives the {self.dof} "
                "coordinates, one per degree of freedom)")

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        """``n`` configurations ``(n, dof)`` uniform within the limits (unbounded coordinates within
        :data:`SAMPLE_SPAN`), a free-flying base's orientation uniform over SO(3)."""
        Q = self._sample_lower + self._sample_span * rng.random((n, self.dof))
        for start in self._free:  # a normal 4-vector, normalised, is a uniform unit quaternion
            v = rng.normal(size=(n, 4))
            axis, angle = quat_to_axis_angle(v / np.linalg.norm(v, axis=1, keepdims=True))
            Q[:, start:start + 3] = axis * angle[:, None]
        return Q

    def to_pinocchio(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """User coordinates ``(..., dof)`` → Pinocchio configuration ``(..., nq)``."""
        out = np.empty((*q.shape[:-1], self.nq))
        for joint in self.joints:
            u, i = joint.idx_user, joint.idx_q
            if joint.kind in ("revolute", "prismatic"):
                out[..., i] = q[..., u]
            elif joint.kind == "continuous":
                out[..., i], out[..., i + 1] = np.cos(q[..., u]), np.sin(q[..., u])
            elif joint.kind == "planar":  # x, y, cos θ, sin θ
                out[..., i], out[..., i + 1] = q[..., u], q[..., u + 1]
                out[..., i + 2], out[..., i + 3] = np.cos(q[..., u + 2]), np.sin(q[..., u + 2])
            else:  # free: x, y, z, then the quaternion (qx, qy, qz, qw) of the rotation vector
                out[..., i:i + 3] = q[..., u:u + 3]
                r = q[..., u + 3:u + 6]
                theta = np.sqrt(np.einsum("...i,...i->...", r, r))
                out[..., i + 3:i + 6] = 0.5 * np.sinc(theta / (2.0 * np.pi))[..., None] * r  # sin(θ/2)/θ · r
                out[..., i + 6] = np.cos(0.5 * theta)
        return out

    def from_pinocchio(self, q_pin: ArrayLike) -> NDArray[np.float64]:
        """Pinocchio configuration ``(..., nq)`` → user coordinates ``(..., dof)``; angles in (−π, π]."""
        q_pin = np.asarray(q_pin, dtype=float)
        out = np.empty((*q_pin.shape[:-1], self.dof))
        for joint in self.joints:
            u, i = joint.idx_user, joint.idx_q
            if joint.kind in ("revolute", "prismatic"):
                out[..., u] = q_pin[..., i]
            elif joint.kind == "continuous":
                out[..., u] = np.arctan2(q_pin[..., i + 1], q_pin[..., i])
            elif joint.kind == "planar":
                out[..., u], out[..., u + 1] = q_pin[..., i], q_pin[..., i + 1]
                out[..., u + 2] = np.arctan2(q_pin[..., i + 3], q_pin[..., i + 2])
            else:
                out[..., u:u + 3] = q_pin[..., i:i + 3]
                v, w = q_pin[..., i + 3:i + 6], q_pin[..., i + 6]
                v = np.where((w < 0.0)[..., None], -v, v)  # q and −q: take the angle in [0, π]
                s = np.sqrt(np.einsum("...i,...i->...", v, v))
                angle = 2.0 * np.arctan2(s, np.abs(w))
                out[..., u + 3:u + 6] = v * np.where(s > 0.0, angle / np.where(s > 0.0, s, 1.0), 2.0)[..., None]
        return out

    def jacobian_to_user(self, J: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Columns of a Pinocchio Jacobian ``(6, nv)`` → derivatives w.r.t. user coordinates ``(6, dof)``.

        Planar and free joints differ: Pinocchio's velocity is in the joint's own axes, so
        ∂/∂(x, y[, z]) in parent axes are ``Rᵀ``-combinations of its linear columns, and
        ∂/∂(rx, ry, rz) of a free joint go through the right Jacobian of the exponential map
        (``ω_local = J_r(r) ṙ``, ``pin.Jexp3``).
        """
        out = np.empty((*J.shape[:-1], self.dof))
        for joint in self.joints:
            u, v = joint.idx_user, joint.idx_v
            if joint.kind == "planar":
                theta = q[u + 2]
                c, s = np.cos(theta), np.sin(theta)
                out[..., u] = c * J[..., v] - s * J[..., v + 1]
                out[..., u + 1] = s * J[..., v] + c * J[..., v + 1]
                out[..., u + 2] = J[..., v + 2]
            elif joint.kind == "free":
                r = np.asarray(q[u + 3:u + 6], dtype=float)
                out[..., u:u + 3] = J[..., v:v + 3] @ pin.exp3(r).T
                out[..., u + 3:u + 6] = J[..., v + 3:v + 6] @ pin.Jexp3(r)
            else:
                out[..., u] = J[..., v]
        return out

    # -- velocities and Jacobian rates (for kinematics.jacobians) --------------------------------
    def velocity_to_pinocchio(self, q: NDArray[np.float64], qdot: NDArray[np.float64]) -> NDArray[np.float64]:
        """User rates ``q̇`` (dof,) at ``q`` → Pinocchio's velocity ``v`` (nv,), the inverse of the column
        map of :meth:`jacobian_to_user` (``J_user q̇ = J v``): a planar joint's ``(ẋ, ẏ)`` in parent axes
        become ``Rᵀ(θ) (ẋ, ẏ)``; a free joint's ``ṗ`` becomes ``Rᵀ ṗ`` and ``ṙ`` becomes ``J_r(r) ṙ``."""
        v = np.empty(self.nv)
        for joint in self.joints:
            u, i = joint.idx_user, joint.idx_v
            if joint.kind == "planar":
                c, s = np.cos(q[u + 2]), np.sin(q[u + 2])
                v[i], v[i + 1] = c * qdot[u] + s * qdot[u + 1], -s * qdot[u] + c * qdot[u + 1]
                v[i + 2] = qdot[u + 2]
            elif joint.kind == "free":
                r = np.asarray(q[u + 3:u + 6], dtype=float)
                v[i:i + 3] = pin.exp3(r).T @ qdot[u:u + 3]
                v[i + 3:i + 6] = pin.Jexp3(r) @ qdot[u + 3:u + 6]
            else:
                v[i] = qdot[u]
        return v

    def jacobian_rate_to_user(self, J: NDArray[np.float64], dJ: NDArray[np.float64], q: NDArray[np.float64],
                              qdot: NDArray[np.float64]) -> NDArray[np.float64]:
        """``d/dt`` of :meth:`jacobian_to_user` ``(6, dof)``: ``J̇_user = J̇ T + J Ṫ`` along ``q̇``, where
        ``J_user = J T(q)``; ``J`` and ``dJ`` ``(6, nv)`` are Pinocchio's Jacobian and its time variation
        at the velocity :meth:`velocity_to_pinocchio` ``(q, q̇)``."""
        out = self.jacobian_to_user(dJ, q)
        for joint in self.joints:
            u, v = joint.idx_user, joint.idx_v
            if joint.kind == "planar":  # d/dt of the planar columns of jacobian_to_user: θ̇ × their θ-derivative
                c, s, rate = np.cos(q[u + 2]), np.sin(q[u + 2]), qdot[u + 2]
                out[:, u] += rate * (-s * J[:, v] - c * J[:, v + 1])
                out[:, u + 1] += rate * (c * J[:, v] - s * J[:, v + 1])
            elif joint.kind == "free":
                r, r_dot = np.asarray(q[u + 3:u + 6], dtype=float), qdot[u + 3:u + 6]
                w = pin.Jexp3(r) @ r_dot  # body angular velocity: d/dt exp3(r)ᵀ = −[w]× exp3(r)ᵀ
                out[:, u:u + 3] -= J[:, v:v + 3] @ (pin.skew(w) @ pin.exp3(r).T)
                out[:, u + 3:u + 6] += J[:, v + 3:v + 6] @ right_jacobian_rate(r, r_dot)
        return out


_RATE_SERIES_BELOW = 0.1
"""Below this angle [rad] the coefficient derivatives of :func:`right_jacobian_rate` come from their series."""
_DB_SERIES = (-1 / 12, 1 / 180, -1 / 6720, 1 / 453600, -1 / 47900160)
_DC_SERIES = (-1 / 60, 1 / 1260, -1 / 60480, 1 / 4989600, -1 / 622702080)


def right_jacobian_rate(r: NDArray[np.float64], r_dot: NDArray[np.float64]) -> NDArray[np.float64]:
    """``d/dt J_r(r)`` (3, 3) along ``ṙ`` for the right Jacobian ``J_r = I − B [r]× + C [r]×²`` of the
    exponential map (``pin.Jexp3``), ``B = (1 − cos θ)/θ²``, ``C = (θ − sin θ)/θ³``, ``θ = |r|``."""
    theta = float(np.linalg.norm(r))
    if theta < _RATE_SERIES_BELOW:
        t2 = theta * theta
        B = 0.5 - t2 / 24 + t2 * t2 / 720 - t2**3 / 40320 + t2**4 / 3628800
        C = 1 / 6 - t2 / 120 + t2 * t2 / 5040 - t2**3 / 362880 + t2**4 / 39916800
        dB = sum(c * t2**k for k, c in enumerate(_DB_SERIES))  # (dB/dθ)/θ
        dC = sum(c * t2**k for k, c in enumerate(_DC_SERIES))  # (dC/dθ)/θ
    else:
        c, s = np.cos(theta), np.sin(theta)
        B, C = (1 - c) / theta**2, (theta - s) / theta**3
        dB = (theta * s - 2 * (1 - c)) / theta**4
        dC = (theta * (1 - c) - 3 * (theta - s)) / theta**5
    rate = float(r @ r_dot)  # θ θ̇
    S, S_dot = pin.skew(r), pin.skew(r_dot)
    return -dB * rate * S - B * S_dot + dC * rate * (S @ S) + C * (S_dot @ S + S @ S_dot)
