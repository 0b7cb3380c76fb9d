"""The kinematics behind the teach page: one robot, its configuration, and everything the page shows.

:class:`TeachSession` holds the page's state — the configuration ``q``, the frame the panel
reports on, the Jacobian rows it measures — and computes everything the page displays in
Python (the page itself computes nothing): the pose of the frame (seed Eq. 3.133) with its
quaternion (Eq. 3.92) and roll–pitch–yaw angles, the pose of every link for the 3D scene, the
geometric Jacobian (Eq. 3.212) with Yoshikawa's manipulability and its smallest singular value
(over the joints that move the frame: the columns of the others are zero by construction),
and inverse kinematics toward a typed target (§3.8–3.9). It knows no server: :mod:`.teach`
passes it the page's messages and sends back what it answers.

Messages from the page are JSON objects with a ``type`` (and an optional ``seq`` that the answer
echoes)::

    {"type": "set_q", "q": [...]}                 every coordinate, in robot.joint_names order
    {"type": "set_joint", "joint": NAME, "value": V}   one coordinate, V a number or typed text
    {"type": "set_q_text", "text": "0.1 -0.2 ..."}     a pasted joint vector (spaces, commas, brackets)
    {"type": "frame", "frame": NAME}              the frame the read-outs and IK refer to
    {"type": "rows", "rows": "all" | "linear" | "angular"}   the Jacobian rows measured
    {"type": "ik", "position": [x, y, z], "rpy": [r, p, y] or null}   a target; null: position only
    {"type": "ping"}                              answered by {"type": "pong"}

Bad values never raise out of :meth:`TeachSession.handle`: a coordinate outside its limits is
clamped to them, an unbounded angle wrapped into (−π, π], and anything that is not a finite
number (text, NaN, a wrong count) leaves the configuration as it was; in every case the answer
carries a ``notice`` that says what happened.

Scene paths are the viewer's (:mod:`.viewer`); ``frames/ee`` marks the frame the panel reports on
(``robot.ee_frame`` until another is chosen) and ``frames/target`` the last IK target.
"""

from __future__ import annotations

import json
import math
import re
import warnings
from dataclasses import dataclass
from typing import Any, NamedTuple

import meshcat.geometry as g
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import GimbalLockWarning, KinematicsError
from ..robot import Robot
from ..spatial import euler_to_matrix, make_transform, matrix_to_euler, matrix_to_quat, wrap_angle
from ..spatial.euler import LOCK_TOL
from ..validation import check_scalar
from ..velocity import manipulability, task_rows
from .viewer import Viewer

SINGULAR_BELOW = 0.01
"""The page warns of a singularity when the smallest singular value of the Jacobian is below this
(units of the rows measured: m/rad or m/m for velocity rows, 1 for angular ones). About 5 % of random
configurations of the Panda, the UR5 and the PUMA 560 lie below 0.01."""
UNBOUNDED_SPAN = {"S": math.pi, "R": 1.0, "SO3": math.pi}
"""Half-width of the slider of an unbounded coordinate: ±π for angles, ±1 m for lengths."""
MAX_UNBOUNDED = 1e3
"""[m or rad] Unbounded coordinates other than angles are clipped to ±this."""
ROWS = {"all": None, "linear": (0, 1, 2), "angular": (3, 4, 5)}
"""The Jacobian rows the page can measure: all six ``[v, ω]``, the linear ``v`` (a position task), the angular ``ω``."""
NUDGE_LENGTH = 0.01
NUDGE_ANGLE = math.radians(5.0)
"""[m], [rad] What one press of a nudge button adds to the IK target."""
TARGET_COLOR = 0xE69F00
RPY = ("XYZ", "fixed")
"""Roll, pitch, yaw about the fixed x, y, z axes: R = Rz(yaw) Ry(pitch) Rx(roll), as ``kinematics ik --rpy``."""
_SPLIT = re.compile(r"[\s,;\[\]()]+")


