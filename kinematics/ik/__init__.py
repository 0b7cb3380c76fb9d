"""Inverse kinematics (chapter §3.8–3.9): the numerical solver (:mod:`.solver`) and its seed table
(:mod:`.seeds`), and the self-collision filter every IK entry point applies with ``collision_free=True``
(:mod:`.collision`). Functions of a Robot's public interface; ``robot.ik`` is :func:`solve_ik`."""

from .collision import collision_free_mask, drop_colliding
from .solver import IKResult, solve_ik

__all__ = ["IKResult", "collision_free_mask", "drop_colliding", "solve_ik"]
