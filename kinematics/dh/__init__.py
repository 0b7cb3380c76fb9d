"""Denavit–Hartenberg tables (chapter §3.7): :class:`DHLink` rows, :class:`DHTable` arms with their
pure-numpy forward kinematics (the cross-check reference) and their URDF, and :func:`dh_transform`."""

from .table import DHLink, DHTable, reserved_names
from .transform import CONVENTIONS, dh_transform

__all__ = ["CONVENTIONS", "DHLink", "DHTable", "dh_transform", "reserved_names"]
