"""Analytic inverse kinematics of the Universal Robots arms (6R, three parallel axes)."""

from __future__ import annotations

import math
from math import cos, sin
from operator import sub
from typing import TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._layout import CHUNK, chunks
from ..errors import KinematicsError
from ..spatial.angles import wrap, wrap_array
from ..validation import ROTATION_TOL, check_array, check_scalar, check_transform
from .planar import elbow_cosine, elbow_factors

# Derived for the standard DH table of a UR arm (α = π/2, 0, 0, π/2, −π/2, 0; a = 0, a2, a3, 0, 0, 0;
# d = d1, 0, 0, d4, d5, d6), following the order of K. P. Hawkins, "Analytic inverse kinematics
# for the Universal Robots UR-5/UR-10 arms", Georgia Tech technical report, 2013: θ1 from the wrist
# centre, θ5 from the height of the tool along joint 2's axis, θ6 from that axis seen in the tool
# frame, then the planar 2R problem of joints 2–3 (Eqs. 3.170–3.184) and θ4 by subtraction.
# Joints 2, 3 and 4 are parallel, so in frame {1} their axis is ẑ1 = (s1, −c1, 0) in world axes.

UR_PARAMETERS = {
    # d1, a2, a3, d4, d5, d6 [m]: Universal Robots' published DH parameters (CB3 series)
    "ur3": (0.1519, -0.24365, -0.21325, 0.11235, 0.08535, 0.0819),
    "ur5": (0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823),
    "ur10": (0.1273, -0.612, -0.5723, 0.163941, 0.1157, 0.0922),
}
"""``(d1, a2, a3, d4, d5, d6)`` [m] of each UR arm, the nonzero entries of its standard DH table."""
UR_RESIDUAL_TOL = 1e-9
"""A UR solution is kept only if its forward kinematics reproduces the target to this (max |ΔH| entry)."""

_Trig = TypeVar("_Trig", float, NDArray[np.float64])
"""The cosines and sines :func:`_fk_entries` multiplies out: floats (one solution) or arrays (many)."""
_Limits = tuple[list[float], list[float], list[int]]
"""``lower``, ``upper`` and the joints to check, as :func:`_limits` returns them."""


def _ur_parameters(arm: str | ArrayLike) -> tuple[float, ...]:
    if isinstance(arm, str):
        if arm not in UR_PARAMETERS:
            raise KinematicsError(
                f"arm must be one of {', '.join(UR_PARAMETERS)} or (d1, a2, a3, d4, d5, d6); got {arm!r:.80}"
            )
        return UR_PARAMETERS[arm]
    values = check_array(arm, "arm", (6,), batch=False)
    if values[4] == 0.0 or values[1] == 0.0 or values[2] == 0.0:
        raise KinematicsError(f"arm needs a2, a3 and d5 nonzero (d1, a2, a3, d4, d5, d6); got {values.tolist()}")
    return tuple(values.tolist())


def ur_fk(q: ArrayLike, arm: str | ArrayLike = "ur5") -> NDArray[np.float64]:
    """Pose of DH frame {6} in frame {0} of a Universal Robots arm, multiplied out by hand.

    The product of its six standard DH transforms (chapter Eq. 3.162), written entry by entry.

    Parameters
    ----------
    q : array_like, shape (6,)
        Joint angles [rad].
    arm : str or array_like, default "ur5"
        A name in ``UR_PARAMETERS`` (``"ur3"``, ``"ur5"``, ``"ur10"``) or ``(d1, a2, a3, d4, d5, d6)`` [m].

    Returns
    -------
    ndarray, shape (4, 4)
        The pose.

    Raises
    ------
    KinematicsError
        If ``q`` is not 6 finite numbers or ``arm`` is unknown (or has a2, a3 or d5 zero).
    """
    q = check_array(q, "q", (6,), batch=False)
    q1, q2, q3, q4, q5, q6 = q.tolist()
    H = _fk_entries(cos(q1), sin(q1), cos(q2), sin(q2), cos(q3), sin(q3),
                    cos(q4), sin(q4), cos(q5), sin(q5), cos(q6), sin(q6), _ur_parameters(arm))
    return np.array((*H, 0.0, 0.0, 0.0, 1.0)).reshape(4, 4)


