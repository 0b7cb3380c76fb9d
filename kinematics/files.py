"""Reading untrusted files: regular files only, never more than a limit, never blocking.

Every file the package reads on a user's behalf — URDF, description files (TOML) and the files
they refer to, meshes for the viewer — goes through :func:`read_bounded`. A name can hide a FIFO
(which blocks ``open``), a device (``/dev/zero`` reads without end), a folder, or a "regular" file
of a pseudo file system that blocks or never ends (``/proc/kmsg``); each is refused with a
:class:`~kinematics.errors.KinematicsError` (or the subclass the caller asks for) before
anything is read. The file is opened with ``O_NONBLOCK``, so even a FIFO swapped in after the
check cannot block, and is read only up to ``limit`` bytes.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

from .errors import KinematicsError

PSEUDO_FILE_SYSTEMS = ("/proc", "/sys")
"""Folders whose "regular" files the kernel makes up: reads may block (``/proc/kmsg``) or change as they go.
(Devices such as ``/dev/zero`` are refused as what they are: not regular files.)"""
_CHUNK = 1 << 20


def read_bounded(
    path: str | os.PathLike[str], limit: int, what: str, error: type[KinematicsError] = KinematicsError
) -> bytes:
    """Read the bytes of the regular file at ``path``, at most ``limit`` of them, without blocking.

    Parameters
    ----------
    path : str or os.PathLike
        The file; symbolic links are followed.
    limit : int
        The most bytes accepted.
    what : str
        The file's name in messages (``"URDF file 'a.urdf'"``).
    error : type, default KinematicsError
        The KinematicsError subclass raised for every problem.

    Returns
    -------
    bytes
        The file's contents.

    Raises
    ------
    KinematicsError
        (or ``error``) If there is no such file, it is not a regular file (a FIFO, a device, a folder), it lies
        in a pseudo file system (``/proc``, ``/sys``), it is larger than ``limit`` or it cannot be read.
    """
    try:
        real = os.path.realpath(path)
    except (OSError, ValueError) as problem:  # a NUL byte, a name too long, a symlink loop
        raise error(f"cannot read {what}: {_reason(problem)}") from None
    pseudo = next((top for top in PSEUDO_FILE_SYSTEMS if real == top or real.startswith(top + "/")), None)
    if pseudo is not None:
        raise error(f"{what} lies in {pseudo}, whose files the kernel makes up (reading them can block or never "
                    "end); copy it to a regular file first")
    try:
        fd = os.open(real, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOCTTY", 0))
    except FileNotFoundError:
        raise error(f"{what} not found (no such file)") from None
    except (OSError, ValueError) as problem:
        raise error(f"cannot read {what}: {_reason(problem)}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise error(f"{what} is not a regular file (it is {_kind(info.st_mode)})")
        if info.st_size > limit:
            raise error(f"{what} is {info.st_size} bytes; at most {limit} are accepted")
        parts, size = [], 0
        while size <= limit:
            part = os.read(fd, min(_CHUNK, limit + 1 - size))
            if not part:
                break
            parts.append(part)
            size += len(part)
        if size > limit:  # the file grew while it was read, or its size was not what stat said
            raise error(f"{what} holds more than {limit} bytes; at most {limit} are accepted")
        return b"".join(parts)
    except BlockingIOError:
        raise error(f"{what} would block on reading (it is no ordinary file)") from None
    except OSError as problem:
        raise error(f"cannot read {what}: {_reason(problem)}") from None
    finally:
        os.close(fd)


def is_inside(path: str | os.PathLike[str], folder: str | os.PathLike[str]) -> bool:
    """Test whether ``path``, with every symbolic link followed, lies inside ``folder`` (also resolved).

    Parameters
    ----------
    path : str or os.PathLike
        The path to test.
    folder : str or os.PathLike
        The folder.

    Returns
    -------
    bool
        True if it does; False also when either cannot be resolved.
    """
    try:
        return Path(os.path.realpath(path)).is_relative_to(os.path.realpath(folder))
    except (OSError, ValueError):
        return False


def _reason(problem: BaseException) -> str:
    if isinstance(problem, OSError) and problem.errno == errno.ELOOP:
        return "a loop of symbolic links"
    return str(getattr(problem, "strerror", None) or problem)


def _kind(mode: int) -> str:
    kinds = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
             (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))
    return next((name for test, name in kinds if test(mode)), "not a regular file")
