"""Inverse kinematics (chapter §3.8–3.9): the numerical solver (:mod:`.solver`) and its seed table
(:mod:`.seeds`); analytic solutions (:mod:`.analytic`, EAIK) and the nearest one (:mod:`.nearest`); many
targets at once (:mod:`.batch`) and paths (:mod:`.path`); the self-collision filter every IK entry point
applies with ``collision_free=True`` (:mod:`.collision`). Functions of a Robot's public interface;
``robot.ik`` is :func:`solve_ik`."""

from .analytic import ik_solutions
from .batch import solve_ik_batch
from .collision import collision_free_mask, drop_colliding
from .path import IKPathResult, solve_ik_path
from .result import IKBatchResult, IKResult
from .solver import solve_ik

__all__ = ["IKBatchResult", "IKPathResult", "IKResult", "collision_free_mask", "drop_colliding", "ik_solutions",
           "solve_ik", "solve_ik_batch", "solve_ik_path"]
