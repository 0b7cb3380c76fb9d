"""Kinematic models of wheeled mobile robots on the plane (chapter §3.2).

Configuration ``q = (x, y, θ)`` [m, m, rad] (Eq. 3.4): the body-frame origin in world axes
and the heading of the body x-axis. Each model moves with a body-frame velocity
``ξ = (v_x, v_y, ω) = B u`` that is linear in its controls ``u``, so that

* ``G(q) = R(θ) B`` — columns are the instantaneous freedoms g_i(q) of Eq. 3.5,
  ``q̇ = G(q) u``, where ``R(θ)`` turns the body axes into the world's (θ̇ = ω unchanged);
* ``W(q)`` — rows are the forbidden directions w_i(q) of Eq. 3.6, ``W(q) q̇ = 0``, which are
  the body-frame forbidden directions turned into world axes; ``W(q) G(q) = 0`` always.

Degrees of freedom are computed, not declared: ``instantaneous_dof`` is the rank of G and
``reachable_dof`` the rank of the Lie algebra of its columns (:mod:`kinematics.mobile.holonomy`).
"""

from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..validation import check_array, check_scalar
from . import holonomy
from .motion import integrate_body_velocity, wrap_angle

if TYPE_CHECKING:
    from ..descriptions.mobile import MobileBase, MobileManipulator

_Real = np.float64 | NDArray[np.float64]
"""What the drive conversions return: a numpy float64 for scalar inputs, an array for array inputs."""

CONSTRAINT_TOL = 1e-9
"""Largest ``|W(q) q̇|``, relative to ``max(1, |q̇|)``, that still counts as satisfying the constraints."""


def _frame(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(..., 3, 3)`` block-diagonal ``[[R(θ), 0], [0, 1]]``: body velocity → world q̇."""
    c, s = np.cos(theta), np.sin(theta)
    T = np.zeros((*np.shape(theta), 3, 3))
    T[..., 0, 0], T[..., 0, 1], T[..., 1, 0], T[..., 1, 1], T[..., 2, 2] = c, -s, s, c, 1.0
    return T


class WheeledRobot:
    """Base of the planar models: subclasses set ``controls``, ``B`` (3 × m) and ``W_body`` (n × 3)."""

    controls: tuple[str, ...] = ()
    """Names of the controls u, in order."""
    B: NDArray[np.float64]
    """Body-frame velocity ``(v_x, v_y, ω)`` per unit of each control, ``(3, m)``."""
    W_body: NDArray[np.float64]
    """Forbidden body-frame velocity directions, ``(n, 3)``."""

    @property
    def m(self) -> int:
        """Number of controls."""
        return len(self.controls)

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"

    def _q(self, q: ArrayLike) -> NDArray[np.float64]:
        return check_array(q, "q", (3,))

    def _u(self, u: ArrayLike) -> NDArray[np.float64]:
        return check_array(u, f"u ({', '.join(self.controls)})", (self.m,))

    def G(self, q: ArrayLike) -> NDArray[np.float64]:
        """Instantaneous freedoms ``(3, m)`` (or ``(N, 3, m)``): columns g_i(q) of Eq. 3.5."""
        return _frame(self._q(q)[..., 2]) @ self.B

    def W(self, q: ArrayLike) -> NDArray[np.float64]:
        """Velocity constraints ``(n, 3)`` (or ``(N, n, 3)``): rows w_i(q) of Eq. 3.6."""
        return self.W_body @ np.swapaxes(_frame(self._q(q)[..., 2]), -1, -2)

    def qdot(self, q: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """``q̇ = G(q) u`` ``(3,)`` [m/s, m/s, rad/s] (Eq. 3.5)."""
        return np.einsum("...ij,...j->...i", self.G(q), self._u(u))

    def satisfies_constraints(self, q: ArrayLike, qdot: ArrayLike, tol: float = CONSTRAINT_TOL) -> bool:
        """Whether ``qdot`` obeys every constraint ``w_i(q) · q̇ = 0`` (Eq. 3.6), within ``tol`` relative to
        ``max(1, |q̇|)``."""
        q = check_array(q, "q", (3,), batch=False)
        qdot = check_array(qdot, "qdot", (3,), batch=False)
        tol = check_scalar(tol, "tol", positive=True)
        violation = np.abs(self.W(q) @ qdot).max(initial=0.0)
        return bool(violation <= tol * max(1.0, float(np.linalg.norm(qdot))))

    def vector_fields(self) -> list[holonomy.VectorField]:
        """The instantaneous freedoms as functions ``g_i(q) -> (3,)``."""
        fields: list[holonomy.VectorField] = []
        for i in range(self.m):

            def g_i(q: ArrayLike, i: int = i) -> NDArray[np.float64]:
                return self.G(q)[:, i]

            fields.append(g_i)
        return fields

    @cached_property
    def instantaneous_dof(self) -> int:
        """Rank of G(q) at a generic configuration: the directions the robot can move in right now."""
        return max(holonomy.span_rank(self.G(q)) for q in holonomy.SAMPLE_CONFIGURATIONS)

    @cached_property
    def reachable_dof(self) -> int:
        """Rank of the Lie algebra of G's columns (brackets included): the dimensions it can reach."""
        return holonomy.generic_rank(self.vector_fields())

    def is_holonomic(self) -> bool:
        """True when every velocity constraint integrates to a position constraint: reachable = instantaneous
        DOF."""
        return self.reachable_dof == self.instantaneous_dof

    def body_velocity(self, u: ArrayLike) -> NDArray[np.float64]:
        """Body-frame velocity ``(v_x, v_y, ω)`` [m/s, m/s, rad/s] of controls ``u``."""
        return np.einsum("ij,...j->...i", self.B, self._u(u))

    def step(self, q: ArrayLike, u: ArrayLike, dt: float) -> NDArray[np.float64]:
        """Pose after holding controls ``u`` for ``dt`` [s] from ``q``: exact (an arc, or a line when ω = 0);
        θ in (−π, π]."""
        return integrate_body_velocity(self._q(q), self.body_velocity(u), dt)


_TURNING = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])  # u = (v, ω)
_NO_SIDEWAYS = np.array([[0.0, 1.0, 0.0]])


