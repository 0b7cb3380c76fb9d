"""Inverse kinematics (chapter §3.8–3.9): the numerical solver (:mod:`.solver`) and its seed table
(:mod:`.seeds`). Functions of a Robot's public interface; ``robot.ik`` is :func:`solve_ik`."""

from .solver import IKResult, solve_ik

__all__ = ["IKResult", "solve_ik"]
