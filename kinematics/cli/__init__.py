"""The ``kinematics`` command line: :func:`main` (the console script), its commands (:mod:`.commands`),
the demo (:mod:`.demo`) and text tables (:mod:`.tables`)."""

from .commands import build_parser, main

__all__ = ["build_parser", "main"]