@dataclass(frozen=True)
class Slider:
    """One coordinate of ``q`` as the page shows it: its name, unit, limits and configuration-space factor.

    Parameters
    ----------
    name : str
        The coordinate's name, from ``robot.joint_names``.
    unit : str
        ``"rad"`` or ``"m"``.
    lower, upper : float
        The joint limits [rad or m]; ±inf where unbounded.
    factor : str
        The coordinate's factor of the configuration space (chapter §3.6): ``"R"`` (ℝ, a line), ``"S"``
        (𝕊, a circle) or ``"SO3"`` (a coordinate of an orientation).
    """

    name: str
    unit: str
    lower: float
    upper: float
    factor: str

    def range(self, value: float | None = None) -> tuple[float, float]:
        """The slider's ends: the limits, and where a side is unbounded ±π (an angle) or ±1 (a length [m]).

        Parameters
        ----------
        value : float, optional
            A value the range must hold: an end it lies beyond is moved to it.

        Returns
        -------
        tuple of float
            ``(min, max)`` [rad or m].
        """
        span = UNBOUNDED_SPAN[self.factor]
        lo = self.lower if math.isfinite(self.lower) else -span
        hi = self.upper if math.isfinite(self.upper) else span
        if value is not None:
            lo, hi = min(lo, value), max(hi, value)
        return lo, hi

    def admit(self, value: float) -> tuple[float, str | None]:
        """Bring a value into the coordinate's limits, with a note when it was changed.

        Parameters
        ----------
        value : float
            A value of the coordinate [rad or m].

        Returns
        -------
        value : float
            ``value`` clamped into the limits; an angle without limits (factor ``"S"``) wrapped into (−π, π];
            beyond ±``MAX_UNBOUNDED`` (1000) on an unbounded side, clipped to it; else ``value`` as it is.
        note : str or None
            What was clamped or clipped, naming the coordinate; None if nothing was (or if an angle was only
            wrapped: it is the same angle).
        """
        if value < self.lower:
            return self.lower, f"{self.name}: {value:.6g} {self.unit} is below its limit; clamped to {self.lower:.6g}"
        if value > self.upper:
            return self.upper, f"{self.name}: {value:.6g} {self.unit} is above its limit; clamped to {self.upper:.6g}"
        if self.factor == "S" and math.isinf(self.lower) and math.isinf(self.upper):
            return float(wrap_angle(value)), None  # the same angle: no note
        if abs(value) > MAX_UNBOUNDED and (math.isinf(self.lower) or math.isinf(self.upper)):
            clipped = math.copysign(MAX_UNBOUNDED, value)
            return clipped, f"{self.name}: {value:.6g} {self.unit} is too far; clipped to {clipped:g}"
        return value, None


class Answer(NamedTuple):
    """What ``TeachSession.handle`` answers to one message of a page.

    Parameters
    ----------
    reply : dict
        The JSON-ready answer for the page that sent the message.
    changed : bool
        Whether the state every page shows changed: then the other open pages are sent it too.
    """

    reply: dict[str, Any]
    changed: bool


def _number(value: object, what: str) -> float:
    """A finite float from a JSON number or typed text; a KinematicsError naming ``what`` otherwise."""
    if isinstance(value, str):
        text = value.strip()
        try:
            number = float(text)
        except ValueError:
            raise KinematicsError(f"{what} must be a number; got {value!r:.40}") from None
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        number = float(value)
    else:
        raise KinematicsError(f"{what} must be a number; got {json.dumps(value)[:40]}")
    if not math.isfinite(number):
        raise KinematicsError(f"{what} must be a finite number; got {value!r:.40}")
    return number


def _numbers(values: object, count: int, what: str) -> NDArray[np.float64]:
    if not isinstance(values, list) or len(values) != count:
        got = f"{len(values)} values" if isinstance(values, list) else json.dumps(values)[:40]
        raise KinematicsError(f"{what} must be a list of {count} numbers; got {got}")
    return np.array([_number(v, f"{what}[{i}]") for i, v in enumerate(values)])


def _column_major(H: NDArray[np.float64]) -> list[float]:
    """A 4×4 transform as meshcat (and three.js) store it: 16 numbers, column by column."""
    return [float(x) for x in H.T.reshape(-1)]


def _rpy(R: NDArray[np.float64]) -> tuple[NDArray[np.float64], bool]:
    """Roll, pitch, yaw [rad] of ``R`` (:data:`RPY`), and whether they are at gimbal lock (pitch = ±π/2)."""
    locked = math.hypot(R[0, 0], R[1, 0]) <= LOCK_TOL  # cos(pitch): matrix_to_euler's own test for this order
    if not locked:
        return matrix_to_euler(R, *RPY), False
    with warnings.catch_warnings():  # the page says so itself
        warnings.simplefilter("ignore", GimbalLockWarning)
        return matrix_to_euler(R, *RPY), True


