"""What the IK algorithms read of a robot: one static type for every solver of the package.

The algorithms never import the robot package (the layers run one way); :class:`IKRobot` is the part of
:class:`~kinematics.robot.Robot` they use, so each solver may call the others with the robot it was given.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import Any, Protocol, TypeVar

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

_T = TypeVar("_T")


class IKJoint(Protocol):
    """A joint among a robot's coordinates (:class:`kinematics.robot.coordinates.JointCoordinates`)."""

    @property
    def name(self) -> str: ...

    @property
    def kind(self) -> str: ...

    @property
    def idx_q(self) -> int: ...

    @property
    def idx_v(self) -> int: ...

    @property
    def idx_user(self) -> int: ...

    @property
    def size(self) -> int: ...


class IKCoordinates(Protocol):
    """A robot's coordinates (:class:`kinematics.robot.coordinates.Coordinates`)."""

    @property
    def joints(self) -> Sequence[IKJoint]: ...

    @property
    def lower(self) -> NDArray[np.float64]: ...

    @property
    def upper(self) -> NDArray[np.float64]: ...

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]: ...

    def to_pinocchio(self, q: NDArray[np.float64]) -> NDArray[np.float64]: ...

    def from_pinocchio(self, q_pin: ArrayLike) -> NDArray[np.float64]: ...


class IKChain(Protocol):
    """The batched forward kinematics of one frame's chain (``robot.chain_fk(frame)``)."""

    def __call__(self, Q: NDArray[np.float64]) -> NDArray[np.float64]: ...

    @property
    def has_jacobians(self) -> bool: ...

    def lanes(self, Q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...


class IKRobot(Protocol):
    """The part of :class:`~kinematics.robot.Robot` the IK algorithms use."""

    @property
    def model(self) -> pin.Model: ...

    @property
    def data(self) -> pin.Data: ...

    @property
    def coordinates(self) -> IKCoordinates: ...

    @property
    def dof(self) -> int: ...

    @property
    def name(self) -> str: ...

    @property
    def joint_names(self) -> list[str]: ...

    @property
    def ee_frame(self) -> str: ...

    def frame_id(self, frame: str | None = ..., name: str = ...) -> int: ...

    def check_q(self, q: ArrayLike, name: str = ...) -> NDArray[np.float64]: ...

    def cache(self, key: Hashable, build: Callable[..., _T], *args: Any) -> _T: ...

    def thread_cache(self, key: Hashable, build: Callable[..., _T], *args: Any) -> _T: ...

    def fk_batch(self, Q: ArrayLike, frame: str | None = ...) -> NDArray[np.float64]: ...

    def jacobian_batch(self, Q: ArrayLike, frame: str | None = ..., reference: str = ...) -> NDArray[np.float64]: ...

    def chain_fk(self, frame: str | None = ...) -> IKChain: ...

    def in_collision(self, q: ArrayLike) -> bool: ...

    def in_collision_batch(self, Q: ArrayLike) -> NDArray[np.bool_]: ...
