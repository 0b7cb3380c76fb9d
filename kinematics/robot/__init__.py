"""Robots through Pinocchio (chapter §3.6–3.7, §3.9): the :class:`Robot` in user joint coordinates,
:func:`load` from every kind of source, and the DH table read off a robot's chain.

Layers inside: :mod:`.model` (URDF text → Pinocchio model), :mod:`.coordinates` (user ↔ Pinocchio
coordinates, sampling), :mod:`.frames`, :mod:`.chain_fk` (vectorised FK and Jacobians),
:mod:`.configuration_space`, :mod:`.robot` (the Robot), :mod:`.load`, :mod:`.dh_table`.
"""

from .configuration_space import ConfigurationSpace
from .dh_table import dh_from_robot, robot_to_dh
from .load import load, robot_names
from .robot import Robot

__all__ = ["ConfigurationSpace", "Robot", "dh_from_robot", "load", "robot_names", "robot_to_dh"]
