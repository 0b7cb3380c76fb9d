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
    """What ``check`` tells a student about one answer, never the solution.

    True in a boolean context exactly when the answer is right (so ``assert check(...)`` works); printed as
    ``✔ exercise NN.k: message`` or ``✘ exercise NN.k: message``.

    Parameters
    ----------
    exercise : str
        The exercise id "NN.k".
    correct : bool
        Whether the answer is right (False for a missing answer).
    message : str
        What the right answer shows, or what is off in a wrong one.
    """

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
    """One registered exercise: its id, what it asks for and the checker of an answer.

    Parameters
    ----------
    id : str
        "NN.k": exercise k of notebook NN.
    title : str
        What the exercise is about.
    expects : str
        The form the answer takes (and the question), shown for a missing answer and by ``describe``.
    checker : callable
        ``checker(answer) -> str``: the message when the answer is right; raises ``Wrong`` with what is off
        when it is not.
    """

    id: str
    title: str
    expects: str
    checker: Callable[[Any], str]

    @property
    def notebook(self) -> str:
        """The notebook "NN" of the exercise: the part of the id before the period."""
        return self.id.split(".")[0]


REGISTRY: dict[str, Exercise] = {}
"""Every exercise by id, filled by the checker modules as they are imported."""


def exercise(id: str, title: str, expects: str) -> Callable[[Callable[[Any], str]], Callable[[Any], str]]:
    """A decorator that registers the function it decorates as the checker of exercise ``id``.

    Parameters
    ----------
    id : str
        The exercise id "NN.k" (notebook NN, exercise k).
    title : str
        What the exercise is about.
    expects : str
        The form the answer takes (and the question).

    Returns
    -------
    callable
        The decorator: it adds an ``Exercise`` to ``REGISTRY`` and returns the checker unchanged; it raises
        KinematicsError when ``id`` is registered already.
    """

    def register(checker: Callable[[Any], str]) -> Callable[[Any], str]:
        if id in REGISTRY:
            raise KinematicsError(f"exercise {id} is registered twice")
        REGISTRY[id] = Exercise(id, title, expects, checker)
        return checker

    return register


def get(exercise: object) -> Exercise:
    """The registered exercise of an id.

    Parameters
    ----------
    exercise : object
        The id, such as "04.2".

    Returns
    -------
    Exercise
        The exercise of ``REGISTRY`` with that id.

    Raises
    ------
    KinematicsError
        If ``exercise`` is not the id of a registered exercise (the message lists the known ids).
    """
    if not isinstance(exercise, str) or exercise not in REGISTRY:
        raise KinematicsError(f"exercise must be one of {sorted(REGISTRY)}; got {exercise!r}")
    return REGISTRY[exercise]


def check(exercise: str, answer: Any) -> Feedback:
    """Check ``answer`` to ``exercise`` ("07.1", …) against its hidden solution.

    A missing answer (None or ``...``) is "not answered yet": not correct, and no error, so a notebook with
    empty answer cells still runs.

    Parameters
    ----------
    exercise : str
        The exercise id "NN.k" (notebook NN, exercise k); ``exercises()`` lists them.
    answer : object
        The student's answer, in the form ``describe(exercise)`` states, or None.

    Returns
    -------
    Feedback
        Right or not, and what is off (a wrong shape, a sign, degrees instead of radians, the pose missed by
        so many millimetres …) without revealing the solution.

    Raises
    ------
    KinematicsError
        If ``exercise`` is not a known exercise id.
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
    """The title of an exercise and the form its answer takes.

    Parameters
    ----------
    exercise : str
        The exercise id "NN.k".

    Returns
    -------
    str
        ``"NN.k title: expects"``.

    Raises
    ------
    KinematicsError
        If ``exercise`` is not a known exercise id.
    """
    item = get(exercise)
    return f"{item.id} {item.title}: {item.expects}"


def exercises(notebook: str | None = None) -> list[str]:
    """The ids of the registered exercises, all or those of one notebook.

    Parameters
    ----------
    notebook : str, optional
        The notebook "NN" ("03"); None lists every exercise.

    Returns
    -------
    list of str
        The ids "NN.k", sorted; empty for a notebook without exercises.
    """
    return sorted(i for i in REGISTRY if notebook is None or REGISTRY[i].notebook == notebook)


# -- helpers for the checkers ----------------------------------------------------------------------------------
def as_array(answer: Any, shape: tuple[int | None, ...], what: str) -> NDArray[np.float64]:
    """An answer as a finite float array of a given shape.

    Parameters
    ----------
    answer : object
        The student's answer.
    shape : tuple of int or None
        The shape wanted; None in it allows any length along that axis.
    what : str
        What the answer is, for the messages ("Δq").

    Returns
    -------
    ndarray
        ``answer`` as a float array of ``shape``.

    Raises
    ------
    Wrong
        If ``answer`` is not numbers, has another shape, or is not finite; the message says what was expected.
    """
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
    """Angles brought into (−π, π], computed here rather than with the package's ``wrap_angle``.

    Parameters
    ----------
    angle : array_like
        Angles [rad].

    Returns
    -------
    ndarray
        The angles plus the multiple of 2π that puts them in (−π, π], of the shape of ``angle``.
    """
    return np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2.0 * np.pi)


def same_angles(a: Any, b: Any, tol: float = 1e-6) -> bool:
    """Whether two arrays of angles agree modulo 2π.

    Parameters
    ----------
    a, b : array_like
        Angles [rad], of shapes that broadcast together.
    tol : float, default 1e-6
        Bound on ``|sin((a − b)/2)|``, about half the angle between them, for every entry.

    Returns
    -------
    bool
        True when every pair of angles agrees within ``tol``.
    """
    return bool(np.all(np.abs(np.sin(0.5 * (np.asarray(a, dtype=float) - np.asarray(b, dtype=float)))) < tol))


def hand_rx(t: float) -> NDArray[np.float64]:
    """Rotation about the x axis, written out independently of ``kinematics.spatial``.

    The matrix of Eq. 3.57.

    Parameters
    ----------
    t : float
        The angle [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        The rotation matrix.
    """
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def hand_ry(t: float) -> NDArray[np.float64]:
    """Rotation about the y axis, written out independently of ``kinematics.spatial``.

    The matrix of Eq. 3.56.

    Parameters
    ----------
    t : float
        The angle [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        The rotation matrix.
    """
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def hand_rz(t: float) -> NDArray[np.float64]:
    """Rotation about the z axis, written out independently of ``kinematics.spatial``.

    The matrix of Eq. 3.55.

    Parameters
    ----------
    t : float
        The angle [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        The rotation matrix.
    """
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


HAND_ROTATIONS = {"X": hand_rx, "Y": hand_ry, "Z": hand_rz}
"""Elementary rotations written out (Eqs. 3.55–3.57), independent of kinematics.spatial."""


def hand_dh(a: float, alpha: float, d: float, theta: float) -> NDArray[np.float64]:
    """The standard DH link transform Rz(θ) Tz(d) Tx(a) Rx(α), written out entry by entry.

    The matrix of Eq. 3.162, independent of ``kinematics.dh``.

    Parameters
    ----------
    a : float
        Link length [m].
    alpha : float
        Link twist α [rad].
    d : float
        Link offset [m].
    theta : float
        Joint angle θ [rad].

    Returns
    -------
    ndarray, shape (4, 4)
        The homogeneous transform of frame {i} in frame {i − 1}.
    """
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])
