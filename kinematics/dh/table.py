"""Denavit–Hartenberg tables: links, forward kinematics and URDF (chapter §3.7).

Two conventions, one row of four parameters per link:

* ``"standard"`` (the chapter's, Eq. 3.162): ``H_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)``;
* ``"modified"`` (Craig's): ``H_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)``, where row i
  of the table holds ``a_{i−1}, α_{i−1}`` together with ``d_i, θ_i``, as Craig and most
  manufacturers (Franka) print it.

The joint variable ``q_i`` adds to ``θ_i`` (revolute) or ``d_i`` (prismatic) together with
a constant ``offset``; a fixed link has no joint variable. Lengths in metres, angles in
radians. Forward kinematics is ``H = base · H_1(q_1) ⋯ H_n(q_n) · tool`` (Eq. 3.159).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..urdf.read import MAX_MAGNITUDE
from ..validation import check_array, check_choice, check_count, check_name, check_scalar, check_transform
from .transform import CONVENTIONS, dh_rows_transform
from .urdf import table_to_urdf

JOINT_TYPES = ("revolute", "prismatic", "fixed")


def _number(value: object, field: str) -> float:
    if isinstance(value, (bool, str, bytes)):
        raise KinematicsError(f"DHLink {field} must be a real number, got {type(value).__name__} {value!r:.80}")
    return check_scalar(value, f"DHLink {field}")


@dataclass(frozen=True)
class DHLink:
    """One row of a Denavit–Hartenberg table (chapter §3.7): a link and the joint that moves it.

    Immutable; the numbers are stored as floats.

    Parameters
    ----------
    a : float
        Link length [m], along x.
    alpha : float
        Link twist [rad], about x.
    d : float
        Link offset [m], along z.
    theta : float
        Joint angle [rad], about z.
    joint : {"revolute", "prismatic", "fixed"}, default "revolute"
        ``"revolute"``: θ = theta + offset + q; ``"prismatic"``: d = d + offset + q; ``"fixed"``: no joint
        variable.
    offset : float, default 0.0
        Constant added to the joint variable [rad, or m for a prismatic joint]; 0 for a fixed link.
    lower, upper : float, optional
        Limits of q [rad or m]; None is unbounded (and required for a fixed link).
    name : str, optional
        The joint's name (default ``joint<k>`` for the k-th movable link).

    Raises
    ------
    KinematicsError
        If a number is not finite or beyond ±1e9, ``joint`` is not one of the types, a fixed link has an
        offset or limits, ``lower > upper``, or ``name`` is not a valid name.
    """

    a: float
    alpha: float
    d: float
    theta: float
    joint: str = "revolute"
    offset: float = 0.0
    lower: float | None = None
    upper: float | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        for field in ("a", "alpha", "d", "theta", "offset"):
            value = _number(getattr(self, field), field)
            if abs(value) > MAX_MAGNITUDE:  # the URDF it becomes would be refused, with a message naming no field
                raise KinematicsError(f"DHLink {field} must lie within ±{MAX_MAGNITUDE:g} [m or rad]; got {value:g}")
            object.__setattr__(self, field, value)
        check_choice(self.joint, "DHLink joint", JOINT_TYPES)
        for field in ("lower", "upper"):
            value = getattr(self, field)
            if value is not None:
                object.__setattr__(self, field, _number(value, field))
        if self.joint == "fixed" and (self.offset != 0.0 or self.lower is not None or self.upper is not None):
            raise KinematicsError(
                "a fixed DHLink has no joint variable: offset must be 0 and lower/upper None; "
                f"got offset={self.offset}, lower={self.lower}, upper={self.upper}"
            )
        if self.lower is not None and self.upper is not None and self.lower > self.upper:
            raise KinematicsError(f"DHLink lower must be <= upper; got lower={self.lower} > upper={self.upper}")
        if self.name is not None:
            check_name(self.name, "DHLink name")

    @property
    def movable(self) -> bool:
        """True for revolute and prismatic links, which carry one joint coordinate."""
        return self.joint != "fixed"


class DHTable:
    """A serial arm given by Denavit–Hartenberg rows (chapter §3.7).

    Forward kinematics is ``H = base · H_1(q_1) ⋯ H_n(q_n) · tool`` (chapter Eq. 3.159), each ``H_i`` the
    transform of its row in the table's convention (see the module docstring). The table is immutable and
    its array properties return copies.

    Parameters
    ----------
    links : iterable of DHLink
        The rows, from the base out; at least one.
    convention : {"standard", "modified"}, default "standard"
        ``"standard"``, the chapter's ``Rz(θ) Tz(d) Tx(a) Rx(α)`` (Eq. 3.162), or ``"modified"`` (Craig's)
        ``Rx(α) Tx(a) Rz(θ) Tz(d)``, whose row i holds ``a_{i−1}, α_{i−1}, d_i, θ_i``.
    name : str, default "dh_robot"
        The robot's name (also the URDF's).
    base : array_like, shape (4, 4), optional
        Pose of frame {0} in the world; None is the identity.
    tool : array_like, shape (4, 4), optional
        Pose of the tool in frame {n}; None for no tool.

    Raises
    ------
    KinematicsError
        If ``links`` is empty or holds something other than DHLink, ``convention`` is not one of the
        choices, ``base`` or ``tool`` is not a homogeneous transform, or joint names repeat or clash with the
        names ``to_urdf`` generates.

    Examples
    --------
    >>> arm = DHTable([DHLink(0.5, 0, 0, 0), DHLink(0.5, 0, 0, 0)], name="planar_2r")
    >>> arm.fk([np.pi / 2, 0.0])[:2, 3].round(12)
    array([0., 1.])
    """

    def __init__(
        self,
        links: Iterable[DHLink],
        convention: str = "standard",
        name: str = "dh_robot",
        base: ArrayLike | None = None,
        tool: ArrayLike | None = None,
    ) -> None:
        try:
            links = tuple(links)
        except TypeError:
            raise KinematicsError(f"links must be a sequence of DHLink, got {type(links).__name__}") from None
        if not links:
            raise KinematicsError("links must hold at least one DHLink, got an empty sequence")
        for i, link in enumerate(links):
            if not isinstance(link, DHLink):
                raise KinematicsError(f"links[{i}] must be a DHLink, got {type(link).__name__} {link!r:.80}")
        self._links = links
        self._convention = check_choice(convention, "convention", CONVENTIONS)
        self._name = check_name(name, "name")
        self._base = np.eye(4) if base is None else _single_transform(base, "base")
        self._tool = None if tool is None else _single_transform(tool, "tool")
        movable = [link for link in links if link.movable]
        self._joint_names = tuple(link.name or f"joint{k + 1}" for k, link in enumerate(movable))
        _check_unique_names(self)

    @property
    def links(self) -> tuple[DHLink, ...]:
        """The rows of the table, in order."""
        return self._links

    @property
    def convention(self) -> str:
        """The convention of the rows, ``"standard"`` or ``"modified"``."""
        return self._convention

    @property
    def name(self) -> str:
        """The robot's name."""
        return self._name

    @property
    def base(self) -> NDArray[np.float64]:
        """Pose ``(4, 4)`` of frame {0} in the world."""
        return self._base.copy()

    @property
    def tool(self) -> NDArray[np.float64] | None:
        """Pose ``(4, 4)`` of the tool in frame {n}, or None when the table has no tool."""
        return None if self._tool is None else self._tool.copy()

    @property
    def dof(self) -> int:
        """Number of joint coordinates (movable links)."""
        return len(self._joint_names)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """One name per coordinate of q: ``link.name``, or ``joint<k>`` for the k-th movable link."""
        return self._joint_names

    @property
    def lower(self) -> NDArray[np.float64]:
        """Lower joint limits ``(dof,)`` [rad or m], −inf where unbounded."""
        return np.array([-np.inf if l.lower is None else l.lower for l in self._links if l.movable])

    @property
    def upper(self) -> NDArray[np.float64]:
        """Upper joint limits ``(dof,)`` [rad or m], +inf where unbounded."""
        return np.array([np.inf if l.upper is None else l.upper for l in self._links if l.movable])

    @property
    def ee_frame(self) -> str:
        """Name of the end-effector link in ``to_urdf()``: ``"tool"`` if a tool is given, else ``frame_<n>``."""
        return "tool" if self._tool is not None else f"frame_{len(self._links)}"

    def link_transforms(self, q: ArrayLike) -> list[NDArray[np.float64]]:
        """The transform ``H_i(q_i)`` of every link, frame {i−1} ← frame {i}.

        Parameters
        ----------
        q : array_like, shape (dof,) or (N, dof)
            Joint coordinates [rad or m], one per movable link.

        Returns
        -------
        list of ndarray
            One array per link (fixed links included), ``(4, 4)`` or ``(N, 4, 4)``.

        Raises
        ------
        KinematicsError
            If ``q`` is not finite or does not hold ``dof`` values per configuration.
        """
        q = self._check_q(q)
        batch = q.shape[:-1]
        out, k = [], 0
        for link in self._links:
            theta, d = np.full(batch, link.theta), np.full(batch, link.d)
            if link.joint == "revolute":
                theta = theta + link.offset + q[..., k]
            elif link.joint == "prismatic":
                d = d + link.offset + q[..., k]
            k += link.movable
            out.append(
                dh_rows_transform(np.full(batch, link.a), np.full(batch, link.alpha), d, theta, self._convention)
            )
        return out

    def frames(self, q: ArrayLike) -> list[NDArray[np.float64]]:
        """The n + 1 DH frames {0} … {n} in world coordinates (base applied, tool not).

        Parameters
        ----------
        q : array_like, shape (dof,) or (N, dof)
            Joint coordinates [rad or m].

        Returns
        -------
        list of ndarray
            ``n + 1`` poses, ``(4, 4)`` or ``(N, 4, 4)``.

        Raises
        ------
        KinematicsError
            If ``q`` is not finite or does not hold ``dof`` values per configuration.
        """
        transforms = self.link_transforms(q)
        current = np.broadcast_to(self._base, transforms[0].shape).copy()
        out = [current]
        for H in transforms:
            current = current @ H
            out.append(current)
        return out

    def fk(self, q: ArrayLike) -> NDArray[np.float64]:
        """Forward kinematics of the table by its DH transforms, pure numpy.

        ``base · H_1(q_1) ⋯ H_n(q_n) · tool`` (chapter Eq. 3.159): the reference that cross-checks Pinocchio.

        Parameters
        ----------
        q : array_like, shape (dof,) or (N, dof)
            Joint coordinates [rad or m].

        Returns
        -------
        ndarray, shape (4, 4) or (N, 4, 4)
            Pose of the tool (of frame {n} without one) in the world.

        Raises
        ------
        KinematicsError
            If ``q`` is not finite or does not hold ``dof`` values per configuration.
        """
        H = self.frames(q)[-1]
        return H if self._tool is None else H @ self._tool

    def to_urdf(self) -> str:
        """URDF text of the table, one link per DH frame.

        The links are ``frame_0`` … ``frame_n`` (and ``tool``), under ``base_link``; Pinocchio and yourdfpy
        both load it (layout in ``kinematics.dh.urdf``).

        Returns
        -------
        str
            The URDF document.
        """
        return table_to_urdf(self)

    def _check_q(self, q: ArrayLike) -> NDArray[np.float64]:
        try:
            shape = np.shape(q)
        except ValueError:  # a ragged list
            shape = ()
        if len(shape) not in (1, 2) or shape[-1] != self.dof:
            raise KinematicsError(
                f"q must hold one value per degree of freedom, shape ({self.dof},) or (N, {self.dof}) "
                f"for dof = {self.dof}; got shape {shape}"
            )
        return check_array(q, "q", (self.dof,))

    def __repr__(self) -> str:
        return (
            f"DHTable(name={self._name!r}, convention={self._convention!r}, dof={self.dof}, "
            f"links={len(self._links)})"
        )


