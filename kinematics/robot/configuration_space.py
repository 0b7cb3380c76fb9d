"""A robot's configuration space as a product of ℝ and 𝕊 factors (chapter §3.6)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from ..spatial.angles import wrap_array
from ..spatial.axis_angle import matrix_to_rotvec, rotvec_to_matrix
from ..validation import check_array

if TYPE_CHECKING:
    from .coordinates import Coordinates

_SYMBOLS = {"R": "ℝ", "S": "𝕊", "SO3": "SO(3)"}
_SUPERSCRIPTS = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")


class _Robot(Protocol):
    """What is read of a :class:`~kinematics.robot.Robot` (a protocol: the robot module imports this one)."""

    @property
    def model(self) -> pin.Model: ...

    @property
    def coordinates(self) -> Coordinates: ...


@dataclass(frozen=True)
class ConfigurationSpace:
    """A robot's configuration space as a product of ℝ and 𝕊 factors, one per coordinate (§3.6).

    Two revolute joints always give the torus T² = 𝕊 × 𝕊, also when their axes meet in a point (a
    pan-tilt): both angles still wrap independently. The torus then maps onto the sphere of pointing
    directions (the chapter's figure 3.20 draws that image, not the configuration space), two
    configurations to a direction away from the poles. ``str(space)`` writes it in the chapter's notation.

    Parameters
    ----------
    names : tuple of str
        The coordinates' names (``robot.joint_names``).
    factors : tuple of str
        One per coordinate: ``"R"`` (a line), ``"S"`` (a circle) or ``"SO3"`` (a coordinate of an
        orientation).
    external : tuple of str
        The coordinates that place the robot as a whole: a planar base, ℝ² × 𝕊 (chapter Eq. 3.153), or a
        free-flying base, ℝ³ × SO(3) (Eq. 3.154, which the chapter writes ℝ³ × 𝕊³).
    topology : {"plane", "cylinder", "torus"} or None
        The surface of a two-joint robot (§3.6.5): ℝ × ℝ, ℝ × 𝕊 or 𝕊 × 𝕊; None otherwise.
    spherical_pair : bool, default False
        Whether the two joints of a torus have axes that meet in one point.
    """

    names: tuple[str, ...]
    factors: tuple[str, ...]
    external: tuple[str, ...]
    topology: str | None
    spherical_pair: bool = False

    @property
    def dimension(self) -> int:
        """Number of coordinates."""
        return len(self.factors)

    @property
    def internal(self) -> tuple[str, ...]:
        """The joint angles and displacements, chapter equation 3.155: the coordinates that are not external."""
        return tuple(n for n in self.names if n not in self.external)

    def difference(self, q1: ArrayLike, q0: ArrayLike) -> NDArray[np.float64]:
        """The difference ``q1 − q0`` taken in the space, the short way round every circle.

        Every 𝕊 coordinate is wrapped to (−π, π]; for a free-flying base the orientation part is the rotation
        vector of ``R(q0)ᵀ R(q1)``, the turn from q0 to q1 in q0's axes.

        Parameters
        ----------
        q1, q0 : array_like, shape (dimension,) or (N, dimension)
            Configurations [rad or m].

        Returns
        -------
        ndarray, shape (dimension,) or (N, dimension)
            The difference [rad or m].

        Raises
        ------
        KinematicsError
            If an argument is not finite or of a wrong shape.
        """
        q1, q0 = check_array(q1, "q1", (self.dimension,)), check_array(q0, "q0", (self.dimension,))
        d = q1 - q0
        angular = np.array([f == "S" for f in self.factors], dtype=bool)
        d[..., angular] = wrap_array(d[..., angular])
        for start in [i for i, f in enumerate(self.factors) if f == "SO3"][::3]:
            # an orientation: the rotation vector of R(r0)ᵀ R(r1), the turn from q0 to q1 in q0's axes
            R0, R1 = rotvec_to_matrix(q0[..., start:start + 3]), rotvec_to_matrix(q1[..., start:start + 3])
            d[..., start:start + 3] = matrix_to_rotvec(np.swapaxes(R0, -1, -2) @ R1)
        return d

    def __str__(self) -> str:
        """The chapter's notation: ℝⁿ for n lines, 𝕊 × 𝕊 for two circles (never 𝕊²: a superscript on 𝕊 names
        a sphere, §3.6.1 — a pan-tilt too is 𝕊 × 𝕊), SO(3) for an orientation (the chapter's 𝕊³, which is
        ℝP³ = 𝕊³/±1: the unit quaternions cover it twice)."""
        if not self.factors:
            return "{point}"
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
    def of(cls, robot: _Robot) -> ConfigurationSpace:
        """The configuration space of a robot.

        Parameters
        ----------
        robot : Robot
            The robot (its ``model`` and ``coordinates`` are read).

        Returns
        -------
        ConfigurationSpace
            Its factors, external coordinates and two-joint topology.
        """
        coordinates = robot.coordinates
        factors = tuple(s for joint in coordinates.joints for s in joint.spaces)
        external = tuple(
            n for joint in coordinates.joints
            if joint.kind in ("planar", "free") and robot.model.parents[_joint_id(robot.model, joint.name)] == 0
            for n in joint.coordinate_names
        )
        topology = _two_joint_topology(factors) if len(coordinates.joints) == 2 else None
        pair = topology == "torus" and _axes_meet(robot)
        return cls(tuple(coordinates.names), factors, external, topology, pair)


def _joint_id(model: pin.Model, name: str) -> int:
    return list(model.names).index(name)


def _two_joint_topology(factors: tuple[str, ...]) -> str | None:
    """plane, cylinder or torus for two one-coordinate joints (§3.6.5, Figs. 3.18–3.19); None otherwise."""
    if len(factors) != 2 or "SO3" in factors:
        return None
    return ("plane", "cylinder", "torus")[factors.count("S")]


def _axes_meet(robot: _Robot) -> bool:
    """Whether the two joint axes are not parallel and meet in one point (a spherical pair, Fig. 3.20)."""
    (p1, d1), (p2, d2) = _joint_axes(robot)
    normal = np.cross(d1, d2)
    return bool(np.linalg.norm(normal) > 1e-9 and abs(np.dot(p2 - p1, normal)) / np.linalg.norm(normal) < 1e-9)


def _joint_axes(robot: _Robot) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Point and unit direction of each joint axis in the world at the neutral configuration."""
    model, data = robot.model, robot.model.createData()
    pin.computeJointJacobians(model, data, pin.neutral(model))
    axes = []
    for j in range(1, model.njoints):
        J = pin.getJointJacobian(model, data, j, pin.LOCAL_WORLD_ALIGNED)
        direction = np.asarray(J)[3:, model.joints[j].idx_v]
        axes.append((data.oMi[j].translation.copy(), direction / np.linalg.norm(direction)))
    return axes
