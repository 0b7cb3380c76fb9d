"""How deep a URDF tree may be: Pinocchio's parser recurses once per joint and has no guard.

urdfdom and Pinocchio's ``buildModelFromXML`` walk the tree recursively, one level per joint
from the root to the deepest link, fixed joints included. Measured with Pinocchio 3.x/4.x on
x86-64: about 2.2 KiB of C stack per level, so a chain of about 3,770 joints overflows the
default 8 MiB stack and the process dies with SIGSEGV (exit 139) — 470 joints do on a 1 MiB
thread stack, 900 on a 2 MiB one. A tree is therefore refused before Pinocchio sees it when it
is deeper than :func:`tree_depth_limit`: :data:`MAX_TREE_DEPTH`, or fewer when the calling
thread's stack holds fewer levels of :data:`STACK_PER_JOINT` bytes (twice the measured need).
"""

from __future__ import annotations

import threading

MAX_TREE_DEPTH = 1000
"""Most joints on one path from the root (the deepest robots of example-robot-data, tiago and tiago_dual, have 21)."""
STACK_PER_JOINT = 4096
"""[bytes] Stack allowed per tree level in :func:`tree_depth_limit`: twice the ~2.2 KiB measured."""
UNLIMITED_MAIN_STACK = 64 * 2**20
"""[bytes] Stack assumed for the main thread when its limit (``ulimit -s``) is unlimited."""
DEFAULT_THREAD_STACK = 2 * 2**20
"""[bytes] glibc's stack for a new thread when ``ulimit -s`` is unlimited (else it is that limit)."""


def stack_bytes() -> int:
    """The calling thread's stack size [bytes], as far as it can be known: the main thread's limit
    (``RLIMIT_STACK``), else the size ``threading.stack_size`` set, else glibc's default for new threads."""
    try:
        import resource
    except ImportError:  # pragma: no cover  (not a Unix): nothing better to go on than the usual size
        return 8 * 2**20
    soft = resource.getrlimit(resource.RLIMIT_STACK)[0]
    unlimited = soft == resource.RLIM_INFINITY or soft < 0
    if threading.current_thread() is threading.main_thread():
        return UNLIMITED_MAIN_STACK if unlimited else soft
    return threading.stack_size() or (DEFAULT_THREAD_STACK if unlimited else soft)


def tree_depth_limit() -> int:
    """Most joints on one root-to-leaf path that the calling thread may hand to Pinocchio."""
    return min(MAX_TREE_DEPTH, stack_bytes() // STACK_PER_JOINT)
