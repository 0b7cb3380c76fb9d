"""Exact motion of a planar base under piecewise-constant controls (chapter §3.2.2).

All the wheeled models of :mod:`kinematics.mobile.models` move with a *body-frame* velocity
``ξ = (v_x, v_y, ω)`` that is constant while the controls are: a constant ω gives an arc of a
circle (curvature κ = ω / v, Eq. 3.18) and ω = 0 a straight line. Integrating q̇ = R(θ) ξ
exactly over ``dt`` gives, with φ = ω·dt,

    θ' = θ + φ,   [x', y'] = [x, y] + R(θ + φ/2) · sinc(φ/2) · [v_x, v_y] · dt,

where sinc(s) = sin(s)/s and sinc(0) = 1, so the straight line is the continuous limit and
nothing is ever divided by ω. Headings are returned wrapped to (−π, π].
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..spatial.angles import wrap_angle, wrap_array
from ..validation import check_array, check_batch, check_kind, check_scalar

__all__ = ["integrate_body_velocity", "simulate", "wrap_angle"]  # wrap_angle: re-exported for kinematics.mobile


class _Model(Protocol):
    """What :func:`simulate` needs of a model (a :class:`~kinematics.mobile.models.WheeledRobot`, which
    imports this module)."""

    @property
    def m(self) -> int: ...

    def step(self, q: ArrayLike, u: ArrayLike, dt: float) -> NDArray[np.float64]: ...


def integrate_body_velocity(q: ArrayLike, xi: ArrayLike, dt: float) -> NDArray[np.float64]:
    """Pose after moving from ``q`` with a constant body velocity for ``dt``, exactly.

    Exact for every ω, including ω = 0 (see the module docstring).

    Parameters
    ----------
    q : array_like, shape (3,) or (N, 3)
        Start configuration(s) ``(x, y, θ)`` [m, m, rad].
    xi : array_like, shape (3,) or (N, 3)
        Body-frame velocity ``(v_x, v_y, ω)`` [m/s, m/s, rad/s]; broadcast against ``q``.
    dt : float
        Duration [s].

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        The pose(s), θ in (−π, π].

    Raises
    ------
    KinematicsError
        If an argument is not finite or of a wrong shape, the batch sizes differ, or the pose after ``dt`` is
        beyond the float range (``|v| dt`` or ``|ω| dt`` overflows).
    """
    q = check_array(q, "q", (3,))
    xi = check_array(xi, "xi", (3,))
    dt = check_scalar(dt, "dt")
    check_batch(("q", q.shape[:-1]), ("xi", xi.shape[:-1]))
    out = np.empty(np.broadcast_shapes(q.shape, xi.shape))
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused below
        half = 0.5 * xi[..., 2] * dt
        heading = q[..., 2] + half
        scale = np.sinc(half / np.pi) * dt  # np.sinc(x) = sin(πx) / (πx)
        c, s = np.cos(heading), np.sin(heading)
        vx, vy = xi[..., 0], xi[..., 1]
        out[..., 0] = q[..., 0] + scale * (c * vx - s * vy)
        out[..., 1] = q[..., 1] + scale * (s * vx + c * vy)
        out[..., 2] = q[..., 2] + 2.0 * half
    if not np.isfinite(out).all():
        raise KinematicsError(f"the pose after dt = {dt:g} s is beyond the float range: speed × dt overflows "
                              f"(largest |xi| {np.abs(xi).max():g})")
    out[..., 2] = wrap_array(out[..., 2])
    return out


def simulate(model: _Model, q0: ArrayLike, controls: ArrayLike, dt: ArrayLike) -> NDArray[np.float64]:
    """Poses visited by a wheeled model under a sequence of controls, each held for ``dt``.

    Every step is exact (``model.step``).

    Parameters
    ----------
    model : WheeledRobot
        The model (``m`` and ``step`` are used).
    q0 : array_like, shape (3,)
        Start configuration ``(x, y, θ)`` [m, m, rad].
    controls : array_like, shape (N, m)
        One row of controls per step.
    dt : float or array_like, shape (N,)
        Duration of each step [s].

    Returns
    -------
    ndarray, shape (N + 1, 3)
        The poses; row 0 is ``q0`` (heading wrapped into (−π, π]).

    Raises
    ------
    KinematicsError
        If ``model`` is not a wheeled model, or another argument is not finite or of a wrong shape.
    """
    what = "a wheeled model (e.g. kin.mobile.DifferentialDrive(0.4))"
    check_kind(model, "model", ("m", "step"), what)
    if isinstance(model, type):
        raise KinematicsError(f"model must be {what}, an instance; got the class {model.__name__}")
    q = check_array(q0, "q0", (3,), batch=False)
    controls = check_array(controls, "controls", (None, model.m), batch=False)
    if isinstance(dt, (list, tuple, np.ndarray)):
        steps = check_array(dt, "dt", (len(controls),), batch=False)
    else:
        steps = np.full(len(controls), check_scalar(dt, "dt"))
    path = np.empty((len(controls) + 1, 3))
    path[0] = q[0], q[1], wrap_array(q[2])
    for k, (u, h) in enumerate(zip(controls, steps, strict=True)):
        path[k + 1] = model.step(path[k], u, float(h))
    return path
