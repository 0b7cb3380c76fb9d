"""The Pinocchio model of validated URDF text: urdfdom's stderr becomes the error message.

urdfdom writes its complaints to the process's file descriptor 2, not to Python: the build runs
with fd 2 redirected into a temporary file, whose text becomes the :class:`~kinematics.errors.URDFError`.
File descriptor 2 belongs to the whole process, so builds take turns (:data:`STDERR_LOCK`): two
threads that saved and restored it at once could leave it pointing at a deleted temporary file,
and the process's stderr lost for good. (While a build runs, what other threads write to fd 2
goes into that file too; a build takes milliseconds.)
"""

from __future__ import annotations

import os
import tempfile
import threading
from typing import Literal

import pinocchio as pin

from ..errors import URDFError
from ..urdf import parse_urdf


def build_model(text: str) -> pin.Model:
    """Pinocchio model of validated URDF ``text``; urdfdom's stderr becomes the URDFError message."""
    parse_urdf(text)
    with captured_stderr() as captured:
        try:
            model = pin.buildModelFromXML(text)
        except Exception as error:  # urdfdom and Pinocchio errors arrive as several Python types
            detail = " ".join(captured.read().split()) or str(error)
            if len(detail) > 1000:
                detail = detail[:1000] + " ..."
            raise URDFError(f"Pinocchio could not build a model from the URDF: {detail}") from None
    return model


STDERR_LOCK = threading.Lock()
"""Held while fd 2 is redirected: one redirect at a time in the process."""


def _new_lock_after_fork() -> None:  # a fork while another thread held the lock would leave the child's held
    global STDERR_LOCK
    STDERR_LOCK = threading.Lock()


os.register_at_fork(after_in_child=_new_lock_after_fork)


class captured_stderr:
    """Redirect the process's file descriptor 2 (where urdfdom writes) into a temporary file, one thread at a
    time (:data:`STDERR_LOCK`)."""

    def __enter__(self) -> captured_stderr:
        self._lock = STDERR_LOCK
        self._lock.acquire()
        try:
            self._file = tempfile.TemporaryFile()
            self._saved = os.dup(2)
            os.dup2(self._file.fileno(), 2)
        except BaseException:
            self._lock.release()
            raise
        return self

    def read(self) -> str:
        self._file.flush()
        self._file.seek(0)
        return self._file.read(64 * 1024).decode("utf-8", errors="replace")

    def __exit__(self, *exc: object) -> Literal[False]:
        try:
            os.dup2(self._saved, 2)
            os.close(self._saved)
            self._file.close()
        finally:
            self._lock.release()
        return False
