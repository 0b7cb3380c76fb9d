"""User joint coordinates ↔ Pinocchio configurations, and the configuration space (§3.6).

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

from .errors import URDFError
from .validation import check_array

UNBOUNDED = 1e300
"""Pinocchio limits at or beyond this magnitude mean "no limit"."""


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

    def __init__(self, model):
        joints, user = [], 0
        for j in range(1, model.njoints):
            shortname = model.joints[j].shortname()
            kind = _KINDS.get(shortname)
            if kind is None:
                raise URDFError(
                    f"joint {model.names[j]!r} is a Pinocchio {shortname}, which has no one-number-per-"
                    f"degree-of-freedom coordinates here; supported: revolute, continuous, prismatic, planar, floating, fixed"
                )
            joint = JointCoordinates(model.names[j], kind, model.joints[j].idx_q, model.joints[j].idx_v, user)
            joints.append(joint)
            user += joint.size
        self.joints = tuple(joints)
        self.dof = user
        self.nq, self.nv = model.nq, model.nv
        self.names = [n for joint in joints for n in joint.coordinate_names]
        self.lower, self.upper = self._limits(model)

    def _limits(self, model) -> tuple[np.ndarray, np.ndarray]:
        lower, upper = np.full(self.dof, -np.inf), np.full(self.dof, np.inf)
        for joint in self.joints:
            if joint.kind in ("revolute", "prismatic"):
                lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
                lower[joint.idx_user] = lo if abs(lo) < UNBOUNDED else -np.inf
                upper[joint.idx_user] = hi if abs(hi) < UNBOUNDED else np.inf
            elif joint.kind in ("planar", "free"):
                for k in range(2 if joint.kind == "planar" else 3):
                    lo, hi = model.lowerPositionLimit[joint.idx_q + k], model.upperPositionLimit[joint.idx_q + k]
                    lower[joint.idx_user + k] = lo if abs(lo) < UNBOUNDED else -np.inf
                    upper[joint.idx_user + k] = hi if abs(hi) < UNBOUNDED else np.inf
        return lower, upper

    def check(self, q, name: str = "q") -> np.ndarray:
        """Validate user coordinates: ``(dof,)`` or ``(N, dof)``, finite."""
        return check_array(q, name, (self.dof,))

    def to_pinocchio(self, q: np.ndarray) -> np.ndarray:
        """User coordinates ``(..., dof)`` → Pinocchio configuration ``(..., nq)``."""
        out = np.empty(q.shape[:-1] + (self.nq,))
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

    def from_pinocchio(self, q_pin: np.ndarray) -> np.ndarray:
        """Pinocchio configuration ``(..., nq)`` → user coordinates ``(..., dof)``; angles in (−π, π]."""
        q_pin = np.asarray(q_pin, dtype=float)
        out = np.empty(q_pin.shape[:-1] + (self.dof,))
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

    def jacobian_to_user(self, J: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Columns of a Pinocchio Jacobian ``(6, nv)`` → derivatives w.r.t. user coordinates ``(6, dof)``.

        Planar and free joints differ: Pinocchio's velocity is in the joint's own axes, so
        ∂/∂(x, y[, z]) in parent axes are ``Rᵀ``-combinations of its linear columns, and
        ∂/∂(rx, ry, rz) of a free joint go through the right Jacobian of the exponential map
        (``ω_local = J_r(r) ṙ``, ``pin.Jexp3``).
        """
        out = np.empty(J.shape[:-1] + (self.dof,))
        for joint in self.joints:
            u, v = joint.idx_user, joint.idx_v
            if joint.kind == "planar":
                theta = q[u + 2]
                c, s = np.cos(theta), np.sin(theta)
                out[..., u] = c * J[..., v] - s * J[..., v + 1]
                out[..., u + 1] = s * J[..., v] + c * J[..., v + 1]
                out[..., u + 2] = J[..., v + 2]
            elif joint.kind == "free":
                import pinocchio as pin

                r = np.asarray(q[u + 3:u + 6], dtype=float)
                out[..., u:u + 3] = J[..., v:v + 3] @ pin.exp3(r).T
                out[..., u + 3:u + 6] = J[..., v + 3:v + 6] @ pin.Jexp3(r)
            else:
                out[..., u] = J[..., v]
        return out


_SYMBOLS = {"R": "ℝ", "S": "𝕊", "SO3": "SO(3)"}
_SUPERSCRIPTS = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")