def _fk_entries(
    c1: _Trig, s1: _Trig, c2: _Trig, s2: _Trig, c3: _Trig, s3: _Trig,
    c4: _Trig, s4: _Trig, c5: _Trig, s5: _Trig, c6: _Trig, s6: _Trig, params: tuple[float, ...],
) -> tuple[_Trig, ...]:
    """The top three rows of :func:`ur_fk`, flattened row by row (12 entries), from the cosines and sines of
    the six joint angles: floats, or arrays that broadcast (then products of the coarser arrays come first).

    ``R = Rz(θ1) Rx(π/2) Rz(θ234) Rx(π/2) · R46`` with ``R46 = Rz(θ5) Rx(−π/2) Rz(θ6)`` and
    ``θ234 = θ2 + θ3 + θ4``; the origin is ``(0, 0, d1) + R01 (p14 + R14 p46)``, where ``p14`` is the
    planar 2R of a2, a3 plus d4 along ẑ1 and ``p46 = (−d6 s5, d6 c5, d5)``.
    """
    d1, a2, a3, d4, d5, d6 = params
    c23, s23 = c2 * c3 - s2 * s3, s2 * c3 + c2 * s3
    C, S = c23 * c4 - s23 * s4, s23 * c4 + c23 * s4  # cos θ234, sin θ234
    c5c6, c5s6, s5c6, s5s6, d6s5 = c5 * c6, c5 * s6, s5 * c6, s5 * s6, d6 * s5
    # rows of R: with P = C b0 + S b2 (b_i the rows of R46), row 0 = c1 P + s1 b1, row 1 = s1 P − c1 b1
    P0, P1, P2 = C * c5c6 - S * s6, -(C * c5s6 + S * c6), -(C * s5)
    u0 = a2 * c2 + a3 * c23 - C * d6s5 + S * d5
    u1 = a2 * s2 + a3 * s23 - S * d6s5 - C * d5
    u2 = d4 + d6 * c5
    return (c1 * P0 + s1 * s5c6, c1 * P1 - s1 * s5s6, c1 * P2 + s1 * c5, c1 * u0 + s1 * u2,
            s1 * P0 - c1 * s5c6, s1 * P1 + c1 * s5s6, s1 * P2 - c1 * c5, s1 * u0 - c1 * u2,
            S * c5c6 + C * s6, C * c6 - S * c5s6, -(S * s5), u1 + d1)


def _pose_entries(target: ArrayLike) -> tuple[float, ...]:
    """The top three rows of a 4×4 pose, flattened (12 floats)."""
    rows = check_transform(target, "target", ROTATION_TOL).tolist()
    (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz), _ = rows
    return (r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz)


def _into_limits(q: list[float], lower: list[float], upper: list[float], joints: list[int]) -> bool:
    """Move the angles of ``joints`` in ``q`` by ±2π into [lower, upper] where needed (in place);
    False if one cannot be."""
    for i in joints:
        angle, lo, hi = q[i], lower[i], upper[i]
        if lo <= angle <= hi:
            continue
        if lo <= angle + 2 * math.pi <= hi:
            q[i] = angle + 2 * math.pi
        elif lo <= angle - 2 * math.pi <= hi:
            q[i] = angle - 2 * math.pi
        else:
            return False
    return True


def _limit(value: ArrayLike | None, name: str, default: float) -> list[float]:
    """Six joint limits [rad] as floats (±inf allowed for unbounded joints); None gives ``default``."""
    if value is None:
        return [default] * 6
    if type(value) is np.ndarray and value.dtype == np.float64 and value.shape == (6,):
        limit = value.tolist()
        if not any(map(math.isnan, limit)):
            return limit
    try:
        limit = np.asarray(value)
        limit = limit.astype(np.float64) if limit.dtype.kind in "iuf" else None
    except (TypeError, ValueError):
        limit = None
    if limit is None or limit.shape != (6,) or np.isnan(limit).any():
        raise KinematicsError(f"{name} must be 6 joint limits [rad] (±inf for none); got {value!r:.80}")
    return limit.tolist()


def _limits(lower: ArrayLike | None, upper: ArrayLike | None) -> _Limits:
    """``lower`` and ``upper`` (see :func:`_limit`), with ``lower <= upper`` joint by joint, and the joints
    whose limits leave out part of [−π, π], the range of every angle the solvers find (the others need
    no check)."""
    lower, upper = _limit(lower, "lower", -math.inf), _limit(upper, "upper", math.inf)
    inverted = [i for i, (lo, hi) in enumerate(zip(lower, upper, strict=True)) if lo > hi]
    if inverted:
        i = inverted[0]
        raise KinematicsError(
            f"lower must be <= upper for every joint; got lower={lower[i]} > upper={upper[i]} for joint {i + 1}"
        )
    checked = [i for i, (lo, hi) in enumerate(zip(lower, upper, strict=True)) if lo > -math.pi or hi < math.pi]
    return lower, upper, checked