class TeachSession:
    """The state of a teach page for ``robot``: configuration ``q``, ``frame``, Jacobian ``rows``, the scene.

    The scene is drawn by a :class:`~kinematics.viewer.Viewer` without a server; ``notice`` says what was
    clamped of the first configuration (or is None).

    Parameters
    ----------
    robot : Robot
        The robot.
    q : array_like, shape (dof,), optional
        The first configuration [rad or m], clamped into the limits; None takes the neutral one, with every
        coordinate outside its limits moved to their middle (to the finite one where only one is).
    singular_below : float, default 0.01
        The smallest singular value of the Jacobian below which the page warns of a singularity (units of the
        rows measured); not negative.
    frame_scale : float, optional
        The length of the triads' axes [m]; None takes the viewer's default (a tenth of the robot's reach,
        2 to 10 cm).

    Raises
    ------
    KinematicsError
        If ``robot`` is not a Robot, ``q`` is not ``robot.dof`` finite numbers, ``singular_below`` is negative
        or ``frame_scale`` not positive.
    URDFError
        If a mesh file of the robot cannot be read (see ``kinematics.viewer.meshes``).
    """

    def __init__(self, robot: Robot, q: ArrayLike | None = None, *, singular_below: float = SINGULAR_BELOW,
                 frame_scale: float | None = None) -> None:
        if not isinstance(robot, Robot):
            raise KinematicsError(f"robot must be a kinematics Robot (kin.load(...)); got {type(robot).__name__}")
        self.robot = robot
        self.singular_below = check_scalar(singular_below, "singular_below", nonnegative=True)
        space = robot.configuration_space()
        units = {"R": "m", "S": "rad", "SO3": "rad"}
        self.sliders = [Slider(name, units[factor], float(lo), float(hi), factor)
                        for name, factor, lo, hi in zip(robot.joint_names, space.factors, robot.lower, robot.upper,
                                                        strict=True)]
        if q is None:
            start, lower, upper = robot.neutral(), robot.lower, robot.upper
            bounded = np.isfinite(lower) & np.isfinite(upper)
            middle = np.clip(start, lower, upper)  # half-bounded: the bound
            middle[bounded] = (lower[bounded] + upper[bounded]) / 2
            self.q, notes = self._admit(np.where((start < lower) | (start > upper), middle, start))
        else:
            self.q, notes = self._admit(robot.check_q(q))
        self.notice = "; ".join(notes) or None
        """What happened to the first configuration (clamped into the limits), or None."""
        self.frame = robot.ee_frame
        self.rows = "all"
        self.target: NDArray[np.float64] | None = None
        self.viewer = Viewer(robot, self.q, serve=False, frame_scale=frame_scale)
        self._collisions = robot.source.kind == "urdf"
        """Whether the page shows self-collision (the robot has URDF collision geometry)."""
        self._add_target()
        self.viewer.show_frames(joints=False)
        self.scene = self.viewer.window.commands()
        """The meshcat commands (msgpack) that build the scene: what a page receives first."""

    def _add_target(self) -> None:
        scale = self.viewer.frame_scale
        assert scale is not None  # set by the viewer
        node = self.viewer.vis["frames"]["target"]
        node["triad"].set_object(g.triad(1.2 * scale))
        node["marker"].set_object(g.Sphere(0.15 * scale),
                                  g.MeshLambertMaterial(color=TARGET_COLOR, opacity=0.7, transparent=True))
        node.set_property("visible", False)

    # -- configurations ----------------------------------------------------------------------
    def _admit(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], list[str]]:
        """``q`` with every coordinate admitted by its slider, and the notes of what was changed."""
        out, notes = np.empty(len(self.sliders)), []
        for i, (slider, value) in enumerate(zip(self.sliders, q, strict=True)):
            out[i], note = slider.admit(float(value))
            if note:
                notes.append(note)
        return out, notes

    def set_q(self, q: ArrayLike) -> list[str]:
        """Move to configuration ``q``, each coordinate brought into its limits by ``Slider.admit``.

        Parameters
        ----------
        q : array_like, shape (dof,)
            The configuration [rad or m].

        Returns
        -------
        list of str
            A note for each coordinate that was clamped or clipped; empty if none was.

        Raises
        ------
        KinematicsError
            If ``q`` is not ``robot.dof`` finite numbers; the configuration is left as it was then.
        """
        self.q, notes = self._admit(self.robot.check_q(q))
        return notes

    def _parse_text(self, text: object) -> NDArray[np.float64]:
        if not isinstance(text, str):
            raise KinematicsError(f"the joint vector must be text; got {json.dumps(text)[:40]}")
        tokens = [t for t in _SPLIT.split(text) if t]
        return _numbers(tokens, self.robot.dof, f"the joint vector ({', '.join(self.robot.joint_names)})")

    # -- what the page shows -----------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        """Everything the page shows at the current configuration, as JSON-ready values.

        Returns
        -------
        dict
            The state, numbers finite and matrices as nested lists: ``type`` (``"state"``), ``q`` and the
            sliders' ``ranges``; the chosen ``frame`` and Jacobian ``rows``; the frame's pose: ``position``
            [m], ``quaternion`` [w, x, y, z], ``rpy`` [rad] (roll, pitch, yaw about the fixed x, y, z axes),
            ``gimbal_lock`` and the 4×4 ``transform``; of the Jacobian's chosen rows over the
            ``jacobian_columns`` joints that move the frame, the ``manipulability``, the smallest singular
            value ``sigma_min`` and whether it is ``singular`` (below ``singular_below``); ``transforms``:
            scene path → 4×4 pose, 16 numbers column by column, of every node; for a robot made from URDF
            (not MJCF), the colliding link pairs (``collisions``) and the visuals to repaint (``paint``); once a target
            was set, the IK ``target``.
        """
        robot, q = self.robot, self.q
        poses = self.viewer._poses(q)
        H = robot.fk(q, self.frame)
        poses["frames/ee"] = H
        J = robot.jacobian(q, self.frame)
        moving = np.any(J != 0.0, axis=0)  # the joints that move the frame: the others' columns are zero (Eq. 3.216)
        J = task_rows(J, ROWS[self.rows])[:, moving]
        sigma = np.linalg.svd(J, compute_uv=False) if J.size else np.zeros(1)
        rpy, locked = _rpy(H[:3, :3])
        state: dict[str, Any] = {
            "type": "state",
            "q": q.tolist(),
            "ranges": [list(s.range(v)) for s, v in zip(self.sliders, q.tolist(), strict=True)],
            "frame": self.frame,
            "rows": self.rows,
            "position": H[:3, 3].tolist(),
            "quaternion": matrix_to_quat(H[:3, :3]).tolist(),
            "rpy": rpy.tolist(),
            "gimbal_lock": locked,
            "transform": H.tolist(),
            "manipulability": float(manipulability(J)) if J.size else 0.0,
            "sigma_min": float(sigma[-1]),
            "singular": bool(J.size and sigma[-1] < self.singular_below),
            "jacobian_columns": int(moving.sum()),
            "transforms": {f"/meshcat/{path}": _column_major(P) for path, P in poses.items()},
        }
        if self._collisions:  # links in self-collision painted red (Viewer.collision_paint: only what changed)
            pairs = self.robot.collision_pairs(q)
            state["collisions"] = [f"{a} – {b}" for a, b, _ in pairs]
            state["paint"] = [{"path": f"/meshcat/{path}", "color": rgba}
                              for path, rgba in self.viewer.collision_paint(pairs)]
        if self.target is not None:
            T = self.target if self.target.shape == (4, 4) else make_transform(None, self.target)
            state["target"] = {"transform": _column_major(T), "position_only": self.target.shape == (3,)}
        return state

    def page_config(self) -> dict[str, Any]:
        """What the page needs before its first state: the joints and their sliders, the frames, the defaults.

        Returns
        -------
        dict
            ``robot`` (its name); ``joints``: for each coordinate its ``name``, ``unit``, ``lower`` and
            ``upper`` (None where unbounded), slider ``range`` and ``value``; ``frames`` (every frame's name)
            and the chosen ``frame``; ``rows`` (the choices of Jacobian rows); ``singular_below``;
            ``position_only`` (True for fewer than 6 degrees of freedom); ``nudge``: the ``length`` [m] and
            ``angle`` [rad] of one nudge of the IK target.
        """
        return {
            "robot": self.robot.name,
            "joints": [{"name": s.name, "unit": s.unit, "lower": s.lower if math.isfinite(s.lower) else None,
                        "upper": s.upper if math.isfinite(s.upper) else None, "range": list(s.range(v)), "value": v}
                       for s, v in zip(self.sliders, self.q.tolist(), strict=True)],
            "frames": self.robot.frame_names,
            "frame": self.frame,
            "rows": list(ROWS),
            "singular_below": self.singular_below,
            "position_only": self.robot.dof < 6,
            "nudge": {"length": NUDGE_LENGTH, "angle": NUDGE_ANGLE},
        }

    # -- messages ----------------------------------------------------------------------------
    def handle(self, text: str | bytes) -> Answer:
        """Answer one message of a page; bad input never raises, the answer says what was wrong.

        Parameters
        ----------
        text : str or bytes
            The message: a JSON object with a ``type`` and an optional integer ``seq`` that the answer echoes
            (the types are listed in the module docstring).

        Returns
        -------
        Answer
            For ``ping``, the reply ``{"type": "pong", "seq": seq}``, unchanged. Otherwise the reply is the
            new ``state()`` with ``seq``, a ``notice`` (what was clamped, the IK outcome, or what was wrong)
            and its ``level`` (``"info"``, ``"warning"`` or ``"error"``), plus ``ik`` (success, errors,
            iterations) for an IK target; it is marked changed unless the message was refused.
        """
        seq = None
        try:
            try:
                message = json.loads(text)
            except (ValueError, UnicodeDecodeError):
                raise KinematicsError("the message is not JSON") from None
            if not isinstance(message, dict):
                raise KinematicsError("the message must be a JSON object")
            seq = message.get("seq")
            if not (seq is None or (isinstance(seq, int) and not isinstance(seq, bool))):
                seq = None
            kind = message.get("type")
            if kind == "ping":
                return Answer({"type": "pong", "seq": seq}, False)
            notes, ik = self._apply(kind, message)
        except KinematicsError as error:
            reply = self.state()
            reply.update(seq=seq, notice=str(error), level="error")
            return Answer(reply, False)
        reply = self.state()
        reply.update(seq=seq, notice="; ".join(notes) or None, level="warning" if notes else "info")
        if ik is not None:
            reply["ik"] = ik
            reply["notice"] = reply["notice"] or ik["message"]
            reply["level"] = "info" if ik["success"] else "warning"
        return Answer(reply, True)

    def _apply(self, kind: object, message: dict[str, Any]) -> tuple[list[str], dict[str, Any] | None]:
        """Carry out one message; the notes of what was clamped and, for ``ik``, the outcome."""
        if kind == "set_q":
            return self.set_q(_numbers(message.get("q"), self.robot.dof, "q")), None
        if kind == "set_joint":
            name = message.get("joint")
            if name not in self.robot.joint_names:
                raise KinematicsError(f"joint must be one of {', '.join(self.robot.joint_names)}; got {name!r:.40}")
            q = self.q.copy()
            q[self.robot.joint_names.index(name)] = _number(message.get("value"), name)
            return self.set_q(q), None
        if kind == "set_q_text":
            return self.set_q(self._parse_text(message.get("text"))), None
        if kind == "frame":
            frame = message.get("frame")
            if frame not in self.robot.frame_names:
                raise KinematicsError(f"frame must be one of the robot's {len(self.robot.frame_names)} frames; "
                                      f"got {frame!r:.40}")
            self.frame = frame
            return [], None
        if kind == "rows":
            rows = message.get("rows")
            if rows not in ROWS:
                raise KinematicsError(f"rows must be one of {', '.join(ROWS)}; got {rows!r:.40}")
            self.rows = rows
            return [], None
        if kind == "ik":
            return self._ik(message)
        raise KinematicsError(f"unknown message type {kind!r:.40}")

    def _ik(self, message: dict[str, Any]) -> tuple[list[str], dict[str, Any]]:
        """Solve for the target from the current configuration; where that start fails, from restarts."""
        position = _numbers(message.get("position"), 3, "the target position")
        rpy = message.get("rpy")
        if rpy is None:
            target = position
        else:
            target = make_transform(euler_to_matrix(_numbers(rpy, 3, "the target roll, pitch, yaw"), *RPY), position)
        self.target = target
        result = self.robot.ik(target, frame=self.frame, q0=self.q, restarts=0)
        restarted = False
        if not result.success:  # the first start of this solve is q again; the best of all its starts is kept
            result = self.robot.ik(target, frame=self.frame, q0=self.q, rng=0)
            restarted = bool(result.success)
        notes = self.set_q(result.q)
        where = "reached" if result.success else "not reached"
        how = " (from a restart: another branch)" if restarted else ""
        errors = f"position error {result.position_error:.3g} m"
        if rpy is not None:
            errors += f", orientation error {result.orientation_error:.3g} rad"
        ik = {"success": bool(result.success), "position_error": float(result.position_error),
              "orientation_error": float(result.orientation_error), "iterations": int(result.iterations),
              "restarted": restarted, "message": f"target {where}{how}: {errors}"}
        return notes, ik
