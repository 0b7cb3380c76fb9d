"""``Robot``: a Pinocchio model queried in user joint coordinates, and ``load``.

Data flows one way: a description (URDF file or text, example-robot-data name, DH
table, ``robots/`` file) → URDF text → hardened parse → Pinocchio model → ``Robot``.
Inputs are one number per degree of freedom (see :mod:`kinematics.configuration`);
outputs are fresh numpy float64 arrays, never views into Pinocchio's data.
"""

from __future__ import annotations

import os
from math import fsum, isfinite
from pathlib import Path

import numpy as np
import pinocchio as pin

from .batch_fk import ChainFK
from .configuration import ConfigurationSpace, Coordinates
from .errors import KinematicsError, URDFError
from .ik import solve_ik
from .meshes import resolve_mesh
from .urdf import build_model, read_urdf
from .validation import check_array, check_choice, check_rng

REFERENCE_FRAMES = {"world": pin.LOCAL_WORLD_ALIGNED, "local": pin.LOCAL}
_forward_kinematics, _frame_placement, _frame_jacobian = pin.forwardKinematics, pin.updateFramePlacement, pin.computeFrameJacobian


class Robot:
    """A kinematic tree loaded into Pinocchio.

    ``robot.model`` and ``robot.data`` are the Pinocchio objects for users who need more;
    every method takes and returns user coordinates ``q`` of length ``robot.dof``.
    """

    def __init__(self, urdf: str, ee_frame: str | None = None, package_dirs=None, urdf_path: Path | None = None, dh=None):
        self.model = build_model(urdf)
        self.dh = dh
        """The :class:`~kinematics.dh.DHTable` this robot was made from, or None."""
        self.data = self.model.createData()
        self.coordinates = Coordinates(self.model)
        self._urdf = urdf
        self._package_dirs = _folders(package_dirs)
        self._urdf_path = urdf_path
        self._frame_ids = _frame_ids(self.model)
        self.ee_frame = self._frame(ee_frame, "ee_frame")[0] if ee_frame else default_ee_frame(self.model)
        self._ee_id = self._frame_ids[self.ee_frame]
        kinds = {joint.kind for joint in self.coordinates.joints}
        self._same_q = kinds <= {"revolute", "prismatic"}  # user q is Pinocchio's q
        self._q_shape = (self.coordinates.dof,)
        self._batch_fk: dict[int, ChainFK] = {}

    @classmethod
    def from_urdf(cls, path_or_xml, package_dirs=None, ee_frame: str | None = None) -> "Robot":
        """Load a URDF file or URDF XML text; ``package_dirs`` are searched first for ``package://`` meshes."""
        text, path = read_urdf(path_or_xml)
        return cls(text, ee_frame=ee_frame, package_dirs=package_dirs, urdf_path=path)

    @classmethod
    def from_dh(cls, table) -> "Robot":
        """The robot of a :class:`~kinematics.dh.DHTable`, through its generated URDF."""
        return cls(table.to_urdf(), ee_frame=table.ee_frame, dh=table)

    # -- description -------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self.model.name

    @property
    def dof(self) -> int:
        return self.coordinates.dof

    @property
    def joint_names(self) -> list[str]:
        """One name per degree of freedom (planar joints give ``NAME_x``, ``NAME_y``, ``NAME_theta``)."""
        return list(self.coordinates.names)

    @property
    def frame_names(self) -> list[str]:
        return list(self._frame_ids)

    @property
    def lower(self) -> np.ndarray:
        """Lower joint limits ``(dof,)`` [rad or m]; ``-inf`` where unbounded."""
        return self.coordinates.lower.copy()

    @property
    def upper(self) -> np.ndarray:
        """Upper joint limits ``(dof,)`` [rad or m]; ``+inf`` where unbounded."""
        return self.coordinates.upper.copy()

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, dof={self.dof}, ee_frame={self.ee_frame!r})"

    def to_urdf(self) -> str:
        """The URDF text this robot was built from."""
        return self._urdf

    def configuration_space(self) -> ConfigurationSpace:
        """The configuration space as a product of ℝ and 𝕊 factors (chapter §3.6)."""
        return ConfigurationSpace.of(self)

    def mesh_path(self, filename: str) -> Path:
        """Resolve a mesh filename of this robot's URDF (see :func:`kinematics.meshes.resolve_mesh`)."""
        return resolve_mesh(filename, self._package_dirs, self._urdf_path)

    # -- configurations ----------------------------------------------------------------------
    def neutral(self) -> np.ndarray:
        """Pinocchio's neutral configuration in user coordinates (may lie outside the limits)."""
        return self.coordinates.from_pinocchio(pin.neutral(self.model))

    def random_q(self, rng=None) -> np.ndarray:
        """A uniformly random configuration within the limits; unbounded angles in [−π, π], unbounded
        lengths in [−1, 1] m, and a free-flying base's orientation uniform over SO(3)."""
        rng = check_rng(rng)
        spaces = np.array([s for joint in self.coordinates.joints for s in joint.spaces])
        span = np.where(spaces == "S", np.pi, 1.0)
        lower = np.where(np.isfinite(self.coordinates.lower), self.coordinates.lower, -span)
        upper = np.where(np.isfinite(self.coordinates.upper), self.coordinates.upper, span)
        q = rng.uniform(lower, upper)
        for joint in self.coordinates.joints:
            if joint.kind == "free":  # a normal 4-vector, normalised, is a uniform unit quaternion
                from .quaternions import quat_to_axis_angle

                axis, angle = quat_to_axis_angle(_unit(rng.normal(size=4)))
                q[joint.idx_user + 3:joint.idx_user + 6] = axis * angle
        return q

    def pinocchio_q(self, q) -> np.ndarray:
        """Pinocchio's configuration vector ``(nq,)`` for user coordinates ``q`` (validated)."""
        return self.coordinates.to_pinocchio(self._q(q))

    def _q(self, q, name: str = "q") -> np.ndarray:
        return check_array(q, name, self._q_shape, batch=False)

    def _frame(self, frame: str | None, name: str = "frame") -> tuple[str, int]:
        frame = self.ee_frame if frame is None else frame
        if not isinstance(frame, str) or frame not in self._frame_ids:
            raise KinematicsError(f"{name} must be one of the robot's frames {', '.join(self._frame_ids)}; got {frame!r:.80}")
        return frame, self._frame_ids[frame]

    # The hot paths of fk and jacobian try the common case first — a float array, joints
    # whose coordinates Pinocchio shares, a known frame — and hand anything else to the
    # checked path, which validates every argument and says what is wrong.

    def fk(self, q, frame: str | None = None) -> np.ndarray:
        """Pose ``H`` (4×4) of ``frame`` (default ``ee_frame``) in the world at configuration ``q``."""
        if self._same_q:
            try:  # q.tolist() fails for lists, nests for 2-D arrays; fsum is NaN or inf if any entry is
                if isfinite(fsum(q.tolist())):
                    fid = self._ee_id if frame is None else self._frame_ids[frame]
                    model, data = self.model, self.data
                    _forward_kinematics(model, data, q)
                    return _frame_placement(model, data, fid).homogeneous
            except (AttributeError, KeyError, TypeError, ValueError, OverflowError):
                pass
        q_pin, fid = self.pinocchio_q(q), self._frame(frame)[1]
        pin.forwardKinematics(self.model, self.data, q_pin)
        return pin.updateFramePlacement(self.model, self.data, fid).homogeneous

    def fk_frames(self, q) -> dict[str, np.ndarray]:
        """Poses (4×4) of every frame in ``frame_names`` at configuration ``q``."""
        pin.framesForwardKinematics(self.model, self.data, self.pinocchio_q(q))
        return {name: self.data.oMf[fid].homogeneous for name, fid in self._frame_ids.items()}

    def fk_batch(self, Q, frame: str | None = None) -> np.ndarray:
        """Poses ``(N, 4, 4)`` of ``frame`` for configurations ``Q`` of shape ``(N, dof)``, vectorised over N."""
        Q = check_array(Q, "Q", (None, self.dof), batch=False)
        return self._chain_fk(self._frame(frame)[1])(Q)

    def jacobian_batch(self, Q, frame: str | None = None, reference: str = "world") -> np.ndarray:
        """Jacobians ``(N, 6, dof)`` of ``frame`` at configurations ``Q`` ``(N, dof)``, as :meth:`jacobian`
        gives them one by one; vectorised over N (a chain with a free-flying joint loops)."""
        Q = check_array(Q, "Q", (None, self.dof), batch=False)
        check_choice(reference, "reference", tuple(REFERENCE_FRAMES))
        chain = self._chain_fk(self._frame(frame)[1])
        if not chain.has_jacobians:
            return np.array([self.jacobian(q, frame, reference) for q in Q]).reshape(len(Q), 6, self.dof)
        J, R = chain.jacobians(Q)
        if reference == "local":  # both rows in the frame's own axes: Rᵀ J_v, Rᵀ J_ω
            J = np.concatenate([np.einsum("nji,njk->nik", R, J[:, :3]), np.einsum("nji,njk->nik", R, J[:, 3:])], axis=1)
        return J

    def _chain_fk(self, fid: int) -> ChainFK:
        if fid not in self._batch_fk:
            self._batch_fk[fid] = ChainFK(self, fid)
        return self._batch_fk[fid]

    def jacobian(self, q, frame: str | None = None, reference: str = "world") -> np.ndarray:
        """Geometric Jacobian ``(6, dof)`` of ``frame``, rows ``[vx, vy, vz, ωx, ωy, ωz]``.

        ``reference="world"``: velocity of the frame origin and angular velocity in world axes
        (Pinocchio ``LOCAL_WORLD_ALIGNED``; the chapter's J, Eq. 3.212). ``reference="local"``:
        both in the frame's own axes (Pinocchio ``LOCAL``). Columns are ∂/∂q_i of the user's
        coordinates.
        """
        if self._same_q:
            try:
                if isfinite(fsum(q.tolist())):
                    fid = self._ee_id if frame is None else self._frame_ids[frame]
                    J = _frame_jacobian(self.model, self.data, q, fid, REFERENCE_FRAMES[reference])
                    return J if J.ndim == 2 else J.reshape(6, -1)  # Pinocchio gives a 6 × 1 Jacobian as (6,)
            except (AttributeError, KeyError, TypeError, ValueError, OverflowError):
                pass
        q, fid = self._q(q), self._frame(frame)[1]
        rf = REFERENCE_FRAMES[check_choice(reference, "reference", tuple(REFERENCE_FRAMES))]
        J = pin.computeFrameJacobian(self.model, self.data, self.coordinates.to_pinocchio(q), fid, rf)
        return self.coordinates.jacobian_to_user(J.reshape(6, -1), q)

    def manipulability(self, q, frame: str | None = None, rows=None) -> float:
        """Yoshikawa's manipulability ``sqrt(det(J Jᵀ))`` of the world Jacobian of ``frame`` at ``q``.

        ``rows`` picks task rows of ``[vx, vy, vz, ωx, ωy, ωz]`` (e.g. ``(0, 1)`` for the planar
        ``J_V``); see :func:`kinematics.velocity.manipulability`.
        """
        from .velocity import manipulability, task_rows

        return float(manipulability(task_rows(self.jacobian(q, frame), rows)))

    def is_singular(self, q, frame: str | None = None, tol: float | None = None, rows=None) -> bool:
        """True if the smallest singular value of the (row-selected) world Jacobian is below ``tol``.

        ``tol`` defaults to :data:`kinematics.velocity.SINGULARITY_TOL`; ``rows`` as in :meth:`manipulability`.
        """
        from .velocity import SINGULARITY_TOL, is_singular, task_rows

        return is_singular(task_rows(self.jacobian(q, frame), rows), SINGULARITY_TOL if tol is None else tol)

    ik = solve_ik
    """``robot.ik(target, frame=None, q0=None, method="dls", tol=1e-6, ...)``: joint coordinates that put
    ``frame`` at ``target`` (a 4×4 pose or a 3-vector position), an ``IKResult`` — :func:`kinematics.ik.solve_ik`
    with the robot first (the method itself, so a solve pays for no extra call)."""