class Unicycle(WheeledRobot):
    """A single upright wheel (Fig. 3.4): controls ``(v, ω)`` [m/s, rad/s]; it cannot slide sideways
    (Eqs. 3.7–3.10)."""

    controls = ("v", "omega")
    B = _TURNING
    W_body = _NO_SIDEWAYS


class UnsteeredCart(WheeledRobot):
    """Four wheels fixed parallel to the body x-axis (Fig. 3.5): control ``(v,)`` [m/s]; no sideways motion,
    no turning (Eqs. 3.11–3.14)."""

    controls = ("v",)
    B = np.array([[1.0], [0.0], [0.0]])
    W_body = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])

    def integrated_constraints(self, q: ArrayLike, q0: ArrayLike) -> NDArray[np.float64]:
        """The two constraints integrated from ``q0`` (Eqs. 3.16–3.17): ``(2,)``, zero on every pose reachable
        from ``q0``.

        ``[(y − y₀) cos θ₀ − (x − x₀) sin θ₀,  θ − θ₀]`` [m, rad], the angle difference wrapped to (−π, π].
        """
        q, q0 = self._q(q), check_array(q0, "q0", (3,))
        dx, dy = q[..., 0] - q0[..., 0], q[..., 1] - q0[..., 1]
        lateral = dy * np.cos(q0[..., 2]) - dx * np.sin(q0[..., 2])
        return np.stack([lateral, wrap_angle(q[..., 2] - q0[..., 2])], axis=-1)


class Omnidirectional(WheeledRobot):
    """An omnidirectional base (omni or mecanum wheels): controls ``(v_x, v_y, ω)`` in the body frame, no constraint.

    The holonomic counterpoint of the chapter's wheeled models: three controls, three directions.
    """

    controls = ("v_x", "v_y", "omega")
    B = np.eye(3)
    W_body = np.zeros((0, 3))