def _tol(tol: float) -> float:
    """The residual tolerance [m, rad]: a finite number > 0."""
    return tol if type(tol) is float and 0.0 < tol < math.inf else check_scalar(tol, "tol", positive=True)


def _pair(angle: float) -> tuple[float, ...]:
    """``(angle, −angle)``, or one of them where they are the same angle (0 or π)."""
    return (angle,) if angle == 0.0 or angle == math.pi else (angle, -angle)


def ur_ik(
    target: ArrayLike,
    arm: str | ArrayLike = "ur5",
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    tol: float = UR_RESIDUAL_TOL,
) -> NDArray[np.float64]:
    """Every joint vector that puts DH frame {6} of a Universal Robots arm at ``target``.

    The branches are shoulder (θ1), wrist (±θ5) and elbow (±θ3): joints 2–4 parallel make joints 2–3 a
    planar 2R problem (chapter Eqs. 3.170–3.184). Each solution is checked by forward kinematics
    (:func:`ur_fk`). At a wrist singularity (sin θ5 = 0) only θ4 + θ6 is determined and θ6 = 0 is returned.
    For many targets, :func:`ur_ik_batch` is vectorised.

    Parameters
    ----------
    target : array_like, shape (4, 4)
        Pose of frame {6} in DH frame {0} (for example-robot-data's ``ur5``: of ``tool0`` in ``base``).
    arm : str or array_like, default "ur5"
        A name in ``UR_PARAMETERS`` or ``(d1, a2, a3, d4, d5, d6)`` [m].
    lower, upper : array_like, shape (6,), optional
        Joint limits [rad] (±inf for none): each angle is moved by ±2π into them, and a solution that cannot
        be is dropped.
    tol : float, default 1e-9
        Largest entry of ``|ΔH|`` of a kept solution (``UR_RESIDUAL_TOL``).

    Returns
    -------
    ndarray, shape (k, 6)
        The solutions [rad], ``k <= 8``, angles in (−π, π] where no limit moves them; ``(0, 6)`` for an
        unreachable target.

    Raises
    ------
    KinematicsError
        If ``target`` is not a homogeneous transform, ``arm`` is unknown, the limits are invalid or inverted,
        or ``tol`` is not > 0.
    """
    d1, a2, a3, d4, d5, d6 = params = _ur_parameters(arm)
    tol = _tol(tol)
    limits = _limits(lower, upper) if lower is not None or upper is not None else None
    T = _pose_entries(target)
    nx, ox, ax, px, ny, oy, ay, py, nz, oz, az, pz = T
    solutions: list[float] = []  # flat, 6 per solution
    # θ1: the wrist centre P5 = P6 − d6 ẑ6 lies at distance d4 from the plane of joints 2–4, P5 · ẑ1 = d4
    wx, wy = px - d6 * ax, py - d6 * ay
    rho = math.hypot(wx, wy)
    if rho < abs(d4):
        return np.empty((0, 6))
    psi = math.atan2(wy, wx) + math.pi / 2
    for spread in _pair(math.acos(d4 / rho)):
        t1 = wrap(psi + spread)
        s1, c1 = sin(t1), cos(t1)
        # θ5: the tool's offset along ẑ1 is P6 · ẑ1 = d4 + d6 cos θ5
        c5 = (px * s1 - py * c1 - d4) / d6
        if abs(c5) > 1.0 + 1e-12:
            continue
        # ẑ1 in tool axes is (s5 c6, −s5 s6, c5): |s5| from its first two entries, accurate near s5 = 0
        zx, zy = s1 * nx - c1 * ny, s1 * ox - c1 * oy
        c5 = min(1.0, max(-1.0, c5))
        for t5 in _pair(math.atan2(math.hypot(zx, zy), c5)):
            s5 = sin(t5)
            if abs(s5) < 1e-12:
                t6 = 0.0  # wrist singularity: joints 4 and 6 line up, θ6 is free
            else:
                t6 = math.atan2(-zy, zx) if s5 > 0.0 else math.atan2(zy, -zx)
            c5, c6, s6 = cos(t5), cos(t6), sin(t6)
            # θ234 from x̂4 = R06 R46ᵀ x̂, which is (cos θ234, sin θ234, 0) in frame {1}
            vx = c5 * c6 * nx - c5 * s6 * ox - s5 * ax
            vy = c5 * c6 * ny - c5 * s6 * oy - s5 * ay
            C, S = c1 * vx + s1 * vy, c5 * c6 * nz - c5 * s6 * oz - s5 * az
            t234 = math.atan2(S, C)
            # joints 2–3: a planar 2R arm (links a2, a3) reaching the origin of frame {4}, seen in frame {1}
            X = c1 * px + s1 * py + d6 * s5 * C - d5 * S
            Y = pz - d1 + d6 * s5 * S + d5 * C
            # 1 ± c3 (Eq. 3.170) as products of distances to the circles of the 2R annulus, as in planar_2r_ik
            one_plus, one_minus = elbow_factors(abs(a2), abs(a3), math.hypot(X, Y))
            if one_plus < -1e-12 or one_minus < -1e-12:
                continue
            c3 = elbow_cosine(one_plus, one_minus)
            for t3 in _pair(math.atan2(math.sqrt(max(0.0, one_plus * one_minus)), c3)):
                c3, s3 = cos(t3), sin(t3)
                t2 = wrap(math.atan2(Y, X) - math.atan2(a3 * s3, a2 + a3 * c3))
                t4 = wrap(t234 - t2 - t3)
                H = _fk_entries(c1, s1, cos(t2), sin(t2), c3, s3, cos(t4), sin(t4), c5, s5, c6, s6, params)
                if max(map(abs, map(sub, H, T))) > tol:  # verified by forward kinematics
                    continue
                q = [t1, t2, t3, t4, t5, t6]
                if limits is None or _into_limits(q, *limits):
                    solutions += q
    return np.fromiter(solutions, np.float64, len(solutions)).reshape(-1, 6)


