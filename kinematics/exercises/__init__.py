"""Exercises of the teaching notebooks: ``kin.exercises.check("04.2", answer)`` says whether an answer is right —
and what is off — without showing the solution.

Each exercise has an id "NN.k" (notebook NN, exercise k). Its checker compares the answer with a hidden
solution that comes from somewhere other than the function a student would call: the chapter's printed
numbers, a derivation by hand written out in the checker, or a second method (a DH table through Pinocchio
against the table multiplied out by hand, closed forms against Pinocchio)::

    >>> import kinematics as kin
    >>> kin.exercises.check("02.4", None).message
    'no answer yet — the area [m²] of the set of points that a planar 2R arm with l1 = l2 = 0.5 m reaches'
    >>> kin.exercises.check("02.4", 0.0)
    ✘ exercise 02.4: a circle has no area — but the arm reaches inside it too, by bending its elbow
    >>> bool(kin.exercises.check("02.4", 3.141592653589793))
    True

* :func:`check`, :func:`describe`, :func:`exercises`, :class:`Feedback`;
* ``notebooks`` — the student edition of the notebooks (solutions removed, generated) and the install cell.
"""

from . import configuration, dh, inverse, mobile, rotations, transforms, velocity
from ._core import REGISTRY, Exercise, Feedback, check, describe, exercises

__all__ = ["REGISTRY", "Exercise", "Feedback", "check", "describe", "exercises"]

_MODULES = (configuration, dh, inverse, mobile, rotations, transforms, velocity)  # imported to register their checkers
