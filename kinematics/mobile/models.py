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

from ..validation import check_array, check_batch, check_choice, check_kind, check_scalar
from . import holonomy
from .motion import integrate_body_velocity, wrap_angle

if TYPE_CHECKING:
    from ..descriptions.mobile import MobileBase, MobileManipulator

_Real = np.float64 | NDArray[np.float64]
"""What the drive conversions return: a numpy float64 for scalar inputs, an array for array inputs."""

CONSTRAINT_TOL = 1e-9
"""Largest ``|W(q) q̇|``, relative to ``|q̇|``, that still counts as satisfying the constraints (relative only, so
that a slow slip is as much a slip as a fast one)."""


def _frame(theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(..., 3, 3)`` block-diagonal ``[[R(θ), 0], [0, 1]]``: body velocity → world q̇."""
    c, s = np.cos(theta), np.sin(theta)
    T = np.zeros((*np.shape(theta), 3, 3))
    T[..., 0, 0], T[..., 0, 1], T[..., 1, 0], T[..., 1, 1], T[..., 2, 2] = c, -s, s, c, 1.0
    return T


class WheeledRobot:
    """Base of the planar wheeled models: subclasses set ``controls``, ``B`` and ``W_body``.

    Configurations are ``q = (x, y, θ)`` [m, m, rad] (chapter Eq. 3.4); the body moves with the body-frame
    velocity ``(v_x, v_y, ω) = B u`` of its controls ``u``.

    Attributes
    ----------
    controls : tuple of str
        Names of the controls u, in order.
    B : ndarray, shape (3, m)
        Body-frame velocity ``(v_x, v_y, ω)`` per unit of each control.
    W_body : ndarray, shape (n, 3)
        Forbidden body-frame velocity directions.
    """

    controls: tuple[str, ...] = ()
    B: NDArray[np.float64]
    W_body: NDArray[np.float64]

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
        """Instantaneous freedoms: the columns ``g_i(q)`` of chapter equation 3.5, ``q̇ = G(q) u``.

        Parameters
        ----------
        q : array_like, shape (3,) or (N, 3)
            Configuration(s) ``(x, y, θ)`` [m, m, rad].

        Returns
        -------
        ndarray, shape (3, m) or (N, 3, m)
            ``G(q) = R(θ) B``.

        Raises
        ------
        KinematicsError
            If ``q`` is not finite or of a wrong shape.
        """
        return _frame(self._q(q)[..., 2]) @ self.B

    def W(self, q: ArrayLike) -> NDArray[np.float64]:
        """Velocity constraints: the rows ``w_i(q)`` of chapter equation 3.6, ``W(q) q̇ = 0``.

        Parameters
        ----------
        q : array_like, shape (3,) or (N, 3)
            Configuration(s) ``(x, y, θ)`` [m, m, rad].

        Returns
        -------
        ndarray, shape (n, 3) or (N, n, 3)
            The body-frame forbidden directions turned into world axes; ``W(q) G(q) = 0``.

        Raises
        ------
        KinematicsError
            If ``q`` is not finite or of a wrong shape.
        """
        return self.W_body @ np.swapaxes(_frame(self._q(q)[..., 2]), -1, -2)

    def qdot(self, q: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
        """Configuration rate ``q̇ = G(q) u`` of chapter equation 3.5.

        Parameters
        ----------
        q : array_like, shape (3,) or (N, 3)
            Configuration(s) ``(x, y, θ)`` [m, m, rad].
        u : array_like, shape (m,) or (N, m)
            Controls, in the order of ``controls``.

        Returns
        -------
        ndarray, shape (3,) or (N, 3)
            ``(ẋ, ẏ, θ̇)`` [m/s, m/s, rad/s].

        Raises
        ------
        KinematicsError
            If an argument is not finite or of a wrong shape, or the batch sizes differ.
        """
        q, u = self._q(q), self._u(u)
        check_batch(("q", q.shape[:-1]), ("u", u.shape[:-1]))
        return np.einsum("...ij,...j->...i", self.G(q), u)

    def satisfies_constraints(self, q: ArrayLike, qdot: ArrayLike, tol: float = CONSTRAINT_TOL) -> bool:
        """Test whether a configuration rate obeys every constraint ``w_i(q) · q̇ = 0`` of chapter equation 3.6.

        Parameters
        ----------
        q : array_like, shape (3,)
            Configuration ``(x, y, θ)`` [m, m, rad].
        qdot : array_like, shape (3,)
            Rate ``(ẋ, ẏ, θ̇)`` [m/s, m/s, rad/s].
        tol : float, default 1e-9
            Largest ``|W(q) q̇|`` relative to ``|q̇|`` (``CONSTRAINT_TOL``): the same at every speed.

        Returns
        -------
        bool
            True if every constraint holds within ``tol``.

        Raises
        ------
        KinematicsError
            If an argument is not finite or of a wrong shape, or ``tol`` is not > 0.
        """
        q = check_array(q, "q", (3,), batch=False)
        qdot = check_array(qdot, "qdot", (3,), batch=False)
        tol = check_scalar(tol, "tol", positive=True)
        violation = np.abs(self.W(q) @ qdot).max(initial=0.0)
        return bool(violation <= tol * float(np.linalg.norm(qdot)))

    def vector_fields(self) -> list[holonomy.VectorField]:
        """The instantaneous freedoms as vector fields.

        Returns
        -------
        list of callable
            One function ``g_i(q) → (3,)`` per control: column i of :meth:`G`.
        """
        fields: list[holonomy.VectorField] = []
        for i in range(self.m):

            def g_i(q: ArrayLike, i: int = i) -> NDArray[np.float64]:
                return self.G(q)[:, i]

            fields.append(g_i)
        return fields

    @cached_property
    def instantaneous_dof(self) -> int:
        """Rank of ``G(q)`` at a generic configuration: the directions the robot can move in right now."""
        return max(holonomy.span_rank(self.G(q)) for q in holonomy.SAMPLE_CONFIGURATIONS)

    @cached_property
    def reachable_dof(self) -> int:
        """Rank of the Lie algebra of the columns of ``G``, brackets included: the dimensions it can reach."""
        return holonomy.generic_rank(self.vector_fields())

    def is_holonomic(self) -> bool:
        """Test whether every velocity constraint integrates to a position constraint.

        Returns
        -------
        bool
            True when ``reachable_dof == instantaneous_dof`` (§3.2.1, chapter Eq. 3.15).
        """
        return self.reachable_dof == self.instantaneous_dof

    def body_velocity(self, u: ArrayLike) -> NDArray[np.float64]:
        """Body-frame velocity of controls: ``(v_x, v_y, ω) = B u``.

        Parameters
        ----------
        u : array_like, shape (m,) or (N, m)
            Controls, in the order of ``controls``.

        Returns
        -------
        ndarray, shape (3,) or (N, 3)
            ``(v_x, v_y, ω)`` [m/s, m/s, rad/s].

        Raises
        ------
        KinematicsError
            If ``u`` is not finite or of a wrong shape.
        """
        return np.einsum("ij,...j->...i", self.B, self._u(u))

    def step(self, q: ArrayLike, u: ArrayLike, dt: float) -> NDArray[np.float64]:
        """Pose after holding the controls ``u`` for ``dt`` from ``q``, exactly: an arc, or a line when ω = 0.

        Parameters
        ----------
        q : array_like, shape (3,) or (N, 3)
            Start configuration(s) ``(x, y, θ)`` [m, m, rad].
        u : array_like, shape (m,) or (N, m)
            Controls, held constant.
        dt : float
            Duration [s].

        Returns
        -------
        ndarray, shape (3,) or (N, 3)
            The pose(s), θ in (−π, π].

        Raises
        ------
        KinematicsError
            If an argument is not finite or of a wrong shape, the batch sizes differ, or the pose overflows.
        """
        q, u = self._q(q), self._u(u)
        check_batch(("q", q.shape[:-1]), ("u", u.shape[:-1]))
        return integrate_body_velocity(q, self.body_velocity(u), dt)


_TURNING = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])  # u = (v, ω)
_NO_SIDEWAYS = np.array([[0.0, 1.0, 0.0]])


class Unicycle(WheeledRobot):
    """A single upright wheel, chapter figure 3.4: controls ``(v, ω)`` [m/s, rad/s].

    It cannot slide sideways (chapter Eqs. 3.7–3.10).
    """

    controls = ("v", "omega")
    B = _TURNING
    W_body = _NO_SIDEWAYS


class UnsteeredCart(WheeledRobot):
    """Four wheels fixed parallel to the body x-axis, chapter figure 3.5: the one control ``(v,)`` [m/s].

    No sideways motion and no turning (chapter Eqs. 3.11–3.14).
    """

    controls = ("v",)
    B = np.array([[1.0], [0.0], [0.0]])
    W_body = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])

    def integrated_constraints(self, q: ArrayLike, q0: ArrayLike) -> NDArray[np.float64]:
        """The two constraints of the cart integrated from ``q0``, zero on every pose reachable from it.

        Chapter Eqs. 3.16–3.17: ``[(y − y₀) cos θ₀ − (x − x₀) sin θ₀,  θ − θ₀]``.

        Parameters
        ----------
        q : array_like, shape (3,) or (N, 3)
            Configuration(s) ``(x, y, θ)`` [m, m, rad].
        q0 : array_like, shape (3,) or (N, 3)
            The start configuration(s).

        Returns
        -------
        ndarray, shape (2,) or (N, 2)
            The lateral offset [m] and the heading change [rad], wrapped to (−π, π].

        Raises
        ------
        KinematicsError
            If an argument is not finite or of a wrong shape, or the batch sizes differ.
        """
        q, q0 = self._q(q), check_array(q0, "q0", (3,))
        check_batch(("q", q.shape[:-1]), ("q0", q0.shape[:-1]))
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
    """Two driven wheels on one axle, the body origin midway: controls ``(v, ω)``.

    Kinematically a unicycle (chapter figure 3.8a); :meth:`forward` and :meth:`inverse` convert wheel
    ground speeds ``(v_ℓ, v_r)`` [m/s].

    Parameters
    ----------
    b : float
        Track width [m], the distance between the wheels; > 0.

    Raises
    ------
    KinematicsError
        If ``b`` is not a number > 0.
    """

    def __init__(self, b: float) -> None:
        self.b = check_scalar(b, "b (track width)", positive=True)

    def __repr__(self) -> str:
        return f"DifferentialDrive(b={self.b!r})"

    def forward(self, v_l: ArrayLike, v_r: ArrayLike) -> tuple[_Real, _Real]:
        """Body velocity ``(v, ω)`` of wheel speeds.

        ``v = (v_r + v_ℓ)/2`` (chapter Eq. 3.35) and ``ω = (v_r − v_ℓ)/b`` (Eq. 3.40).

        Parameters
        ----------
        v_l, v_r : float or array_like
            Left and right wheel ground speeds [m/s]; broadcast together.

        Returns
        -------
        v : numpy.float64 or ndarray
            Forward speed [m/s].
        omega : numpy.float64 or ndarray
            Turning rate [rad/s].

        Raises
        ------
        KinematicsError
            If a speed is not finite, or the two do not broadcast together.
        """
        v_l, v_r = _pair(v_l, "v_l", v_r, "v_r")
        return _out(0.5 * (v_r + v_l)), _out((v_r - v_l) / self.b)

    def inverse(self, v: ArrayLike, omega: ArrayLike) -> tuple[_Real, _Real]:
        """Wheel speeds ``(v_ℓ, v_r)`` of a body velocity: ``v ∓ bω/2`` (chapter equations 3.42–3.43).

        Parameters
        ----------
        v : float or array_like
            Forward speed [m/s].
        omega : float or array_like
            Turning rate [rad/s].

        Returns
        -------
        v_l : numpy.float64 or ndarray
            Left wheel ground speed [m/s].
        v_r : numpy.float64 or ndarray
            Right wheel ground speed [m/s].

        Raises
        ------
        KinematicsError
            If an argument is not finite, or the two do not broadcast together.
        """
        v, omega = _pair(v, "v", omega, "omega")
        return _out(v - 0.5 * self.b * omega), _out(v + 0.5 * self.b * omega)

    def curvature(self, v_l: ArrayLike, v_r: ArrayLike) -> _Real:
        """Path curvature ``κ = 2(v_r − v_ℓ) / (b(v_r + v_ℓ))`` of wheel speeds, chapter equation 3.41.

        The reciprocal of the turning radius (chapter Eq. 3.18).

        Parameters
        ----------
        v_l, v_r : float or array_like
            Left and right wheel ground speeds [m/s].

        Returns
        -------
        numpy.float64 or ndarray
            The curvature κ [1/m]; ±inf turning on the spot (``v_r = −v_ℓ ≠ 0``), nan standing still.

        Raises
        ------
        KinematicsError
            If a speed is not finite, or the two do not broadcast together.
        """
        v, omega = self.forward(v_l, v_r)
        with np.errstate(divide="ignore", invalid="ignore"):
            return _out(np.divide(omega, v))

    def steering_response(self, v_l: ArrayLike = 0.0, v_r: ArrayLike = 0.0) -> _Real:
        """Sensitivity ``∂ω/∂v_r = 1/b`` of the turning rate to a wheel speed (chapter figure 3.9d).

        The same at every wheel speed (``∂ω/∂v_ℓ = −1/b``).

        Parameters
        ----------
        v_l, v_r : float or array_like, default 0.0
            Wheel speeds [m/s], for the shape of the result.

        Returns
        -------
        numpy.float64 or ndarray
            ``1/b`` [1/m].

        Raises
        ------
        KinematicsError
            If a speed is not finite, or the two do not broadcast together.
        """
        v_l, v_r = _pair(v_l, "v_l", v_r, "v_r")
        return _out(np.full(np.broadcast_shapes(v_l.shape, v_r.shape), 1.0 / self.b))


class Bicycle(Unicycle):
    """The half model of Ackermann steering: a rear wheel driven at the body origin, a front wheel steered ahead.

    Controls ``(v, ω)`` (chapter figure 3.8b): ``v`` [m/s] is the rear wheel's speed; the steering angle α
    [rad] sets ω through :meth:`omega` and back through :meth:`steering_angle`.

    Parameters
    ----------
    b : float
        Wheelbase [m], from the rear to the front wheel; > 0.

    Raises
    ------
    KinematicsError
        If ``b`` is not a number > 0.
    """

    def __init__(self, b: float) -> None:
        self.b = check_scalar(b, "b (wheelbase)", positive=True)

    def __repr__(self) -> str:
        return f"Bicycle(b={self.b!r})"

    def omega(self, v: ArrayLike, alpha: ArrayLike) -> _Real:
        """Turning rate ``ω = v tan α / b`` of a speed and a steering angle, chapter equation 3.46.

        Parameters
        ----------
        v : float or array_like
            Rear-wheel speed [m/s].
        alpha : float or array_like
            Steering angle [rad].

        Returns
        -------
        numpy.float64 or ndarray
            The turning rate ω [rad/s].

        Raises
        ------
        KinematicsError
            If an argument is not finite, or the two do not broadcast together.
        """
        v, alpha = _pair(v, "v", alpha, "alpha")
        return _out(v * np.tan(alpha) / self.b)

    def steering_angle(self, v: ArrayLike, omega: ArrayLike) -> _Real:
        """The steering angle α in [−π/2, π/2] with ``omega(v, α) = ω``: ``α = atan(bω / v)``.

        Chapter Eq. 3.47 writes ``atan2(bω, v)``, which for reversing (v < 0) gives ``|α| > π/2``; a steered
        wheel turns less than a quarter turn either way, and tan has period π, so the angle returned is the one
        in (−π/2, π/2) — the same line of rolling, the same ω.

        Parameters
        ----------
        v : float or array_like
            Rear-wheel speed [m/s].
        omega : float or array_like
            Turning rate [rad/s].

        Returns
        -------
        numpy.float64 or ndarray
            The steering angle α [rad]; ±π/2 (the sign of ω) when pivoting about the rear wheel (v = 0), 0
            standing still.

        Raises
        ------
        KinematicsError
            If an argument is not finite, or the two do not broadcast together.
        """
        v, omega = _pair(v, "v", omega, "omega")
        # atan2 of (bω, v) turned into the half plane v ≥ 0: the same tan, the steering range
        alpha = np.arctan2(self.b * omega * np.where(v < 0, -1.0, 1.0), np.abs(v))
        return _out(alpha + 0.0)  # + 0.0: −0.0 becomes 0.0

    def steering_response(self, v: ArrayLike, alpha: ArrayLike) -> _Real:
        """Sensitivity ``∂ω/∂α = v / (b cos²α)`` of the turning rate to the steering angle (chapter figure 3.9b).

        Small near straight ahead, growing without bound near ±π/2.

        Parameters
        ----------
        v : float or array_like
            Rear-wheel speed [m/s].
        alpha : float or array_like
            Steering angle [rad].

        Returns
        -------
        numpy.float64 or ndarray
            ∂ω/∂α [rad/s per rad].

        Raises
        ------
        KinematicsError
            If an argument is not finite, or the two do not broadcast together.
        """
        v, alpha = _pair(v, "v", alpha, "alpha")
        return _out(v / (self.b * np.cos(alpha) ** 2))


DRIVES = {"differential": DifferentialDrive, "ackermann": Bicycle}
"""The model of each drive a description names (see :attr:`MobileBase.drive_length` for b)."""


def drive_model(description: MobileBase | MobileManipulator) -> WheeledRobot:
    """The kinematic model of a described mobile base's drive.

    Parameters
    ----------
    description : MobileBase or MobileManipulator
        A ``robots/`` description (``kinematics.load_description``).

    Returns
    -------
    WheeledRobot
        ``DifferentialDrive(b)``, ``Bicycle(b)`` (Ackermann) or ``Omnidirectional()``, with ``b`` the base's
        drive length.

    Raises
    ------
    KinematicsError
        If ``description`` is not a mobile description, or names a drive other than differential, ackermann or
        omnidirectional.
    """
    check_kind(description, "description", ("drive", "drive_length"), "a MobileBase or MobileManipulator description")
    check_choice(description.drive, "description.drive", (*DRIVES, "omnidirectional"))
    if description.drive == "omnidirectional":
        return Omnidirectional()
    # not None: only an omnidirectional base has no drive length b
    return DRIVES[description.drive](cast(float, description.drive_length))


def _pair(
    a: ArrayLike, name_a: str, b: ArrayLike, name_b: str
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Two finite numbers or 1-D arrays that broadcast together (naming the bad one)."""
    a, b = check_array(a, name_a, ()), check_array(b, name_b, ())
    check_batch((name_a, a.shape), (name_b, b.shape))
    return a, b


def _out(value: ArrayLike) -> _Real:
    """numpy float64 for a scalar result, an array otherwise."""
    value = np.asarray(value, dtype=float)
    return value[()] if value.ndim == 0 else value
