"""``Robot``: a Pinocchio model queried in user joint coordinates.

Inputs are one number per degree of freedom (see :mod:`kinematics.robot.coordinates`); outputs
are fresh numpy float64 arrays, never views into Pinocchio's data. The algorithms above the robot
(:mod:`kinematics.ik`, :mod:`kinematics.velocity`) are functions of a Robot's public interface and
never import this module; the methods here bind them.

Threads. ``robot.model`` is shared and never written after construction. Everything a computation
writes lives per thread (a ``threading.local``): each thread that uses the robot gets its own
``pinocchio.Data`` on its first call (``robot.data`` is the calling thread's) and its own scratch objects
(:meth:`Robot.thread_cache`), so one Robot may be used from several threads at once. What is read-only once
built — batch-FK chains, IK seed tables — is built once per robot and shared (:meth:`Robot.cache`).

Pickling. A Robot pickles as what it was made from (:mod:`kinematics.robot.source`: its description text,
the frames added and the joints held since, ``ee_frame`` and its DH table) and is rebuilt from that text on
unpickling, through the same hardened parser; Pinocchio objects are never pickled.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Hashable, Iterable, Sequence
from math import isfinite
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from pinocchio import computeFrameJacobian, forwardKinematics, updateFramePlacement

from ..errors import KinematicsError, URDFError
from ..ik import solve_ik
from ..ik.analytic import ik_solutions
from ..ik.batch import solve_ik_batch
from ..ik.path import solve_ik_path
from ..jacobians import analytic_jacobian, jacobian_dot
from ..urdf import read_urdf, resolve_mesh
from ..validation import check_array, check_choice, check_count, check_kind, check_rng, check_transform
from ..velocity import SINGULARITY_TOL, is_singular, manipulability, task_rows
from .chain_fk import ChainFK
from .collision import LinkPair, collision_pairs, in_collision, in_collision_batch, named_q, srdf_for
from .configuration_space import ConfigurationSpace
from .coordinates import Coordinates
from .frames import added_frames_urdf, default_ee_frame, frame_ids
from .joint_maps import held_joints, q_from_names
from .source import AddedFrame, Edit, Reduction, Source, apply_edits

if TYPE_CHECKING:
    from ..dh import DHTable
    from ..urdf import SRDF


REFERENCE_FRAMES = {"world": pin.LOCAL_WORLD_ALIGNED, "local": pin.LOCAL}
_FLOAT64 = np.dtype(np.float64)
_T = TypeVar("_T")

PackageDirs = str | os.PathLike[str] | Iterable[str | os.PathLike[str]] | None
"""Folders searched for ``package://`` meshes: None, one folder, or an iterable of folders."""


