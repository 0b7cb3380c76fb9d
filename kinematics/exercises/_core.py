"""The exercise registry: ``check(exercise, answer)`` runs the exercise's checker against its hidden solution."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import KinematicsError


@dataclass(frozen=True)
class Feedback:
    """What :func:`check` tells a student: ``correct``, and a ``message`` saying what is right or what is off —
    never the solution. True in a boolean context exactly when the answer is right (so ``assert check(...)``)."""

    exercise: str
    correct: bool
    message: str

    def __bool__(self) -> bool:
        return self.correct

    def __str__(self) -> str:
        return f"{'✔' if self.correct else '✘'} exercise {self.exercise}: {self.message}"

    def __repr__(self) -> str:
        return str(self)

    def _repr_markdown_(self) -> str:
        colour = "#2ca02c" if self.correct else "#d62728"
        mark = "✔ correct" if self.correct else "✘ not yet"
        return f'<span style="color:{colour}"><b>{mark}</b></span> (exercise {self.exercise}): {self.message}'


class Wrong(Exception):
    """Raised inside a checker: the answer is wrong, and the message says how."""


@dataclass(frozen=True)
class Exercise:
    """One exercise: ``id`` "NN.k" (notebook NN, exercise k), ``title``, ``expects`` (the form of the answer) and
    the ``checker`` (answer → a message when right; raises :class:`Wrong` when not)."""

    id: str
    title: str
    expects: str
    checker: Callable[[Any], str]

    @property
    def notebook(self) -> str:
        return self.id.split(".")[0]


REGISTRY: dict[str, Exercise] = {}
"""Every exercise by id, filled by the checker modules as they are imported."""


def exercise(id: str, title: str, expects: str) -> Callable[[Callable[[Any], str]], Callable[[Any], str]]:
    """Register ``checker`` as the checker of exercise ``id``."""

    def register(checker: Callable[[Any], str]) -> Callable[[Any], str]:
        if id in REGISTRY:
            raise KinematicsError(f"exercise {id} is registered twice")
        REGISTRY[id] = Exercise(id, title, expects, checker)
        return checker

    return register


def get(exercise: object) -> Exercise:
    """The exercise ``exercise`` ("04.2"); KinematicsError listing the known ids otherwise."""
    if not isinstance(exercise, str) or exercise not in REGISTRY:
        raise KinematicsError(f"exercise must be one of {sorted(REGISTRY)}; got {exercise!r}")
    return REGISTRY[exercise]


def check(exercise: str, answer: Any) -> Feedback:
    """Check ``answer`` to ``exercise`` ("07.1", …) against its hidden solution.

    Returns a :class:`Feedback`: right or not, and what is off (a wrong shape, a sign, degrees instead of
    radians, the pose missed by so many millimetres …), without revealing the solution. ``answer=None`` means
    "not answered yet" (not correct, no error), so a notebook with empty answer cells still runs. An unknown
    exercise id is a KinematicsError.
    """
    item = get(exercise)
    if answer is None or answer is Ellipsis:
        return Feedback(item.id, False, f"no answer yet — {item.expects}")
    try:
        message = item.checker(answer)
    except Wrong as wrong:
        return Feedback(item.id, False, str(wrong))
    return Feedback(item.id, True, message)


def describe(exercise: str) -> str:
    """The title of ``exercise`` and the form its answer takes."""
    item = get(exercise)
    return f"{item.id} {item.title}: {item.expects}"


def exercises(notebook: str | None = None) -> list[str]:
    """The ids of every exercise, or of those of ``notebook`` ("03")."""
    return sorted(i for i in REGISTRY if notebook is None or REGISTRY[i].notebook == notebook)


# -- helpers for the checkers ----------------------------------------------------------------------------------
def as_array(answer: Any, shape: tuple[int | None, ...], what: str) -> NDArray[np.float64]:
    """``answer`` as a float array of ``shape`` (None: any length), or :class:`Wrong` saying what was expected."""
    try:
        array = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        raise Wrong(f"{what} must be numbers of shape {_shape(shape)}; got {type(answer).__name__}") from None
    if array.ndim != len(shape) or any(n is not None and n != m for n, m in zip(shape, array.shape, strict=True)):
        raise Wrong(f"{what} must have shape {_shape(shape)}; got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise Wrong(f"{what} must be finite numbers; got {array.tolist()}")
    return array


def _shape(shape: tuple[int | None, ...]) -> str:
    return "(" + ", ".join("n" if n is None else str(n) for n in shape) + ("," if len(shape) == 1 else "") + ")"


def wrap(angle: Any) -> NDArray[np.float64]:
    """Angles into (−π, π], computed here (not with the package's wrap_angle, which the exercises check)."""
    return np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2.0 * np.pi)


def same_angles(a: Any, b: Any, tol: float = 1e-6) -> bool:
    """Whether two arrays of angles agree modulo 2π."""
    return bool(np.all(np.abs(np.sin(0.5 * (np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))) < tol))


def hand_rx(t: float) -> NDArray[np.float64]:
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def hand_ry(t: float) -> NDArray[np.float64]:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def hand_rz(t: float) -> NDArray[np.float64]:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


HAND_ROTATIONS = {"X": hand_rx, "Y": hand_ry, "Z": hand_rz}
"""Elementary rotations written out (Eqs. 3.55–3.57), independent of kinematics.spatial."""


def hand_dh(a: float, alpha: float, d: float, theta: float) -> NDArray[np.float64]:
    """The standard DH link transform, Eq. 3.162 written out entry by entry."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])
