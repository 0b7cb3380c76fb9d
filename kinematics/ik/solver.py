"""Numerical inverse kinematics: the chapter's iterative loop (§3.9.3, steps 1–5), made robust.

Each start repeats: forward kinematics and the error e between the target g and the current
pose (steps 5 and 2, the increment Δe = β e with the step factor β = ``step``); the Jacobian J
(step 1); Δq from an approximate inverse of J (step 3); q ← q ⊕ Δq (step 4, ``pin.integrate``
in Pinocchio's tangent space, so continuous joints stay on their circles). The approximate
inverses (``method``):

* ``"dls"`` — damped least squares, Levenberg–Marquardt with the damping λ² = w·E of Chan and
  Sugihara (E = ½‖e‖², w = ``damping``): Δq = Jᵀ(JJᵀ + λ²I)⁻¹e, or (JᵀJ + λ²I)⁻¹Jᵀe when J has
  more rows than columns, by a Cholesky factorisation (λ as in ``kinematics.velocity.inverse_velocity``,
  whose ``damping`` is λ itself). Near the target, where λ is negligible
  (‖e‖² < GAUSS_NEWTON_BELOW), the undamped Gauss–Newton step J⁺e is taken instead: as many
  iterations, each cheaper, and quadratic convergence (for a square J by an LU factorisation,
  J⁻¹e, falling back to J⁺e when J is singular).
* ``"pinv"`` — Δq = J⁺e, the Moore–Penrose pseudoinverse (a complete orthogonal decomposition).
* ``"transpose"`` — Δq = αJᵀe with Buss's step α = ⟨e, JJᵀe⟩ / ⟨JJᵀe, JJᵀe⟩, the length that
  minimises ‖e − αJJᵀe‖ along the transpose direction.

Errors. A full pose uses e = log6(H⁻¹G), the twist that carries the current pose H to the
target G, in the frame's own axes, with the LOCAL Jacobian. A position-only or axis-masked
target uses world axes, e = [p_G − p, log3(R_G Rᵀ)] with the world Jacobian
(``LOCAL_WORLD_ALIGNED``), keeping the rows of ``mask`` = [x y z rx ry rz]. The reported errors
are exact: ``position_error`` = ‖p_G − p‖ [m], ``orientation_error`` = the angle of R_G Rᵀ
[rad] (over the masked components when a mask is given; 0 when no rotation is constrained).

Robustness. A start ends when both errors are within tolerance, after ``max_iter`` steps, or
when it stalls (‖e‖ has not dropped by 10 % within ``patience`` steps); up to ``restarts``
further starts follow. With ``respect_limits`` every iterate is projected onto the joint
limits — a revolute angle outside them moves by whole turns if that brings it inside (the same
pose), otherwise it is clamped — so no returned q violates a limit. A joint already at a stop
that the step pushes further out is held there, and the step is solved again without its column
(an active set, after the clamping loop of Baerlocher and Boulic, 2004): projection alone would
leave the descent at a linear rate whenever a solution lies at a stop. (Joints whose limits span a
full turn only ever need whole turns, which leave the pose alone; they are projected once, when
a start ends.)

Starts. The first is ``q0`` (projected onto the limits, with a note, if it lies outside). Without
``q0`` it is the entry of a seed table (:mod:`kinematics.ik.seeds`: random configurations
within the limits whose poses and manipulabilities are computed once per robot and frame, in the
robot's cache) nearest
the target, well-conditioned entries preferred; the table's next entry comes next, then fresh
random configurations from ``rng`` (uniform within the limits; unbounded angles in [−π, π],
unbounded lengths in [−1, 1] m).

Several solutions. A start from ``q0`` that converges is returned as it is: the descent from
``q0`` stays on ``q0``'s branch when it can. ``solutions=k`` keeps starting until k solutions are
found and returns the one nearest ``q0`` (Euclidean in joint space; continuous angles are taken
the short way round and returned within π of ``q0``).

Self-collision. With ``collision_free=True`` a converged start whose configuration puts the robot
through itself (``robot.in_collision``, :mod:`kinematics.ik.collision`) is no solution: the solver
starts again from the next seed, and reports failure, with the colliding solution it found, if
every solution within ``restarts`` collides.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Mapping
from math import ceil, hypot, inf, pi, sqrt
from operator import gt, lt
from typing import NamedTuple

import eigenpy
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from pinocchio import computeFrameJacobian, forwardKinematics, integrate, log3, log6, updateFramePlacement

from ..errors import KinematicsError
from ..validation import check_array, check_choice, check_count, check_flag, check_rng, check_scalar, check_transform
from .collision import check_collision_free, collides
from .nearest import analytic_ik
from .protocols import IKRobot
from .result import IKResult
from .seeds import SeedTable

METHODS = ("dls", "pinv", "transpose")
"""The numerical methods; ``"analytic"`` is also accepted (see :func:`solve_ik`)."""
MAX_ITER = {"dls": 100, "pinv": 100, "transpose": 5000}
"""Default step limit per start."""
RESTARTS = 100
"""Default number of starts after the first."""
PATIENCE = {"dls": 6, "pinv": 6, "transpose": 200}
"""Default number of steps without a 10 % drop of ‖e‖ after which a start is abandoned."""
PROGRESS = 0.81
"""A start progresses while ‖e‖² falls below this fraction of its best value (‖e‖ by 10 %)."""
DAMPING = 0.1
"""Default w of the damped-least-squares damping λ² = w·½‖e‖²."""
MIN_DAMPING = 1e-12
"""Floor on λ²: keeps JJᵀ + λ²I positive definite at an exactly singular configuration."""
GAUSS_NEWTON_BELOW = {"dls": 0.1, "pinv": inf, "transpose": -inf}
"""Per method, the ‖e‖² below which a step is the undamped Gauss–Newton J⁺e: "dls" near the target
(measured: as many iterations as damped steps, which cost more each; the damping matters far away),
"pinv" always, "transpose" never."""
PINV_RCOND = 1e-6
"""Pivots below this fraction of the largest count as zero in J⁺e."""
LU_STEP_LIMIT = 1e6
"""[rad² or m²] A Gauss–Newton step J⁻¹e of a square J (by LU) longer than this, or not finite, is
taken by J⁺e instead: J was (nearly) singular."""
SEED_TABLE_SIZE = 16000
"""Configurations in the seed table of each robot and frame (built on the first solve, ~45 ms)."""
SEED_WINDOW = 1000
"""Entries of the seed table scanned per search (see :class:`~kinematics.ik.seeds.SeedTable`)."""
SEED_LENGTH = 0.3
"""[m] Weight of orientation against position in the seed-table distance."""
SEED_CONDITIONING = 0.004
"""[m²] Weight w of an entry's −w·ln(manipulability) in the seed-table distance: prefers well-conditioned seeds."""
SEED_TABLE_RNG = 20240615
"""Seed of the generator that draws the seed table, so that solves are reproducible."""
TABLE_STARTS = 2
"""Starts taken from the seed table before random ones; ``q0`` counts as one."""
FAR_TARGET = 1e15
"""[m] A target position farther from the origin than this is solved for in its direction at this distance
(squares of 1e200 overflow, and the seed table holds float32), and its errors measured against the real one."""
_TWO_PI = 2.0 * pi
_POSE_MASK = (True,) * 6
_POSITION_MASK = (True, True, True, False, False, False)