class Robot:
    """A kinematic tree loaded into Pinocchio, queried in user joint coordinates.

    ``robot.model`` and ``robot.data`` are the Pinocchio objects for users who need more (``data`` is the
    calling thread's); every method takes and returns user coordinates ``q`` of length ``robot.dof``
    (one number per degree of freedom, in ``joint_names`` order: [rad] for revolute and continuous joints,
    [m] for prismatic ones, ``(x, y, θ)`` for a planar base). ``ee_frame`` is the frame used when a method
    is given none; assigning it takes effect at once. A Robot pickles, and may be used from several threads
    at once. Made by :func:`kinematics.load`, :meth:`from_urdf` or :meth:`from_dh`.

    Parameters
    ----------
    urdf : str or Source
        URDF text, or the ``kinematics.robot.source.Source`` of any format (what :func:`kinematics.load`
        builds).
    ee_frame : str, optional
        The end-effector frame; None picks the tip of the longest serial chain (an MJCF site on it if any).
    package_dirs : str, os.PathLike or iterable of them, optional
        Folders that contain packages, searched first for ``package://`` meshes (with URDF text only).
    urdf_path : pathlib.Path, optional
        The URDF file the text came from (for relative mesh paths and a neighbouring SRDF).
    dh : DHTable, optional
        The DH table the URDF was generated from.
    edits : tuple, default ()
        Frames added and joints held (:meth:`add_frame`, :meth:`reduced`), in order.
    srdf : str, os.PathLike, bytes, SRDF or bool, optional
        As for :meth:`from_urdf`.

    Raises
    ------
    URDFError
        If the description does not give a valid model.
    KinematicsError
        If ``ee_frame`` is not a frame of the robot.
    """

    def __init__(self, urdf: str | Source, ee_frame: str | None = None, package_dirs: PackageDirs = None,
                 urdf_path: Path | None = None, dh: DHTable | None = None, *, edits: tuple[Edit, ...] = (),
                 srdf: SRDF | str | os.PathLike[str] | bytes | bool | None = None) -> None:
        # urdf: URDF text, or a Source (any format); edits: frames added and joints held, in order;
        # srdf: see from_urdf
        source = urdf if isinstance(urdf, Source) else Source("urdf", urdf, urdf_path, _folders(package_dirs))
        self.source = source
        """What the robot was made from (a ``kinematics.robot.source.Source``): its format, text and file."""
        self._edits = edits
        self.model = apply_edits(source.model(), edits)
        self.dh = dh
        """The :class:`~kinematics.DHTable` this robot was made from, or None."""
        self.coordinates = Coordinates(self.model)
        self.srdf = srdf_for(srdf, source.path)
        """The robot's SRDF (``kinematics.urdf.SRDF``: disabled collision pairs, group states), or None."""
        self._urdf = source.text
        self._package_dirs = source.package_dirs
        self._urdf_path = source.path
        self._frame_ids = frame_ids(self.model)
        self._thread = threading.local()  # .data and .scratch: what the calling thread writes (see _thread_data)
        self._cache: dict[Hashable, Any] = {}
        self._cache_lock = threading.Lock()
        # True when user q is Pinocchio's q (revolute and prismatic joints only)
        self._same_q = {joint.kind for joint in self.coordinates.joints} <= {"revolute", "prismatic"}
        self._q_shape = (self.coordinates.dof,)
        self.ee_frame = default_ee_frame(self.model) if ee_frame is None else ee_frame

    @classmethod
    def from_urdf(cls, path_or_xml: str | os.PathLike[str] | bytes, package_dirs: PackageDirs = None,
                  ee_frame: str | None = None, srdf: str | os.PathLike[str] | bytes | bool | None = None) -> Robot:
        """Load a URDF file or URDF XML text, an untrusted input.

        Parameters
        ----------
        path_or_xml : str, os.PathLike or bytes
            A URDF file path, URDF XML text, or UTF-8 bytes of it.
        package_dirs : str, os.PathLike or iterable of them, optional
            Folders that contain packages (``package://pkg/x`` → ``DIR/pkg/x``), searched first for meshes.
        ee_frame : str, optional
            The end-effector frame; None picks the tip of the longest serial chain (an MJCF site on it if any).
        srdf : str, os.PathLike, bytes or bool, optional
            An SRDF path or text (disabled collision pairs, named states); None takes ``NAME.srdf`` beside the
            URDF file or in ``../srdf/`` if there is one; False, none.

        Returns
        -------
        Robot
            The robot.

        Raises
        ------
        URDFError
            For anything that does not give a valid model: a missing path, non-XML text, malformed XML, a
            DOCTYPE/ENTITY, duplicate or unknown links, cycles, unknown joint types, zero axes, non-finite numbers.
        """
        text, path = read_urdf(path_or_xml)
        return cls(text, ee_frame=ee_frame, package_dirs=package_dirs, urdf_path=path, srdf=srdf)

    @classmethod
    def from_dh(cls, table: DHTable, srdf: str | os.PathLike[str] | bytes | bool | None = None) -> Robot:
        """The robot of a DH table, through its generated URDF.

        Parameters
        ----------
        table : DHTable
            The arm; the robot's ``ee_frame`` is ``table.ee_frame`` and ``robot.dh`` is ``table``.
        srdf : str, os.PathLike, bytes or bool, optional
            As for :meth:`from_urdf`.

        Returns
        -------
        Robot
            The robot, whose ``fk`` agrees with ``table.fk`` (chapter Eq. 3.159).
        """
        check_kind(table, "table", ("links", "to_urdf", "ee_frame"), "a DHTable")
        return cls(table.to_urdf(), ee_frame=table.ee_frame, dh=table, srdf=srdf)

    # -- description -------------------------------------------------------------------------
    @property
    def name(self) -> str:
        """The robot's name (the URDF's ``<robot name>``)."""
        return self.model.name

    @property
    def dof(self) -> int:
        """Number of degrees of freedom: the length of ``q``."""
        return self.coordinates.dof

    @property
    def joint_names(self) -> list[str]:
        """One name per degree of freedom; planar joints give ``NAME_x``, ``NAME_y``, ``NAME_theta``."""
        return list(self.coordinates.names)

    @property
    def frame_names(self) -> list[str]:
        """Names of every frame of the model (links, joints and added frames), as ``frame`` arguments take them."""
        return list(self._frame_ids)

    @property
    def ee_frame(self) -> str:
        """The frame every method uses when given none; assignable (an unknown name is a KinematicsError)."""
        return self._ee_frame

    @ee_frame.setter
    def ee_frame(self, frame: str) -> None:
        fid = self.frame_id(frame, "ee_frame")
        self._ee_frame, self._ee_id = frame, fid

    @property
    def lower(self) -> NDArray[np.float64]:
        """Lower joint limits ``(dof,)`` [rad or m]; −inf where unbounded."""
        return self.coordinates.lower.copy()

    @property
    def upper(self) -> NDArray[np.float64]:
        """Upper joint limits ``(dof,)`` [rad or m]; +inf where unbounded."""
        return self.coordinates.upper.copy()

    @property
    def data(self) -> pin.Data:
        """The calling thread's ``pinocchio.Data`` of ``model`` (each thread has its own)."""
        try:
            return self._thread.data
        except AttributeError:
            return self._thread_data()

    def _thread_data(self) -> pin.Data:
        """The calling thread's first use: its own Data and scratch."""
        self._thread.scratch = {}
        self._thread.data = self.model.createData()
        return self._thread.data

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, dof={self.dof}, ee_frame={self.ee_frame!r})"

    def to_urdf(self) -> str:
        """The URDF text this robot was built from, with a link (and a fixed joint) per frame of :meth:`add_frame`.

        Returns
        -------
        str
            The URDF text.

        Raises
        ------
        KinematicsError
            For a robot loaded from MJCF or made by :meth:`reduced`, which no URDF text describes.
        """
        if self.source.kind != "urdf":
            raise KinematicsError(f"robot {self.name!r} was loaded from {self.source.kind.upper()}, not from URDF; "
                                  "its text is robot.source.text")
        if any(isinstance(edit, Reduction) for edit in self._edits):
            raise KinematicsError(f"robot {self.name!r} holds joints (robot.reduced); the URDF of the robot it was "
                                  "made from is robot.source.text")
        added = self.added_frames
        if not added:
            return self._urdf
        taken = {self.model.names[j] for j in range(1, self.model.njoints)} | {
            f.name for f in self.model.frames if f.type == pin.FrameType.FIXED_JOINT}
        end = self._urdf.rindex("</robot>")
        return "\n".join([self._urdf[:end].rstrip(), *added_frames_urdf(self.model, added, taken), self._urdf[end:]])

    def __reduce__(self) -> tuple[Callable[..., Robot], tuple[Any, ...]]:
        """Pickled as its source text, edits, ``ee_frame`` and DH table (see the module docstring)."""
        return _rebuild, (type(self), self.source, self._edits, self.ee_frame, self.dh, self.srdf or False)

    # -- joint subsets and user frames -------------------------------------------------------
    def reduced(self, locked: dict[str, Any]) -> Robot:
        """A new Robot with some joints held, through Pinocchio's ``buildReducedModel``.

        The other joints keep their order, names and limits; every frame (``ee_frame`` included) stays.

        Parameters
        ----------
        locked : dict of str to float
            ``{joint_name: value}`` [rad or m]; a planar or free joint's name takes its 3 or 6 coordinates.

        Returns
        -------
        Robot
            The reduced robot, ``dof`` smaller by the coordinates held.

        Raises
        ------
        KinematicsError
            If ``locked`` is empty, names an unknown joint or gives a value of a wrong size.
        """
        reduction = held_joints(self.model, self.coordinates, locked)
        return type(self)(self.source, ee_frame=self.ee_frame, dh=None, edits=(*self._edits, reduction),
                          srdf=self.srdf or False)

    def q_from(self, values: dict[str, float], q0: ArrayLike | None = None,
               ignore_unknown: bool = False) -> NDArray[np.float64]:
        """Joint coordinates from ``{joint_name: value}`` in any order (ROS ``joint_states``).

        Parameters
        ----------
        values : dict of str to float
            Values [rad or m] by the names of ``joint_names``.
        q0 : array_like, shape (dof,), optional
            The values of the names left out; without it every name is needed.
        ignore_unknown : bool, default False
            Skip names that are not joints of the robot, instead of raising.

        Returns
        -------
        ndarray, shape (dof,)
            ``q`` in ``joint_names`` order.

        Raises
        ------
        KinematicsError
            If ``values`` is not a dict, names an unknown joint (unless ``ignore_unknown``) or leaves one out
            without ``q0``.
        """
        return q_from_names(self.coordinates.names, values, None if q0 is None else self.check_q(q0, "q0"),
                            ignore_unknown)

    def q_to_dict(self, q: ArrayLike) -> dict[str, float]:
        """The values of a configuration by joint name.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m].

        Returns
        -------
        dict of str to float
            ``{joint_name: value}`` in ``joint_names`` order.

        Raises
        ------
        KinematicsError
            If ``q`` is not ``dof`` finite numbers.
        """
        return dict(zip(self.coordinates.names, self.check_q(q).tolist(), strict=True))

    def add_frame(self, name: str, parent: str, H: ArrayLike) -> None:
        """Add a fixed frame (a tool centre point, a camera) that ``fk``, ``jacobian``, ``ik`` and the viewer know.

        Call it while setting the robot up, not while other threads use it (each thread's Data is remade).

        Parameters
        ----------
        name : str
            The new frame's name.
        parent : str
            The frame it is fixed to.
        H : array_like, shape (4, 4)
            Its pose in the axes of ``parent`` [m].

        Raises
        ------
        KinematicsError
            If ``name`` is empty, ``parent`` unknown or ``H`` not a homogeneous transform.
        """
        if not isinstance(name, str) or not name:
            raise KinematicsError(f"name must be a non-empty string; got {name!r:.80}")
        self.frame_id(parent, "parent")
        edit = AddedFrame(name, parent, check_transform(H, "H").copy())
        model = apply_edits(self.model, (edit,))
        self.model, self._edits = model, (*self._edits, edit)
        self._frame_ids = frame_ids(model)
        self._thread = threading.local()
        with self._cache_lock:
            self._cache = {}

    @property
    def added_frames(self) -> list[str]:
        """Names of the frames added with :meth:`add_frame`, in order."""
        return [edit.name for edit in self._edits if isinstance(edit, AddedFrame)]

    def configuration_space(self) -> ConfigurationSpace:
        """The configuration space as a product of ℝ and 𝕊 factors (chapter §3.6).

        Returns
        -------
        ConfigurationSpace
            One factor per coordinate, the external (base) and internal coordinates, the two-joint topology.
        """
        return ConfigurationSpace.of(self)

    def mesh_path(self, filename: str) -> Path:
        """Resolve a mesh filename of this robot's URDF, never outside its package.

        Parameters
        ----------
        filename : str
            ``package://PKG/rel`` or a path relative to the URDF file.

        Returns
        -------
        pathlib.Path
            The mesh file (search order of ``kinematics.urdf.resolve_mesh``).

        Raises
        ------
        URDFError
            If the mesh is not found or escapes its package.
        """
        return resolve_mesh(filename, self._package_dirs, self._urdf_path)

    def frame_id(self, frame: str | None = None, name: str = "frame") -> int:
        """Pinocchio's id of a frame.

        Parameters
        ----------
        frame : str, optional
            The frame's name; None is ``ee_frame``.
        name : str, default "frame"
            The argument named in the error message.

        Returns
        -------
        int
            The index into ``model.frames``.

        Raises
        ------
        KinematicsError
            If ``frame`` is not a frame of the robot (listing them).
        """
        if frame is None:
            return self._ee_id
        fid = self._frame_ids.get(frame) if isinstance(frame, str) else None
        if fid is None:
            raise KinematicsError(
                f"{name} must be one of the robot's frames {', '.join(self._frame_ids)}; got {frame!r:.80}"
            )
        return fid

    def check_q(self, q: ArrayLike, name: str = "q") -> NDArray[np.float64]:
        """Validate one configuration: finite float64 ``(dof,)``.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m].
        name : str, default "q"
            The argument named in the error message.

        Returns
        -------
        ndarray, shape (dof,)
            ``q`` (itself when it already is such an array).

        Raises
        ------
        KinematicsError
            If ``q`` is not ``dof`` finite numbers.
        """
        if type(q) is np.ndarray and q.dtype is _FLOAT64 and q.shape == self._q_shape and isfinite(sum(q.tolist())):
            return q
        try:
            return check_array(q, name, self._q_shape, batch=False)
        except KinematicsError as error:
            raise KinematicsError(f"{error}{self.coordinates.nq_hint(q)}") from None

    def _check_batch(self, Q: ArrayLike) -> NDArray[np.float64]:
        """Validate N configurations: finite float64 ``(N, dof)``."""
        try:
            return check_array(Q, "Q", (None, self.dof), batch=False)
        except KinematicsError as error:
            raise KinematicsError(f"{error}{self.coordinates.nq_hint(Q)}") from None

    # -- caches ------------------------------------------------------------------------------
    def cache(self, key: Hashable, build: Callable[..., _T], *args: Any) -> _T:
        """The robot's shared, read-only object under ``key``, built once (from any thread).

        Parameters
        ----------
        key : hashable
            The cache key.
        build : callable
            Makes the object: ``build(*args)``, called once per robot.
        *args : object
            Arguments of ``build``.

        Returns
        -------
        object
            The cached object (batch-FK chains, IK seed tables …).
        """
        value = self._cache.get(key)
        if value is None:
            with self._cache_lock:
                value = self._cache.get(key)
                if value is None:
                    value = self._cache[key] = build(*args)
        return value

    def thread_cache(self, key: Hashable, build: Callable[..., _T], *args: Any) -> _T:
        """The calling thread's own object under ``key``: scratch that a computation writes.

        Parameters
        ----------
        key : hashable
            The cache key.
        build : callable
            Makes the object: ``build(*args)``, called once per robot and thread.
        *args : object
            Arguments of ``build``.

        Returns
        -------
        object
            The calling thread's object.
        """
        try:
            scratch = self._thread.scratch
        except AttributeError:
            self._thread_data()
            scratch = self._thread.scratch
        value = scratch.get(key)
        if value is None:
            value = scratch[key] = build(*args)
        return value

    # -- configurations ----------------------------------------------------------------------
    def neutral(self) -> NDArray[np.float64]:
        """Pinocchio's neutral configuration in user coordinates.

        Returns
        -------
        ndarray, shape (dof,)
            ``q`` [rad or m]; it may lie outside the limits.
        """
        return self.coordinates.from_pinocchio(pin.neutral(self.model))

    def random_q(self, rng: int | np.random.Generator | None = None) -> NDArray[np.float64]:
        """A uniformly random configuration within the joint limits.

        Unbounded angles are drawn in [−π, π], unbounded lengths in [−1, 1] m, and a free-flying base's
        orientation uniformly over SO(3).

        Parameters
        ----------
        rng : int or numpy.random.Generator, optional
            A seed or a generator; None draws fresh entropy.

        Returns
        -------
        ndarray, shape (dof,)
            ``q`` [rad or m].

        Raises
        ------
        KinematicsError
            If ``rng`` is not None, a non-negative integer or a Generator.
        """
        return self.coordinates.sample(check_rng(rng), 1)[0]

    def random_q_batch(self, n: int, rng: int | np.random.Generator | None = None) -> NDArray[np.float64]:
        """``n`` random configurations, each drawn as :meth:`random_q` draws one.

        Parameters
        ----------
        n : int
            How many, >= 1.
        rng : int or numpy.random.Generator, optional
            A seed or a generator; None draws fresh entropy.

        Returns
        -------
        ndarray, shape (n, dof)
            The configurations [rad or m].

        Raises
        ------
        KinematicsError
            If ``n`` is not an integer >= 1 or ``rng`` is invalid.
        """
        return self.coordinates.sample(check_rng(rng), check_count(n, "n"))

    def pinocchio_q(self, q: ArrayLike) -> NDArray[np.float64]:
        """Pinocchio's configuration vector for user coordinates.

        Continuous and planar joints take a (cos, sin) pair there, a free joint a quaternion, so ``nq`` may
        differ from ``dof``.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m].

        Returns
        -------
        ndarray, shape (nq,)
            Pinocchio's ``q``.

        Raises
        ------
        KinematicsError
            If ``q`` is not ``dof`` finite numbers.
        """
        return self.coordinates.to_pinocchio(self.check_q(q))

    # -- forward kinematics and Jacobians ----------------------------------------------------
    # The hot paths of fk and jacobian try the common case first — a float array, joints
    # whose coordinates Pinocchio shares, a known frame — and hand anything else to the
    # checked path, which validates every argument and says what is wrong.

    def fk(self, q: ArrayLike, frame: str | None = None, relative_to: str | None = None) -> NDArray[np.float64]:
        """Forward kinematics: the pose of a frame at configuration ``q``.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m]; any finite values (limits are not enforced).
        frame : str, optional
            The frame; None is ``ee_frame``.
        relative_to : str, optional
            A frame whose axes and origin the pose is written in, ``H_ref⁻¹ H`` (chapter Eqs. 3.136, 3.140);
            None is the world.

        Returns
        -------
        ndarray, shape (4, 4)
            The homogeneous transform ``[[R, p], [0, 1]]`` [m] (chapter Eq. 3.133), a fresh array.

        Raises
        ------
        KinematicsError
            If ``q`` is not ``dof`` finite numbers or a frame is unknown.
        """
        if self._same_q and relative_to is None:
            try:  # q.tolist() fails for lists, nests for 2-D arrays; the sum is NaN or inf if an entry is
                if (
                    type(total := sum(q.tolist())) is float  # type: ignore[union-attr]  # ArrayLike may lack .tolist()
                    and isfinite(total)
                ):  # not for bools or integers
                    fid = self._ee_id if frame is None else self._frame_ids[frame]
                    data = self._thread.data  # AttributeError on a thread's first call: the checked path
                    forwardKinematics(self.model, data, q)
                    return updateFramePlacement(self.model, data, fid).homogeneous
            except (AttributeError, KeyError, TypeError, ValueError):
                pass
        q_pin, fid, data = self.pinocchio_q(q), self.frame_id(frame), self.data
        if relative_to is not None:
            ref = self.frame_id(relative_to, "relative_to")
            forwardKinematics(self.model, data, q_pin)
            H_ref = updateFramePlacement(self.model, data, ref)  # a view into data.oMf[ref], not overwritten below
            return H_ref.actInv(updateFramePlacement(self.model, data, fid)).homogeneous
        forwardKinematics(self.model, data, q_pin)
        return updateFramePlacement(self.model, data, fid).homogeneous

    def fk_frames(self, q: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Poses of every frame of ``frame_names`` at configuration ``q``.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m].

        Returns
        -------
        dict of str to ndarray
            Frame name → pose ``(4, 4)`` in the world.

        Raises
        ------
        KinematicsError
            If ``q`` is not ``dof`` finite numbers.
        """
        data = self.data
        pin.framesForwardKinematics(self.model, data, self.pinocchio_q(q))
        return {name: data.oMf[fid].homogeneous for name, fid in self._frame_ids.items()}

    def fk_batch(self, Q: ArrayLike, frame: str | None = None) -> NDArray[np.float64]:
        """Poses of a frame at many configurations, vectorised over N.

        Parameters
        ----------
        Q : array_like, shape (N, dof)
            Joint coordinates [rad or m], one row per configuration.
        frame : str, optional
            The frame; None is ``ee_frame``.

        Returns
        -------
        ndarray, shape (N, 4, 4)
            The poses, as :meth:`fk` gives them one by one.

        Raises
        ------
        KinematicsError
            If ``Q`` is not finite of shape ``(N, dof)`` or ``frame`` is unknown.
        """
        Q = self._check_batch(Q)
        return self.chain_fk(frame)(Q)

    def chain_fk(self, frame: str | None = None) -> ChainFK:
        """The vectorised forward kinematics of a frame, built once per frame and shared.

        Parameters
        ----------
        frame : str, optional
            The frame; None is ``ee_frame``.

        Returns
        -------
        ChainFK
            A callable ``Q (N, dof) → (N, 4, 4)`` (``kinematics.robot.chain_fk``), with the Jacobians too.

        Raises
        ------
        KinematicsError
            If ``frame`` is unknown.
        """
        fid = self.frame_id(frame)
        return self.cache(("chain_fk", fid), ChainFK, self, fid)

    def jacobian(self, q: ArrayLike, frame: str | None = None, reference: str = "world") -> NDArray[np.float64]:
        """Geometric Jacobian of a frame, rows ``[vx, vy, vz, ωx, ωy, ωz]`` (linear first).

        Columns are ∂/∂q_i of the user's coordinates.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m]; any finite values.
        frame : str, optional
            The frame; None is ``ee_frame``.
        reference : {"world", "local"}, default "world"
            ``"world"``: velocity of the frame origin and angular velocity, both in world axes (Pinocchio
            ``LOCAL_WORLD_ALIGNED``; the chapter's J, Eq. 3.212); ``"local"``: both in the frame's own axes
            (Pinocchio ``LOCAL``).

        Returns
        -------
        ndarray, shape (6, dof)
            ``J`` with ``[v; ω] = J q̇`` [m/s, rad/s per rad/s or m/s].

        Raises
        ------
        KinematicsError
            If ``q`` is not ``dof`` finite numbers, ``frame`` is unknown or ``reference`` is not one of the
            choices.
        """
        if self._same_q:
            try:  # as in fk
                if (
                    type(total := sum(q.tolist())) is float  # type: ignore[union-attr]  # ArrayLike may lack .tolist()
                    and isfinite(total)
                ):  # not for bools or integers
                    fid = self._ee_id if frame is None else self._frame_ids[frame]
                    J = computeFrameJacobian(self.model, self._thread.data, q, fid, REFERENCE_FRAMES[reference])
                    return J if J.ndim == 2 else J.reshape(6, -1)  # Pinocchio gives a 6 × 1 Jacobian as (6,)
            except (AttributeError, KeyError, TypeError, ValueError):
                pass
        q, fid = self.check_q(q), self.frame_id(frame)
        rf = REFERENCE_FRAMES[check_choice(reference, "reference", tuple(REFERENCE_FRAMES))]
        J = computeFrameJacobian(self.model, self.data, self.coordinates.to_pinocchio(q), fid, rf)
        return self.coordinates.jacobian_to_user(J.reshape(6, -1), q)

    def jacobian_batch(self, Q: ArrayLike, frame: str | None = None, reference: str = "world") -> NDArray[np.float64]:
        """Jacobians of a frame at many configurations, vectorised over N.

        Parameters
        ----------
        Q : array_like, shape (N, dof)
            Joint coordinates [rad or m], one row per configuration.
        frame : str, optional
            The frame; None is ``ee_frame``.
        reference : {"world", "local"}, default "world"
            As for :meth:`jacobian`.

        Returns
        -------
        ndarray, shape (N, 6, dof)
            The Jacobians, as :meth:`jacobian` gives them one by one (a chain with a free-flying joint loops).

        Raises
        ------
        KinematicsError
            If ``Q`` is not finite of shape ``(N, dof)``, ``frame`` is unknown or ``reference`` invalid.
        """
        Q = self._check_batch(Q)
        check_choice(reference, "reference", tuple(REFERENCE_FRAMES))
        chain = self.chain_fk(frame)
        if not chain.has_jacobians:
            return np.array([self.jacobian(q, frame, reference) for q in Q]).reshape(len(Q), 6, self.dof)
        J, R = chain.jacobians(Q)
        if reference == "local":  # both rows in the frame's own axes: Rᵀ J_v, Rᵀ J_ω
            J = np.concatenate([np.einsum("nji,njk->nik", R, J[:, :3]), np.einsum("nji,njk->nik", R, J[:, 3:])], axis=1)
        return J

    # -- velocity kinematics (§3.9) ----------------------------------------------------------
    def manipulability(self, q: ArrayLike, frame: str | None = None, rows: Sequence[int] | None = None) -> float:
        """Yoshikawa's manipulability: the product of the singular values of a frame's (row-selected) world Jacobian J.

        That is ``sqrt(det(J Jᵀ))`` when J has no more rows than columns (the task rows at most ``dof``), and
        ``sqrt(det(Jᵀ J))`` when it has more (all six rows of an arm with fewer than six degrees of freedom, where
        ``det(J Jᵀ)`` is zero everywhere); see ``kinematics.velocity.manipulability``.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m].
        frame : str, optional
            The frame; None is ``ee_frame``.
        rows : sequence of int, optional
            Task rows of ``[vx, vy, vz, ωx, ωy, ωz]`` (``(0, 1)`` for the planar ``J_V``); None keeps all six.

        Returns
        -------
        float
            The manipulability, >= 0. At a singular configuration it is zero in exact arithmetic, but in floating
            point a value near zero (rounding error), not exactly zero: test singularity with :meth:`is_singular`.

        Raises
        ------
        KinematicsError
            If ``q``, ``frame`` or ``rows`` is invalid.
        """
        return float(manipulability(task_rows(self.jacobian(q, frame), rows)))

    def is_singular(self, q: ArrayLike, frame: str | None = None, tol: float | None = None,
                    rows: Sequence[int] | None = None) -> bool:
        """Test whether the (row-selected) world Jacobian of a frame loses rank at ``q``.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m].
        frame : str, optional
            The frame; None is ``ee_frame``.
        tol : float, optional
            Threshold on the smallest singular value; None is ``kinematics.velocity.SINGULARITY_TOL`` (1e-6).
        rows : sequence of int, optional
            Task rows, as for :meth:`manipulability`.

        Returns
        -------
        bool
            True if the smallest singular value is below ``tol``.

        Raises
        ------
        KinematicsError
            If ``q``, ``frame``, ``tol`` or ``rows`` is invalid.
        """
        return bool(is_singular(task_rows(self.jacobian(q, frame), rows), SINGULARITY_TOL if tol is None else tol))

    # The algorithms bound as methods are the functions themselves (a call pays for no wrapper); each
    # function's docstring, which documents the parameters after the robot, is the method's.
    jacobian_dot = jacobian_dot  # kinematics.jacobians.jacobian_dot: dJ/dt along qdot
    analytic_jacobian = analytic_jacobian  # kinematics.jacobians.analytic_jacobian: rows [ẋ, ẏ, ż, α̇, β̇, γ̇]

    # -- inverse kinematics (§3.8–3.9) -------------------------------------------------------
    ik = solve_ik  # kinematics.ik.solve_ik: an IKResult; method="analytic" gives the analytic branch nearest q0
    ik_solutions = ik_solutions  # kinematics.ik.analytic.ik_solutions: every analytic solution (k, dof)
    ik_batch = solve_ik_batch  # kinematics.ik.batch.solve_ik_batch: N targets at once, an IKBatchResult
    ik_path = solve_ik_path  # kinematics.ik.path.solve_ik_path: a continuous joint path through N poses

    # -- self-collision and named states (robot/collision.py) ---------------------------------
    def in_collision(self, q: ArrayLike) -> bool:
        """Test whether ``q`` puts two of the robot's links into contact.

        Adjacent and SRDF-disabled pairs are skipped (``kinematics.robot.collision``).

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m].

        Returns
        -------
        bool
            True if two links touch or overlap.

        Raises
        ------
        KinematicsError
            If ``q`` is invalid, or the robot has no URDF collision geometry to check (MJCF).
        """
        return in_collision(self, q)

    def in_collision_batch(self, Q: ArrayLike) -> NDArray[np.bool_]:
        """:meth:`in_collision` of many configurations.

        Parameters
        ----------
        Q : array_like, shape (N, dof)
            Joint coordinates [rad or m], one row per configuration.

        Returns
        -------
        ndarray of bool, shape (N,)
            True where two links touch or overlap.

        Raises
        ------
        KinematicsError
            If ``Q`` is invalid, or the robot has no URDF collision geometry to check.
        """
        return in_collision_batch(self, Q)

    def collision_pairs(self, q: ArrayLike) -> list[LinkPair]:
        """The colliding link pairs at ``q``.

        Parameters
        ----------
        q : array_like, shape (dof,)
            Joint coordinates [rad or m].

        Returns
        -------
        list of tuple
            ``(link_a, link_b, distance)``, distance [m] <= 0 (minus the overlap); adjacent and SRDF-disabled
            pairs skipped.

        Raises
        ------
        KinematicsError
            If ``q`` is invalid, or the robot has no URDF collision geometry to check.
        """
        return collision_pairs(self, q)

    def named_q(self, name: str) -> NDArray[np.float64]:
        """The configuration of an SRDF group state.

        Parameters
        ----------
        name : str
            The state's name (the Panda's ``"default"``, ``"ready"`` …).

        Returns
        -------
        ndarray, shape (dof,)
            ``q`` [rad or m]; joints the state does not give keep their neutral value.

        Raises
        ------
        KinematicsError
            If the robot has no SRDF or no such state (listing the states).
        """
        return named_q(self, name)


def _rebuild(cls: type[Robot], source: Source, edits: tuple[Edit, ...], ee_frame: str,
             dh: DHTable | None, srdf: SRDF | bool) -> Robot:
    """A pickled Robot, made again from its source (see :meth:`Robot.__reduce__`)."""
    return cls(source, ee_frame=ee_frame, dh=dh, edits=edits, srdf=srdf)


def _folders(package_dirs: PackageDirs) -> tuple[Path, ...]:
    """``package_dirs`` as a tuple of paths: None, one folder, or an iterable of folders."""
    if package_dirs is None:
        return ()
    if isinstance(package_dirs, (str, os.PathLike)):
        package_dirs = [package_dirs]
    try:
        return tuple(Path(folder) for folder in package_dirs)
    except TypeError:
        raise URDFError(f"package_dirs must be a folder or a list of folders; got {package_dirs!r:.80}") from None