def _folders(package_dirs) -> tuple[Path, ...]:
    """``package_dirs`` as a tuple of paths: None, one folder, or an iterable of folders."""
    if package_dirs is None:
        return ()
    if isinstance(package_dirs, (str, os.PathLike)):
        package_dirs = [package_dirs]
    try:
        return tuple(Path(folder) for folder in package_dirs)
    except TypeError:
        raise URDFError(f"package_dirs must be a folder or a list of folders; got {package_dirs!r:.80}") from None


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _frame_ids(model) -> dict[str, int]:
    """Frame name → Pinocchio frame id; a link (BODY) wins over a joint of the same name."""
    ids: dict[str, int] = {}
    for fid, frame in enumerate(model.frames):
        if fid == 0 and frame.name == "universe":
            continue
        if frame.name not in ids or frame.type == pin.FrameType.BODY:
            ids[frame.name] = fid
    return ids


EE_WORDS = ("tcp", "tool", "end_effector", "eef", "ee", "flange", "hand", "gripper")
"""Link-name words that mark an end effector, most specific first."""

GRIPPER_DEPTH = 2
"""A branch whose sub-chains have at most this many joints is a gripper, not a new limb."""


def default_ee_frame(model) -> str:
    """The tip of the longest serial chain.

    Follow the deepest joint path from the root. If it ends in a gripper-like branch
    (several short sub-chains, e.g. the Panda's fingers), the tip is the link the branch
    hangs from; otherwise it is the deepest link fixed to the last joint.
    """
    parents = list(model.parents)
    depth = [0] * model.njoints
    children: dict[int, list[int]] = {j: [] for j in range(model.njoints)}
    for j in range(1, model.njoints):
        depth[j] = depth[parents[j]] + 1
        children[parents[j]].append(j)
    bodies = [f for f in range(len(model.frames)) if model.frames[f].type == pin.FrameType.BODY]
    if model.njoints == 1:
        return model.frames[bodies[-1]].name
    deepest = max(range(1, model.njoints), key=lambda j: (depth[j], j))

    def subtree_depth(j: int) -> int:
        return 1 + max((subtree_depth(c) for c in children[j]), default=0)

    j = parents[deepest]
    while j > 0 and len(children[j]) < 2:
        j = parents[j]
    if j > 0 and all(subtree_depth(c) <= GRIPPER_DEPTH for c in children[j]):
        joint_frame = model.getFrameId(model.names[children[j][0]], pin.FrameType.JOINT)
        return model.frames[model.frames[joint_frame].parentFrame].name
    attached = [f for f in bodies if model.frames[f].parentJoint == deepest]

    def fixed_depth(f: int) -> int:
        n = 0
        while model.frames[f].type != pin.FrameType.JOINT:
            f, n = model.frames[f].parentFrame, n + 1
        return n

    def preference(f: int) -> tuple:
        name = model.frames[f].name.lower()
        rank = next((len(EE_WORDS) - i for i, word in enumerate(EE_WORDS) if word in name), 0)
        return rank, fixed_depth(f), f

    return model.frames[max(attached, key=preference)].name