Callback = Callable[[NDArray[np.float64], float, float], object]
"""``callback(q, position_error, orientation_error)``: sees every iterate, in user coordinates."""


class PoseGoal(NamedTuple):
    """A full-pose goal: the error is ``e = log6(H⁻¹G)`` in the frame's own axes, with the LOCAL Jacobian.

    Parameters
    ----------
    target : pinocchio.SE3
        The target pose G, in the world.
    """

    target: pin.SE3


class MaskedGoal(NamedTuple):
    """A position goal, or a pose with some axes free: the error is taken in world axes.

    The error ``[p_G − p, log3(R_G Rᵀ)]`` is kept on ``rows``, with the world Jacobian.

    Parameters
    ----------
    position : ndarray, shape (3,)
        The target position ``p_G`` [m], in the world.
    rotation : ndarray, shape (3, 3), or None
        The target orientation ``R_G``; None for a position-only target.
    rows : list of int
        Indices into ``[x, y, z, rx, ry, rz]`` of the constrained components.
    split : int
        ``rows[:split]`` are position rows, the rest rotation rows.
    """

    position: NDArray[np.float64]
    rotation: NDArray[np.float64] | None
    rows: list[int]
    split: int


class Settings(NamedTuple):
    """How each start descends; :func:`solve_ik` explains each setting.

    A named tuple: a solve makes one, and builds it in a fraction of a dataclass's time.

    Parameters
    ----------
    method : {"dls", "pinv", "transpose"}
        The approximate inverse of J (step 3 of §3.9.3).
    tol_position : float
        Tolerance [m] on the position error.
    tol_orientation : float
        Tolerance [rad] on the orientation error.
    step : float
        The step factor β in (0, 1].
    damping : float
        The weight w of the damping λ² = w·½‖e‖² (``"dls"``).
    patience : int
        Steps without a 10 % drop of ‖e‖ after which a start is abandoned.
    limits : bool
        Whether iterates are projected onto the joint limits.
    callback : callable or None
        ``callback(q, position_error, orientation_error)``, called on every iterate.
    collision_free : bool
        Converged starts in self-collision count as failed (see the module docstring).
    check_below : float
        ‖e‖² below which the exact errors are compared with the tolerances: ``tol_position² + tol_orientation²``.
    gauss_newton_below : float
        ‖e‖² below which a step is J⁺e (:data:`GAUSS_NEWTON_BELOW` of the method).
    """

    method: str
    tol_position: float
    tol_orientation: float
    step: float
    damping: float
    patience: int
    limits: bool
    callback: Callback | None
    collision_free: bool
    """Converged starts in self-collision count as failed (see the module docstring)."""
    check_below: float
    """‖e‖² below which the exact errors are worth comparing with the tolerances: tol_position² + tol_orientation²."""
    gauss_newton_below: float
    """‖e‖² below which a step is J⁺e (:data:`GAUSS_NEWTON_BELOW` of the method)."""


