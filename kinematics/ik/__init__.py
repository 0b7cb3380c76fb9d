"""Inverse kinematics (chapter §3.8–3.9): the numerical solver (:mod:`.solver`) and its seed table
(:mod:`.seeds`); analytic solutions (:mod:`.analytic`, EAIK) and the nearest one (:mod:`.nearest`); many
targets at once (:mod:`.batch`) and paths (:mod:`.path`). Functions of a Robot's public interface; ``robot.ik`` is
:func:`solve_ik`."""

from .analytic import ik_solutions
from .batch import solve_ik_batch
from .path import IKPathResult, solve_ik_path
from .result import IKBatchResult, IKResult
from .solver import solve_ik

__all__ = ["IKBatchResult", "IKPathResult", "IKResult", "ik_solutions", "solve_ik", "solve_ik_batch", "solve_ik_path"]