def ur_ik_batch(
    targets: ArrayLike,
    arm: str | ArrayLike = "ur5",
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    tol: float = UR_RESIDUAL_TOL,
) -> NDArray[np.float64]:
    """Every branch of :func:`ur_ik` for many targets at once, vectorised.

    Row ``8·n + b`` of the flattened result is branch b (shoulder θ1, wrist ±θ5, elbow ±θ3, in the order of
    :func:`ur_ik`) for target n. Unlike :func:`ur_ik`, branches that coincide (at the boundary of a
    branch's range) are not merged.

    Parameters
    ----------
    targets : array_like, shape (N, 4, 4)
        Poses of frame {6} in DH frame {0}.
    arm : str or array_like, default "ur5"
        A name in ``UR_PARAMETERS`` or ``(d1, a2, a3, d4, d5, d6)`` [m].
    lower, upper : array_like, shape (6,), optional
        Joint limits [rad], as for :func:`ur_ik`.
    tol : float, default 1e-9
        Residual tolerance, as for :func:`ur_ik`.

    Returns
    -------
    ndarray, shape (N, 8, 6)
        The branches [rad]; NaN where a branch has no solution, misses the target by more than ``tol`` or
        cannot be brought into the limits.

    Raises
    ------
    KinematicsError
        As :func:`ur_ik`.
    """
    params = _ur_parameters(arm)
    tol = _tol(tol)
    limits = _limits(lower, upper) if lower is not None or upper is not None else None
    T = check_transform(targets, "targets", ROTATION_TOL).reshape(-1, 4, 4)
    result = np.empty((len(T), 8, 6))
    for part in chunks(len(T), CHUNK // 8):  # 8 branches per target
        result[part] = _ur_ik_arrays(T[part], params, tol, limits)
    return result


def _ur_ik_arrays(
    T: NDArray[np.float64], params: tuple[float, ...], tol: float, limits: _Limits | None
) -> NDArray[np.float64]:
    """The body of :func:`ur_ik_batch` for targets ``T`` (n, 4, 4), already checked: (n, 8, 6)."""
    d1, a2, a3, d4, d5, d6 = params
    n = len(T)
    E = np.ascontiguousarray(T[:, :3, :].reshape(n, 12).T)  # (12, n): the targets' top rows, entry by entry
    nx, ox, ax, px, ny, oy, ay, py, nz, oz, az, pz = E
    # The steps of ur_ik on arrays shaped (2, 1, 1, n), (2, 2, 1, n) and (2, 2, 2, n): an axis per branch
    # choice (θ1, ±θ5, ±θ3), each quantity computed at the coarsest shape it depends on.
    wrist, elbow = np.array([1.0, -1.0])[:, None, None], np.array([1.0, -1.0])[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):  # NaN marks a branch without a solution
        wx, wy = px - d6 * ax, py - d6 * ay
        spread = np.arccos(d4 / np.sqrt(wx * wx + wy * wy))
        psi = np.arctan2(wy, wx) + np.pi / 2
        t1 = wrap_array(np.stack([psi + spread, psi - spread]))[:, None, None]
        c1, s1 = _cos_sin(t1)
        c5 = (px * s1 - py * c1 - d4) / d6
        c5[np.abs(c5) > 1.0 + 1e-12] = np.nan
        np.clip(c5, -1.0, 1.0, out=c5)
        zx, zy = s1 * nx - c1 * ny, s1 * ox - c1 * oy
        t5 = np.arctan2(np.sqrt(zx * zx + zy * zy), c5) * wrist
        c5, s5 = _cos_sin(t5)
        t6 = np.arctan2(-zy * wrist, zx * wrist)  # atan2(−zy, zx) where s5 > 0, atan2(zy, −zx) where s5 < 0
        t6[np.abs(s5) < 1e-12] = 0.0
        c6, s6 = _cos_sin(t6)
        c5c6, c5s6 = c5 * c6, c5 * s6
        S = c5c6 * nz - c5s6 * oz - s5 * az
        C = c1 * (c5c6 * nx - c5s6 * ox - s5 * ax) + s1 * (c5c6 * ny - c5s6 * oy - s5 * ay)
        t234 = np.arctan2(S, C)
        X = c1 * px + s1 * py + d6 * s5 * C - d5 * S
        Y = pz - d1 + d6 * s5 * S + d5 * C
        one_plus, one_minus = elbow_factors(abs(a2), abs(a3), np.sqrt(X * X + Y * Y))
        t3 = np.arctan2(np.sqrt(np.maximum(0.0, one_plus * one_minus)),
                        np.where(one_plus < one_minus, one_plus - 1.0, 1.0 - one_minus))
        t3[(one_plus < -1e-12) | (one_minus < -1e-12)] = np.nan
        c3, s3 = _cos_sin(t3)
        s3 = s3 * elbow  # of ±t3: cos is even, sin odd
        t3 = t3 * elbow
        t2 = wrap_array(np.arctan2(Y, X) - np.arctan2(a3 * s3, a2 + a3 * c3))
        t4 = wrap_array(t234 - t2 - t3)
        H = _fk_entries(c1, s1, *_cos_sin(t2), c3, s3, *_cos_sin(t4), c5, s5, c6, s6, params)
    residual = np.abs(H[0] - nx)
    for entry, value in zip(H[1:], E[1:], strict=True):
        np.maximum(residual, np.abs(entry - value), out=residual)
    valid = (residual <= tol).reshape(8, n)  # False where NaN
    result: NDArray[np.float64] = np.empty((n, 2, 2, 2, 6))
    for i, angle in enumerate((t1, t2, t3, t4, t5, t6)):
        result[..., i] = np.moveaxis(angle, -1, 0)  # angle i of branch (θ1, ±θ5, ±θ3) of target k
    result = result.reshape(n, 8, 6)
    Q = result.transpose(2, 1, 0)  # (6, 8, n), a view
    if limits is not None:
        lower, upper, joints = limits
        for i in joints:
            lo, hi, angle = lower[i], upper[i], Q[i]
            angle = np.where(angle < lo, angle + 2 * math.pi, np.where(angle > hi, angle - 2 * math.pi, angle))
            valid &= (angle >= lo) & (angle <= hi)
            Q[i] = angle
    result[~valid.T] = np.nan
    return result


def _cos_sin(angle: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """cos and sin of ``angle`` [rad] from the tangent of its half, τ: ((1 − τ²), 2τ) / (1 + τ²).

    Accurate to a few 1e-16 everywhere (near ±π, τ is large and the quotients tend to −1 and 2/τ);
    one ``np.tan``, which numpy vectorises, costs a fifth of ``np.cos`` plus ``np.sin``.
    """
    tau = np.tan(0.5 * angle)
    tau2 = tau * tau
    scale = 1.0 / (1.0 + tau2)
    return (1.0 - tau2) * scale, (2.0 * scale) * tau