@dataclass(frozen=True)
class ConfigurationSpace:
    """A robot's configuration space as a product of ℝ and 𝕊 factors, one per coordinate (§3.6).

    ``external`` coordinates place the robot as a whole (a planar base: ℝ² × 𝕊, Eq. 3.153;
    a free-flying base: ℝ³ × SO(3), Eq. 3.154, which the chapter writes ℝ³ × 𝕊³);
    ``internal`` ones are joint angles and displacements (Eq. 3.155). ``topology`` names the
    surface of a two-joint robot (§3.6.5): plane (ℝ × ℝ), cylinder (ℝ × 𝕊), torus (𝕊 × 𝕊),
    or sphere for two revolute joints whose axes meet in a point (a spherical pair); None otherwise.
    """

    names: tuple[str, ...]
    factors: tuple[str, ...]
    external: tuple[str, ...]
    topology: str | None

    @property
    def dimension(self) -> int:
        return len(self.factors)

    @property
    def internal(self) -> tuple[str, ...]:
        return tuple(n for n in self.names if n not in self.external)

    def difference(self, q1, q0) -> np.ndarray:
        """``q1 − q0`` with every 𝕊 coordinate wrapped to (−π, π] (the short way round the circle) and,
        for a free-flying base, the orientation part replaced by the rotation vector of ``R(q0)ᵀ R(q1)``."""
        q1, q0 = check_array(q1, "q1", (self.dimension,)), check_array(q0, "q0", (self.dimension,))
        d = q1 - q0
        angular = np.array([f == "S" for f in self.factors], dtype=bool)
        d[..., angular] = np.pi - np.mod(np.pi - d[..., angular], 2.0 * np.pi)
        for start in [i for i, f in enumerate(self.factors) if f == "SO3"][::3]:
            # an orientation: the rotation vector of R(r0)ᵀ R(r1), the turn from q0 to q1 in q0's axes
            from .axis_angle import matrix_to_rotvec, rotvec_to_matrix

            R0, R1 = rotvec_to_matrix(q0[..., start:start + 3]), rotvec_to_matrix(q1[..., start:start + 3])
            d[..., start:start + 3] = matrix_to_rotvec(np.swapaxes(R0, -1, -2) @ R1)
        return d

    def __str__(self) -> str:
        """The chapter's notation: ℝⁿ for n lines, 𝕊 × 𝕊 for two circles (a superscript on 𝕊 names a sphere,
        §3.6.1), 𝕊² for a spherical pair (Fig. 3.20), SO(3) for an orientation (the chapter's 𝕊³)."""
        if not self.factors:
            return "{point}"
        if self.topology == "sphere":
            return "𝕊²"
        groups: list[list] = []
        for factor in self.factors:
            if groups and groups[-1][0] == factor:
                groups[-1][1] += 1
            else:
                groups.append([factor, 1])
        text = []
        for factor, n in groups:
            if factor == "SO3":  # three coordinates of one orientation
                text += [_SYMBOLS[factor]] * (n // 3)
            elif factor == "S":  # n circles: 𝕊 × … × 𝕊, not 𝕊ⁿ
                text += [_SYMBOLS[factor]] * n
            else:
                text.append(_SYMBOLS[factor] + (str(n).translate(_SUPERSCRIPTS) if n > 1 else ""))
        return " × ".join(text)

    @classmethod
    def of(cls, robot) -> "ConfigurationSpace":
        coordinates = robot.coordinates
        factors = tuple(s for joint in coordinates.joints for s in joint.spaces)
        external = tuple(
            n for joint in coordinates.joints
            if joint.kind in ("planar", "free") and robot.model.parents[_joint_id(robot.model, joint.name)] == 0
            for n in joint.coordinate_names
        )
        return cls(tuple(coordinates.names), factors, external, _two_joint_topology(robot, factors))


def _joint_id(model, name: str) -> int:
    return list(model.names).index(name)


def _two_joint_topology(robot, factors: tuple[str, ...]) -> str | None:
    if len(robot.coordinates.joints) != 2 or len(factors) != 2:
        return None
    count = factors.count("S")
    if count < 2:
        return ("plane", "cylinder")[count]
    (p1, d1), (p2, d2) = _joint_axes(robot)
    normal = np.cross(d1, d2)
    if np.linalg.norm(normal) > 1e-9 and abs(np.dot(p2 - p1, normal)) / np.linalg.norm(normal) < 1e-9:
        return "sphere"
    return "torus"


def _joint_axes(robot) -> list[tuple[np.ndarray, np.ndarray]]:
    """Point and unit direction of each joint axis in the world at the neutral configuration."""
    import pinocchio as pin

    model, data = robot.model, robot.data
    pin.computeJointJacobians(model, data, pin.neutral(model))
    axes = []
    for j in range(1, model.njoints):
        J = pin.getJointJacobian(model, data, j, pin.LOCAL_WORLD_ALIGNED)
        direction = np.asarray(J)[3:, model.joints[j].idx_v]
        axes.append((data.oMi[j].translation.copy(), direction / np.linalg.norm(direction)))
    return axes