class Chain:
    """What all solves for one robot and frame share, read-only: limits in Pinocchio's q and the seed table.

    Built once per robot and frame and kept in the robot's cache (:meth:`~kinematics.Robot.cache`).

    Parameters
    ----------
    robot : Robot
        The robot.
    fid : int
        Pinocchio frame index of the frame solved for.

    Raises
    ------
    KinematicsError
        If no joint moves the frame (its pose is the same at every q).
    """

    def __init__(self, robot: IKRobot, fid: int) -> None:
        self.robot, self.model, self.fid = robot, robot.model, fid
        coordinates = robot.coordinates
        self.same_q = all(joint.kind in ("revolute", "prismatic") for joint in coordinates.joints)
        nq = self.model.nq
        lower, upper, angular = np.full(nq, -inf), np.full(nq, inf), np.zeros(nq, dtype=bool)
        self.continuous = np.zeros(robot.dof, dtype=bool)
        """User coordinates that are unbounded angles (continuous joints, planar θ)."""
        for joint in coordinates.joints:
            u, i = joint.idx_user, joint.idx_q
            bounded = {"revolute": 1, "prismatic": 1, "planar": 2, "free": 3}.get(joint.kind, 0)  # leading q entries
            lower[i:i + bounded] = coordinates.lower[u:u + bounded]
            upper[i:i + bounded] = coordinates.upper[u:u + bounded]
            angular[i] = joint.kind == "revolute"
            if joint.kind in ("continuous", "planar"):
                self.continuous[u + joint.size - 1] = True
        self.lower, self.upper, self.angular = lower.tolist(), upper.tolist(), angular.tolist()
        # A revolute joint whose limits span a full turn never needs clamping: whole turns bring any
        # angle inside, with the same pose, so checking it once at the end of a start suffices.
        turnable = angular & (upper - lower >= _TWO_PI)
        self.clamped = bool((np.isfinite(lower) | np.isfinite(upper))[~turnable].any())
        self.stops = [(joint.idx_q, joint.idx_v) for joint in coordinates.joints
                      if joint.kind in ("revolute", "prismatic") and not turnable[joint.idx_q]
                      and (np.isfinite(lower[joint.idx_q]) or np.isfinite(upper[joint.idx_q]))]
        """(q index, v index) of the joints that a step can push against a stop."""
        revolute = {joint.idx_user for joint in coordinates.joints if joint.kind == "revolute"}
        low, high = coordinates.lower.tolist(), coordinates.upper.tolist()
        self.turns = [(u, low[u], high[u]) for u in range(robot.dof)
                      if self.continuous[u] or (u in revolute and high[u] - low[u] >= _TWO_PI)]
        """(user index, lower, upper) of the angles that whole turns move within their limits: continuous
        joints, planar θ, revolute joints whose limits are a turn or more apart."""
        support = list(self.model.supports[self.model.frames[fid].parentJoint])[1:]  # joint ids, root first
        moving = {joint.idx_user + k for joint in (coordinates.joints[j - 1] for j in support)
                  for k in range(joint.size)}
        self.off_chain = np.array([u for u in range(robot.dof) if u not in moving], dtype=np.intp)
        """User indices of the coordinates that do not move the frame (fingers, other limbs)."""
        self.user_lower, self.user_upper = coordinates.lower.copy(), coordinates.upper.copy()
        self.hold = np.clip(0.0, self.user_lower, self.user_upper)
        """Where the coordinates off the chain stay without q0: the value within their limits nearest 0."""
        if len(self.off_chain) == robot.dof:
            raise KinematicsError(
                f"no joint moves {self.model.frames[fid].name!r}: its pose is the same at every q, so IK has nothing "
                f"to solve; give a frame on a moving link (robot.ee_frame is {robot.ee_frame!r})"
            )
        self.limited = bool(np.isfinite(lower).any() or np.isfinite(upper).any())
        self._seed_table: SeedTable | None = None
        self._local = threading.local()  # .work: each thread's Workspace (the chain itself is read-only, shared)

    def to_pin(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """User coordinates to Pinocchio's configuration.

        Parameters
        ----------
        q : ndarray, shape (dof,)
            Joint coordinates [rad or m].

        Returns
        -------
        ndarray, shape (nq,)
            Pinocchio's q (a copy).
        """
        return q.copy() if self.same_q else self.robot.coordinates.to_pinocchio(q)

    def to_user(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pinocchio's configuration to user coordinates.

        Parameters
        ----------
        q : ndarray, shape (nq,)
            Pinocchio's q.

        Returns
        -------
        ndarray, shape (dof,)
            Joint coordinates [rad or m] (a copy).
        """
        return q.copy() if self.same_q else self.robot.coordinates.from_pinocchio(q)

    def outside(self, q: NDArray[np.float64]) -> bool:
        """Whether a Pinocchio configuration violates a joint limit.

        Parameters
        ----------
        q : ndarray, shape (nq,)
            Pinocchio's q.

        Returns
        -------
        bool
            True when an entry lies outside its limits.
        """
        values = q.tolist()
        return any(map(gt, values, self.upper)) or any(map(lt, values, self.lower))

    def project(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """A Pinocchio configuration moved into the joint limits.

        A revolute angle outside its limits moves by whole turns if that brings it inside (the same pose),
        otherwise every entry outside is clamped.

        Parameters
        ----------
        q : ndarray, shape (nq,)
            Pinocchio's q.

        Returns
        -------
        ndarray, shape (nq,)
            The projected configuration (a new array).
        """
        values = q.tolist()
        for k, (value, low, high, angular) in enumerate(zip(values, self.lower, self.upper, self.angular, strict=True)):
            if low <= value <= high:
                continue
            if angular:
                turns = -ceil((value - high) / _TWO_PI) if value > high else ceil((low - value) / _TWO_PI)
                if low <= value + turns * _TWO_PI <= high:
                    values[k] = value + turns * _TWO_PI
                    continue
            values[k] = high if value > high else low
        return np.array(values)

    @property
    def seed_table(self) -> SeedTable:
        """The table of seeds, drawn on first use (reproducibly, from SEED_TABLE_RNG)."""
        if self._seed_table is None:  # two threads may both build it: the same table, one kept
            Q = self.robot.coordinates.sample(np.random.default_rng(SEED_TABLE_RNG), SEED_TABLE_SIZE)
            self._seed_table = SeedTable(self.robot, self.fid, Q, SEED_LENGTH, SEED_WINDOW, SEED_CONDITIONING)
        return self._seed_table


class Workspace:
    """What one thread writes while it solves for a robot: its Pinocchio ``data`` and reusable linear solvers.

    No allocation per step; one per thread and robot (:meth:`~kinematics.Robot.thread_cache`).

    Parameters
    ----------
    robot : Robot
        The robot; ``robot.data`` is this thread's Pinocchio data.
    """

    def __init__(self, robot: IKRobot) -> None:
        self.data = robot.data
        nv = robot.model.nv
        self.cod = eigenpy.CompleteOrthogonalDecomposition(6, nv)
        self.cod.setThreshold(PINV_RCOND)
        self.llt, self.lu = eigenpy.LLT(6), eigenpy.PartialPivLU(6)


def chain(robot: IKRobot, fid: int) -> Chain:
    """The robot's IK chain of one frame, from the robot's cache.

    Parameters
    ----------
    robot : Robot
        The robot.
    fid : int
        Pinocchio frame index.

    Returns
    -------
    Chain
        The shared chain, built on first use.
    """
    return robot.cache(("ik", fid), Chain, robot, fid)


# -- argument checks: fast paths for the usual types, the package's validators for the rest ---------
def _check_target(target: ArrayLike) -> tuple[NDArray[np.float64], bool]:
    """(array, is_pose): a 4×4 homogeneous transform or a 3-vector position."""
    if type(target) is np.ndarray and target.shape == (4, 4):
        return check_transform(target, "target"), True
    shape: tuple[int, ...] | str | None
    try:
        shape = None if isinstance(target, (str, bytes)) else np.shape(target)
    except ValueError:  # a ragged nested list has no shape
        shape = "ragged"
    if shape == (4, 4):
        return check_transform(target, "target"), True
    if shape == (3,):
        return check_array(target, "target", (3,), batch=False), False
    raise KinematicsError(f"target must be a 4×4 homogeneous transform or a 3-vector position; got shape {shape}")


def _positive(value: float, name: str) -> float:
    if type(value) is float and 0.0 < value < inf:
        return value
    return check_scalar(value, name, positive=True)


def _check_mask(mask: ArrayLike | None, pose: bool) -> tuple[bool, ...]:
    if mask is None:
        return _POSE_MASK if pose else _POSITION_MASK
    values = np.asarray(mask, dtype=object)
    if values.shape != (6,) or not all(
        isinstance(v, (bool, np.bool_, int, np.integer)) and v in (0, 1) for v in values
    ):
        raise KinematicsError(f"mask must be 6 booleans [x, y, z, rx, ry, rz]; got {mask!r:.80}")
    mask = tuple(bool(v) for v in values)
    if not any(mask):
        raise KinematicsError("mask must constrain at least one axis; got all False")
    if not pose and any(mask[3:]):
        raise KinematicsError(f"mask constrains rotation axes {mask[3:]} but the target is a position (3-vector)")
    return mask


# robot is the self of the method Robot.ik: the docstring documents the parameters after it
def solve_ik(robot: IKRobot, target: ArrayLike, frame: str | None = None, q0: ArrayLike | None = None,
             method: str = "dls", tol: float = 1e-6, max_iter: int | None = None, restarts: int | None = None,
             respect_limits: bool = True, rng: int | np.random.Generator | None = None, *,
             orientation_tol: float | None = None, mask: ArrayLike | None = None, step: float = 1.0,
             damping: float | None = None, patience: int | None = None, solutions: int = 1,
             callback: Callback | None = None, fixed: Mapping[str, float] | None = None,
             collision_free: bool = False) -> IKResult:  # numpydoc ignore=PR01
    """Joint coordinates that put ``frame`` (default ``robot.ee_frame``) at ``target``.

    Bound as ``robot.ik(target, frame=None, q0=None, method="dls", tol=1e-6, ...)``. The chapter's iterative
    loop (§3.9.3, steps 1–5, with an approximate inverse of J in place of the ``J⁻¹`` of Eq. 3.223), made
    robust by restarts, limits and a seed table; the module docstring gives the algorithm. An unreachable
    target gives ``success=False`` and a message, never an exception.

    Parameters
    ----------
    target : array_like, shape (4, 4) or (3,)
        A homogeneous transform (seed Eq. 3.133) of the frame in the world, or a position [m] alone.
    frame : str, optional
        The frame solved for; None is ``robot.ee_frame``.
    q0 : array_like, shape (dof,), optional
        The first start [rad or m]; without it, the nearest entry of the seed table.
    method : {"dls", "pinv", "transpose", "analytic"}, default "dls"
        The approximate inverse of J: damped least squares, the pseudoinverse J⁺ or Buss's scaled transpose
        Jᵀ; ``"analytic"`` returns the analytic branch nearest ``q0``
        (``kinematics.ik.nearest.analytic_ik``), and the numerical keywords do not apply.
    tol : float, default 1e-6
        Tolerance [m] on the position error and, unless ``orientation_tol`` is given, [rad] on the orientation
        error (the angle of the remaining rotation).
    max_iter : int, optional
        Steps per start; None is the method's ``MAX_ITER`` (100 for "dls" and "pinv", 5000 for "transpose").
    restarts : int, optional
        Starts after the first; None is ``RESTARTS`` (100).
    respect_limits : bool, default True
        Project every iterate onto the joint limits, so that no returned q violates one.
    rng : int or numpy.random.Generator, optional
        Draws the random starts (after the seed table's); an int seeds a new generator, None draws fresh ones
        (a target that needs them may then get another answer on each call).
    orientation_tol : float, optional
        Tolerance [rad] on the orientation error; None is ``tol``.
    mask : array_like of 6 bool, optional
        ``[x, y, z, rx, ry, rz]``: the constrained world axes (a position target constrains x, y, z).
    step : float, default 1.0
        The step factor β in (0, 1] of step 2 that scales each increment.
    damping : float, optional
        The weight w in the damping λ² = w·½‖e‖² of ``"dls"``; None is ``DAMPING`` (0.1).
    patience : int, optional
        Steps without a 10 % drop of ‖e‖ after which a start is abandoned; None is the method's ``PATIENCE``
        (6 for "dls" and "pinv", 200 for "transpose").
    solutions : int, default 1
        How many solutions to collect: k > 1 collects k and returns the one nearest ``q0`` (needs ``q0``).
    callback : callable, optional
        ``callback(q, position_error, orientation_error)``, called with every iterate in user coordinates.
    fixed : dict of str to float, optional
        ``{joint name: value}`` holding joints of a redundant arm, for ``method="analytic"`` only.
    collision_free : bool, default False
        Reject solutions in self-collision and start again; ``IKResult.in_collision`` reports the returned q's.

    Returns
    -------
    IKResult
        ``q`` (dof,), ``success``, ``iterations`` over all starts, ``position_error`` [m],
        ``orientation_error`` [rad], ``message`` and ``in_collision``. In ``q``, an angle that whole turns move
        within its limits (continuous joints, revolute joints with limits a turn apart) is the value nearest
        ``q0`` (nearest 0 without), and coordinates that do not move ``frame`` (fingers) keep ``q0``'s values
        (the values within their limits nearest 0 without).

    Raises
    ------
    KinematicsError
        If ``target`` is not a 4×4 homogeneous transform or a 3-vector, ``frame`` is unknown, ``q0`` is not
        ``dof`` finite numbers, ``method`` is not one of the choices, a tolerance, count or ``step`` is out of
        range, ``mask`` is not 6 booleans, ``solutions > 1`` without ``q0``, or ``fixed`` is given to a
        numerical method.
    """
    if method == "analytic":
        tol_p = _positive(tol, "tol")
        return analytic_ik(robot, target, frame, q0, fixed, tol_p, check_collision_free(collision_free),
                           tol_p if orientation_tol is None else _positive(orientation_tol, "orientation_tol"))
    if fixed is not None:
        raise KinematicsError("fixed applies to method='analytic' only (robot.ik_batch takes it for every method); got "
                              f"fixed={fixed!r:.80}")
    fid = robot.frame_id(frame)
    target, pose = _check_target(target)
    if type(method) is not str or method not in METHODS:
        check_choice(method, "method", (*METHODS, "analytic"))
    tol_p = _positive(tol, "tol")
    tol_o = tol_p if orientation_tol is None else _positive(orientation_tol, "orientation_tol")
    if type(step) not in (float, int) or step != 1.0:
        step = _positive(step, "step")
        if step > 1.0:
            raise KinematicsError(f"step must be in (0, 1]; got {step}")
    damping = DAMPING if damping is None else check_scalar(damping, "damping", nonnegative=True)
    max_iter = MAX_ITER[method] if max_iter is None else check_count(max_iter, "max_iter", 1)
    restarts = RESTARTS if restarts is None else check_count(restarts, "restarts", 0)
    patience = PATIENCE[method] if patience is None else check_count(patience, "patience", 1)
    if type(solutions) is not int or solutions != 1:
        solutions = check_count(solutions, "solutions", 1)
    respect_limits = check_flag(respect_limits, "respect_limits")
    if callback is not None and not callable(callback):
        raise KinematicsError(f"callback must be callable or None; got {callback!r:.80}")
    if q0 is not None:
        q0 = robot.check_q(q0, "q0").copy()
    elif solutions > 1:
        raise KinematicsError("solutions > 1 asks for the solution nearest q0; give q0")
    if rng is not None and not isinstance(rng, np.random.Generator):
        rng = check_rng(rng)
    if mask is not None or not pose:
        mask = _check_mask(mask, pose)
        pose = mask == _POSE_MASK

    ik_chain = chain(robot, fid)
    far, given = _distance(target), target
    if far > FAR_TARGET:  # solve towards it at FAR_TARGET, where every square stays finite; report the true errors
        target = _scaled(given, FAR_TARGET / far)
    goal = PoseGoal(pin.SE3(target)) if pose else _goal(target, pose, mask)
    settings = Settings(method, tol_p, tol_o, step, damping, patience, ik_chain.limited and bool(respect_limits),
                        callback, collision_free is not False and check_collision_free(collision_free),
                        tol_p * tol_p + tol_o * tol_o, GAUSS_NEWTON_BELOW[method])
    result = _solve(
        ik_chain, goal, settings, target, mask,
        q0,  # type: ignore[arg-type]  # None or check_q's copy (ndarray.copy() is Any to mypy on Python 3.10)
        max_iter, restarts, solutions, rng,
    )
    if far <= FAR_TARGET:
        return result
    errors = _errors(ik_chain, robot.data, _goal(given, pose, mask), ik_chain.to_pin(result.q))
    success = errors[0] <= tol_p and errors[1] <= tol_o
    return IKResult(result.q, success, result.iterations, *errors,
                    f"the target lies {far:.3g} m from the origin: solved towards it at {FAR_TARGET:g} m; "
                    f"position error {errors[0]:.3g} m", result.in_collision)


def _distance(target: NDArray[np.float64]) -> float:
    """[m] The target position's distance from the world origin, without overflow (math.hypot)."""
    if target.shape == (4, 4):
        return hypot(target[0, 3], target[1, 3], target[2, 3])
    return hypot(target[0], target[1], target[2])


def _scaled(target: NDArray[np.float64], factor: float) -> NDArray[np.float64]:
    """A copy of ``target`` (4×4 or a position) with its position scaled by ``factor``."""
    out = target.copy()
    if out.shape == (4, 4):
        out[:3, 3] *= factor
    else:
        out *= factor
    return out


def _goal(target: NDArray[np.float64], pose: bool, mask: tuple[bool, ...] | None) -> PoseGoal | MaskedGoal:
    """The goal of a checked target: a full pose, or a masked target in world axes."""
    if pose:
        return PoseGoal(pin.SE3(target))
    assert mask is not None  # checked whenever the target is not a full pose
    rows = [k for k in range(6) if mask[k]]
    p = target[:3, 3].copy() if target.shape == (4, 4) else target.copy()
    R = target[:3, :3].copy() if target.shape == (4, 4) else None
    return MaskedGoal(p, R, rows, sum(mask[:3]))


def _solve(chain: Chain, goal: PoseGoal | MaskedGoal, settings: Settings, target: NDArray[np.float64],
           mask: tuple[bool, ...] | None, q0: NDArray[np.float64] | None, max_iter: int, restarts: int, solutions: int,
           rng: np.random.Generator | None) -> IKResult:
    limits, note, seeds = settings.limits, "", None
    robot = chain.robot
    try:
        work = chain._local.work
    except AttributeError:  # this thread's first solve on this chain: its own Pinocchio data and solvers
        work = chain._local.work = robot.thread_cache("ik", Workspace, robot)
    if q0 is not None:
        first = chain.to_pin(q0)
        if limits and chain.outside(first):
            first = chain.project(first)
            note = "; q0 was outside the joint limits and was projected onto them"
    off = chain.off_chain  # they stay at q0's values (nearest 0 without): every start is given them
    if len(off):
        base = chain.hold if q0 is None else np.clip(q0, chain.user_lower, chain.user_upper) if limits else q0
    total, found, best = 0, [], None  # best: (‖e‖², q) of the closest failed start
    colliding: list[tuple[NDArray[np.float64], tuple[float, float]]] = []  # converged, in self-collision
    for attempt in range(restarts + 1):
        if attempt == 0 and q0 is not None:
            q = first
        elif attempt < TABLE_STARTS:
            if seeds is None:
                weights = (True, True) if mask is None else (any(mask[:3]), any(mask[3:]))
                seeds = chain.seed_table.seeds(target, *weights)
            q = next(seeds)  # a new array
            if len(off):
                q[off] = base[off]
            if not chain.same_q:
                q = robot.coordinates.to_pinocchio(q)
            if limits and chain.clamped and chain.outside(q):  # its first and last joints were turned
                q = chain.project(q)
        else:
            if rng is None:
                rng = np.random.default_rng()
            q = robot.coordinates.sample(rng, 1)[0]
            if len(off):
                q[off] = base[off]
            q = chain.to_pin(q)
        q, errors, steps, error2 = _descend(chain, work, goal, settings, q, max_iter)
        if limits and chain.outside(q):  # whole turns of full-turn joints: the pose is unchanged
            q = chain.project(q)
        total += steps
        if errors is None:
            if best is None or error2 < best[0]:
                best = (error2, q)
        elif settings.collision_free and collides(robot, chain.to_user(q)):
            colliding.append((q, errors))
        else:
            found.append((q, errors))
            if len(found) >= solutions:
                break

    starts = attempt + 1
    checked = True if settings.collision_free else None  # IKResult.in_collision: True, False, or None (not checked)
    if colliding:
        note += f"; {len(colliding)} solution{'s' if len(colliding) > 1 else ''} in self-collision rejected"
    if colliding and not found:
        q, (position_error, orientation_error) = colliding[0] if q0 is None else _nearest(colliding, q0, chain)
        if q0 is None:
            q = _unwrap(chain.to_user(q), q0, chain)
        message = (f"no collision-free solution after {starts} starts ({total} iterations): every solution found "
                   "puts the robot in self-collision")
        return IKResult(q, False, total, position_error, orientation_error, message + note, checked)
    if found:
        if len(found) == 1:
            q, (position_error, orientation_error) = found[0]
            q = _unwrap(q if chain.same_q else chain.to_user(q), q0, chain)  # q is the solver's own array
            message = (
                f"converged in {total} iteration{'s' if total != 1 else ''} ({starts} start{'s' if starts > 1 else ''})"
            )
        else:
            assert q0 is not None  # several solutions are collected only when q0 is given (see solve_ik)
            q, (position_error, orientation_error) = _nearest(found, q0, chain)
            message = f"converged in {total} iterations ({starts} starts); the nearest to q0 of {len(found)} solutions"
        return IKResult(q, True, total, position_error, orientation_error, message + note, checked and False)
    assert best is not None  # every start failed, and each one set best
    position_error, orientation_error = _errors(chain, work.data, goal, best[1])
    message = (
        f"no solution within tol after {starts} starts ({total} iterations); best position error "
        f"{position_error:.3g} m, orientation error {orientation_error:.3g} rad: the target may be out of reach"
        + (" or beyond the joint limits" if limits else "")
    )
    q = _unwrap(chain.to_user(best[1]), q0, chain)
    return IKResult(q, False, total, position_error, orientation_error, message + note,
                    collides(robot, q) if checked else None)


def _unwrap(q: NDArray[np.float64], q0: NDArray[np.float64] | None, chain: Chain) -> NDArray[np.float64]:
    """The angles of ``chain.turns`` moved by whole turns (the same pose) to the value within their limits
    nearest ``q0`` (nearest 0 without): no answer 2π away from the start, or from 0, that it need not be."""
    if not chain.turns:
        return q
    values, centre, turned = q.tolist(), None if q0 is None else q0.tolist(), False
    for u, lower, upper in chain.turns:
        c = 0.0 if centre is None else centre[u]
        if -pi <= values[u] - c <= pi:  # the usual case: already the nearest
            continue
        w = c + (values[u] - c + pi) % _TWO_PI - pi  # within π of c
        if w < lower:
            w += _TWO_PI * ceil((lower - w) / _TWO_PI)
        elif w > upper:
            w -= _TWO_PI * ceil((w - upper) / _TWO_PI)
        values[u], turned = min(max(w, lower), upper), True  # min/max: a rounding error off a limit
    if turned:
        q[:] = values
    return q


def _nearest(found: list[tuple[NDArray[np.float64], tuple[float, float]]], q0: NDArray[np.float64],
             chain: Chain) -> tuple[NDArray[np.float64], tuple[float, float]]:
    """The solution (user q, errors) nearest ``q0`` among ``found`` (Pinocchio q, errors)."""
    found = [(_unwrap(chain.to_user(q), q0, chain), errors) for q, errors in found]
    return min(found, key=lambda item: float(np.sum(np.square(item[0] - q0))))


def _errors(chain: Chain, data: pin.Data, goal: PoseGoal | MaskedGoal, q: NDArray[np.float64]) -> tuple[float, float]:
    """Exact position [m] and orientation [rad] errors at Pinocchio configuration ``q``."""
    pin.forwardKinematics(chain.model, data, q)
    H = pin.updateFramePlacement(chain.model, data, chain.fid)
    if isinstance(goal, PoseGoal):
        dM = H.actInv(goal.target)
        dp, dr = dM.translation, pin.log3(dM.rotation)
    else:
        rotation = pin.log3(goal.rotation @ H.rotation.T) if goal.rotation is not None else np.zeros(3)
        e = np.concatenate([goal.position - H.translation, rotation])[goal.rows]
        dp, dr = e[:goal.split], e[goal.split:]
    return hypot(*dp.tolist()), hypot(*dr.tolist())  # no overflow for a far target


def _descend(chain: Chain, work: Workspace, goal: PoseGoal | MaskedGoal, settings: Settings, q: NDArray[np.float64],
             max_iter: int) -> tuple[NDArray[np.float64], tuple[float, float] | None, int, float]:
    """One start from Pinocchio configuration ``q``: steps 5, 2, 1, 3, 4 of the chapter, repeated.

    A full pose (:class:`PoseGoal`) and a masked target (:class:`MaskedGoal`) differ only in how the
    error and the Jacobian are formed (see the module docstring). Returns (q, errors, steps taken, ‖e‖²
    at q); errors = (position, orientation) if the start converged, else None.
    """
    model, fid, nv, same_q = chain.model, chain.fid, chain.model.nv, chain.same_q
    tol_p, tol_o, check_below, beta = (
        settings.tol_position, settings.tol_orientation, settings.check_below, settings.step
    )
    patience, callback, gauss_newton = settings.patience, settings.callback, settings.gauss_newton_below
    method, damping = settings.method, settings.damping
    clamp, square, data, lu, cod = settings.limits and chain.clamped, nv == 6, work.data, work.lu, work.cod
    pose = isinstance(goal, PoseGoal)
    if pose:
        target, LOCAL = goal.target, pin.LOCAL  # type: ignore[union-attr]  # pose: goal is a PoseGoal
    else:
        p_target, R_target, rows, split = (
            goal.position, goal.rotation, goal.rows, goal.split  # type: ignore[union-attr]  # not pose: a MaskedGoal
        )
        position_only, all_rows, WORLD = split == len(rows), len(rows) == 6, pin.LOCAL_WORLD_ALIGNED
        world_error = np.empty(6)
    best, stalled = inf, 0
    for steps in range(max_iter + 1):
        if pose:  # steps 5 and 2: forward kinematics and the error twist e = log6(H⁻¹G)
            forwardKinematics(model, data, q)
            dM = updateFramePlacement(model, data, fid).actInv(target)
            e = log6(dM).vector
        else:  # steps 5, 2 and 1 at once: the world Jacobian's pass also updates data.oMi and data.oMf
            J = computeFrameJacobian(model, data, q, fid, WORLD)
            if nv == 1:
                J = J.reshape(6, 1)  # Pinocchio hands a one-column Jacobian back as a vector
            H = updateFramePlacement(model, data, fid)
            if position_only:
                e = (p_target - H.translation)[rows]
                J = J[:3] if split == 3 else J[rows]
            else:
                e = world_error
                e[:3] = p_target - H.translation
                e[3:] = log3(R_target @ H.rotation.T)
                if not all_rows:
                    e, J = e[rows], J[rows]
        e2 = e.dot(e)
        if callback is not None:
            _show(callback, chain, data, goal, q, settings.limits)
        if e2 <= check_below:  # exact errors: dM's translation and log6's rotation part (log3), or the world rows
            dp, dr = (dM.translation, e[3:]) if pose else (e[:split], e[split:])
            errors = (sqrt(dp.dot(dp)), sqrt(dr.dot(dr)))
            if errors[0] <= tol_p and errors[1] <= tol_o:
                return q, errors, steps, e2
        if steps == max_iter:
            break
        if e2 < PROGRESS * best:
            best, stalled = e2, 0
        else:
            stalled += 1
            if stalled >= patience:
                break
        if pose:
            J = computeFrameJacobian(model, data, q, fid, LOCAL)  # step 1 (its own kinematic pass)
            if nv == 1:
                J = J.reshape(6, 1)
        if pose and square and e2 < gauss_newton:  # step 3; an LU is half the price of J⁺ when J is square
            lu.compute(J)
            dq = lu.solve(e)
            if not dq.dot(dq) < LU_STEP_LIMIT:  # J (nearly) singular
                cod.compute(J)
                dq = cod.solve(e)
        else:
            dq = _increment(work, method, damping, J, e, e2, e2 < gauss_newton)
        if beta != 1.0:
            dq *= beta
        step = q + dq if same_q else integrate(model, q, dq)  # step 4, onto the limits
        q = _onto_limits(chain, work, settings, q, step, dq, J, e, e2) if clamp and chain.outside(step) else step
    return q, None, steps, e2


def _onto_limits(chain: Chain, work: Workspace, settings: Settings, q: NDArray[np.float64], step: NDArray[np.float64],
                 dq: NDArray[np.float64], J: NDArray[np.float64], e: NDArray[np.float64],
                 e2: float) -> NDArray[np.float64]:
    """The iterate after ``q`` when ``step`` = q ⊕ dq leaves the limits: joints already at a stop that dq
    pushes further out are held there and Δq is solved again without their columns (see the module
    docstring); what still leaves the limits is projected back."""
    values, rates = q.tolist(), dq.tolist()
    lower, upper = chain.lower, chain.upper
    held = [v for i, v in chain.stops
            if (values[i] <= lower[i] and rates[v] < 0.0) or (values[i] >= upper[i] and rates[v] > 0.0)]
    if held:
        J = J.copy()
        J[:, held] = 0.0
        dq = _increment(work, settings.method, settings.damping, J, e, e2, e2 < settings.gauss_newton_below)
        if settings.step != 1.0:
            dq *= settings.step
        step = q + dq if chain.same_q else integrate(chain.model, q, dq)
    return chain.project(step) if chain.outside(step) else step


def _increment(work: Workspace, method: str, damping: float, J: NDArray[np.float64], e: NDArray[np.float64],
               e2: float, gauss_newton: bool) -> NDArray[np.float64]:
    """Step 3 of the chapter: Δq from an approximate inverse of J, (nv,): J⁺e when ``gauss_newton``, else
    by ``method`` (damping λ² = ``damping``·½‖e‖² for "dls": Jᵀ(JJᵀ + λ²I)⁻¹e)."""
    m, nv = J.shape
    if gauss_newton:
        work.cod.compute(J)
        dq = work.cod.solve(e)
    elif method == "dls":
        lam2 = damping * 0.5 * e2 + MIN_DAMPING  # λ²
        llt = work.llt
        if m <= nv:
            A = J @ J.T
            A.ravel("K")[:: m + 1] += lam2  # the diagonal, a view in either memory order
            llt.compute(A)
            dq = llt.solve(e) @ J
        else:
            A = J.T @ J
            A.ravel("K")[:: nv + 1] += lam2
            llt.compute(A)
            dq = llt.solve(e @ J)
    else:
        g = e @ J
        Jg = J @ g
        Jg2 = Jg.dot(Jg)
        dq = g * (e.dot(Jg) / Jg2) if Jg2 > 0.0 else g
    return np.reshape(dq, nv) if nv == 1 else dq  # eigenpy solves give (1, 1)


def _show(callback: Callback, chain: Chain, data: pin.Data, goal: PoseGoal | MaskedGoal, q: NDArray[np.float64],
          limits: bool) -> None:
    """Hand an iterate to the callback, projected as if every iterate were (whole turns only)."""
    shown = chain.project(q) if limits and chain.outside(q) else q
    callback(chain.to_user(shown), *_errors(chain, data, goal, shown))