class DifferentialDrive(Unicycle):
    """Two driven wheels on one axle, ``b`` [m] apart, the body origin midway (Fig. 3.8a); controls ``(v, ω)``.

    Kinematically a unicycle; ``forward``/``inverse`` convert wheel ground speeds (v_ℓ, v_r) [m/s].
    """

    def __init__(self, b: float) -> None:
        self.b = check_scalar(b, "b (track width)", positive=True)

    def __repr__(self) -> str:
        return f"DifferentialDrive(b={self.b!r})"

    def forward(self, v_l: ArrayLike, v_r: ArrayLike) -> tuple[_Real, _Real]:
        """``(v, ω)`` of wheel speeds: v = (v_r + v_ℓ)/2 (Eq. 3.35), ω = (v_r − v_ℓ)/b (Eq. 3.40)."""
        v_l, v_r = _numbers(v_l, "v_l"), _numbers(v_r, "v_r")
        return _out(0.5 * (v_r + v_l)), _out((v_r - v_l) / self.b)

    def inverse(self, v: ArrayLike, omega: ArrayLike) -> tuple[_Real, _Real]:
        """``(v_ℓ, v_r)`` for a body velocity: v ∓ bω/2 (Eqs. 3.42–3.43)."""
        v, omega = _numbers(v, "v"), _numbers(omega, "omega")
        return _out(v - 0.5 * self.b * omega), _out(v + 0.5 * self.b * omega)

    def curvature(self, v_l: ArrayLike, v_r: ArrayLike) -> _Real:
        """κ = 2(v_r − v_ℓ) / (b(v_r + v_ℓ)) [1/m] (Eq. 3.41), the reciprocal of the turning radius
        (Eq. 3.18).

        Turning on the spot (v_r = −v_ℓ ≠ 0) gives ±inf; standing still (both 0) has no path and gives
        nan.
        """
        v, omega = self.forward(v_l, v_r)
        with np.errstate(divide="ignore", invalid="ignore"):
            return _out(np.divide(omega, v))

    def steering_response(self, v_l: ArrayLike = 0.0, v_r: ArrayLike = 0.0) -> _Real:
        """∂ω/∂v_r = 1/b [1/m] (Fig. 3.9d), the same at every wheel speed (∂ω/∂v_ℓ = −1/b)."""
        v_l, v_r = _numbers(v_l, "v_l"), _numbers(v_r, "v_r")
        return _out(np.full(np.broadcast_shapes(v_l.shape, v_r.shape), 1.0 / self.b))


class Bicycle(Unicycle):
    """Rear wheel fixed and driven at the body origin, front wheel steered ``b`` [m] ahead (Fig. 3.8b);
    controls ``(v, ω)``.

    The half model of Ackermann steering. ``v`` [m/s] is the rear wheel's speed; the steering
    angle α [rad] sets ω through ``omega`` and back through ``steering_angle``.
    """

    def __init__(self, b: float) -> None:
        self.b = check_scalar(b, "b (wheelbase)", positive=True)

    def __repr__(self) -> str:
        return f"Bicycle(b={self.b!r})"

    def omega(self, v: ArrayLike, alpha: ArrayLike) -> _Real:
        """ω = v tan α / b [rad/s] (Eq. 3.46)."""
        v, alpha = _numbers(v, "v"), _numbers(alpha, "alpha")
        return _out(v * np.tan(alpha) / self.b)

    def steering_angle(self, v: ArrayLike, omega: ArrayLike) -> _Real:
        """The steering angle α [rad] in [−π/2, π/2] with ``omega(v, α) = ω``: α = atan(bω / v) (Eq. 3.47).

        Eq. 3.47 writes atan2(bω, v), which for reversing (v < 0) gives |α| > π/2; a steered wheel
        turns less than a quarter turn either way, and tan has period π, so the angle returned is the
        one in (−π/2, π/2) — the same line of rolling, the same ω. Pivoting about the rear wheel
        (v = 0, ω ≠ 0) is the limit ±π/2 (sign of ω); standing still (v = ω = 0) gives 0.
        """
        v, omega = _numbers(v, "v"), _numbers(omega, "omega")
        # atan2 of (bω, v) turned into the half plane v ≥ 0: the same tan, the steering range
        alpha = np.arctan2(self.b * omega * np.where(v < 0, -1.0, 1.0), np.abs(v))
        return _out(alpha + 0.0)  # + 0.0: −0.0 becomes 0.0

    def steering_response(self, v: ArrayLike, alpha: ArrayLike) -> _Real:
        """∂ω/∂α = v / (b cos²α) [rad/s per rad] (Fig. 3.9b): small near straight ahead, growing without
        bound near ±π/2."""
        v, alpha = _numbers(v, "v"), _numbers(alpha, "alpha")
        return _out(v / (self.b * np.cos(alpha) ** 2))


DRIVES = {"differential": DifferentialDrive, "ackermann": Bicycle}
"""The model of each drive a description names (see :attr:`MobileBase.drive_length` for b)."""


def drive_model(description: MobileBase | MobileManipulator) -> WheeledRobot:
    """The kinematic model of a mobile base's drive: ``DifferentialDrive(b)``, ``Bicycle(b)`` (Ackermann) or
    ``Omnidirectional()``, for a :class:`~kinematics.descriptions.mobile.MobileBase` or ``MobileManipulator``."""
    if description.drive == "omnidirectional":
        return Omnidirectional()
    # not None: only an omnidirectional base has no drive length b
    return DRIVES[description.drive](cast(float, description.drive_length))


def _numbers(value: ArrayLike, name: str) -> NDArray[np.float64]:
    return check_array(value, name, ())


def _out(value: ArrayLike) -> _Real:
    """numpy float64 for a scalar result, an array otherwise."""
    value = np.asarray(value, dtype=float)
    return value[()] if value.ndim == 0 else value