def load(source) -> Robot:
    """A Robot from an example-robot-data name, a URDF path or text, or a ``robots/`` description file."""
    from .robot_data import ROBOTS, share_dir, urdf_path

    if isinstance(source, str) and source in ROBOTS:
        return Robot.from_urdf(urdf_path(source), package_dirs=[share_dir()])
    if isinstance(source, (str, Path)) and str(source).endswith((".toml", ".yaml", ".yml")):
        from .description import load_description
        from .dh import DHTable

        description = load_description(source)
        if isinstance(description, DHTable):
            return Robot.from_dh(description)
        return Robot.from_urdf(description.to_urdf(), ee_frame=description.ee_frame)  # a mobile base or manipulator
    if isinstance(source, str) and not source.lstrip("\ufeff \t\r\n").startswith("<") and not _exists(source):
        raise URDFError(
            f"source must be an example-robot-data name ({', '.join(sorted(ROBOTS))}), "
            f"a URDF or description file, or URDF text; got {source!r:.80}"
        )
    return Robot.from_urdf(source)


def _exists(path: str) -> bool:
    """Whether ``path`` names an existing file or folder (False for names the system cannot look up)."""
    try:
        return Path(path).exists()
    except (OSError, ValueError):  # a name too long, a NUL byte
        return False