def _single_transform(value: ArrayLike, name: str) -> NDArray[np.float64]:
    shape: tuple[int, ...] | str
    try:
        shape = np.shape(value)
    except ValueError:  # a ragged list
        shape = "ragged"
    if shape != (4, 4):
        raise KinematicsError(f"{name} must be a 4×4 homogeneous transform, got shape {shape}")
    return check_transform(value, name).copy()


def reserved_names(n_links: int) -> set[str]:
    """URDF link and joint names that ``to_urdf`` generates for a table of ``n_links`` links.

    Parameters
    ----------
    n_links : int
        Number of rows of the table.

    Returns
    -------
    set of str
        ``base_link``, ``tool``, ``tool_joint`` and ``frame_<k>``, ``frame_<k>_joint``, ``link_<k>``.
    """
    n_links = check_count(n_links, "n_links", 0)
    names = {"base_link", "tool", "tool_joint"}
    for i in range(n_links + 1):
        names |= {f"frame_{i}", f"frame_{i}_joint", f"link_{i}"}
    return names


def _check_unique_names(table: DHTable) -> None:
    """Joint names (movable and fixed links) must be unique and distinct from the generated names."""
    reserved = reserved_names(len(table.links))
    seen: set[str] = set()
    for i, link in enumerate(table.links):
        if link.name is None:
            continue
        if link.name in reserved:
            raise KinematicsError(
                f"links[{i}] name {link.name!r} is reserved for the URDF frames; choose a name other than "
                "base_link, tool, tool_joint, frame_<k>, frame_<k>_joint, link_<k>"
            )
        if link.name in seen:
            raise KinematicsError(f"links[{i}] name {link.name!r:.80} is used twice; joint names must be unique")
        seen.add(link.name)
    movable = [link for link in table.links if link.movable]
    defaults = {f"joint{k + 1}" for k, link in enumerate(movable) if link.name is None}
    clash = sorted(defaults & seen)
    if clash:
        raise KinematicsError(f"link name {clash[0]!r:.80} clashes with the default name of another movable link")
