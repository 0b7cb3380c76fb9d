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

MAX_TREE_DEPTH = 1000
"""Most joints on one path from the root (the deepest robots of example-robot-data, tiago and tiago_dual, have 21)."""
STACK_PER_JOINT = 4096
"""[bytes] Stack allowed per tree level in :func:`tree_depth_limit`: twice the ~2.2 KiB measured."""
UNLIMITED_MAIN_STACK = 64 * 2**20
"""[bytes] Stack assumed for the main thread when its limit (``ulimit -s``) is unlimited."""
DEFAULT_THREAD_STACK = 2 * 2**20
"""[bytes] glibc's stack for a new thread when ``ulimit -s`` is unlimited (else it is that limit); used only
where the C library cannot be asked."""


def stack_bytes() -> int:
    """The calling thread's stack size [bytes].

    What the C library says (``pthread_getattr_np``), or, where it cannot be asked, the main thread's limit
    (``RLIMIT_STACK``) and glibc's default for other threads.

    Returns
    -------
    int
        The stack size in bytes.
    """
    size = _pthread_stack_size()
    if size:
        return size
    try:
        import resource
    except ImportError:  # pragma: no cover  (not a Unix): nothing better to go on than the usual size
        return 8 * 2**20
    import threading

    soft = resource.getrlimit(resource.RLIMIT_STACK)[0]
    unlimited = soft == resource.RLIM_INFINITY or soft < 0
    if threading.current_thread() is threading.main_thread():
        return UNLIMITED_MAIN_STACK if unlimited else soft
    return DEFAULT_THREAD_STACK if unlimited else soft  # (threading.stack_size() cannot be read without resetting it)


def _pthread_stack_size() -> int:
    """The calling thread's stack size from glibc's ``pthread_getattr_np``, or 0 where that is not available."""
    try:
        import ctypes

        libc = ctypes.CDLL(None)
        libc.pthread_self.restype = ctypes.c_ulong
        attributes = ctypes.create_string_buffer(256)  # a pthread_attr_t: 56 bytes on x86-64, 64 on arm64
        if libc.pthread_getattr_np(ctypes.c_ulong(libc.pthread_self()), attributes) != 0:
            return 0
        try:
            base, size = ctypes.c_void_p(), ctypes.c_size_t()
            if libc.pthread_attr_getstack(attributes, ctypes.byref(base), ctypes.byref(size)) != 0:
                return 0
            return int(size.value)
        finally:
            libc.pthread_attr_destroy(attributes)
    except (OSError, AttributeError, ValueError):  # no C library to ask, or no such function in it
        return 0


def tree_depth_limit() -> int:
    """Most joints on one root-to-leaf path that the calling thread may hand to Pinocchio.

    Returns
    -------
    int
        ``min(MAX_TREE_DEPTH, stack_bytes() // STACK_PER_JOINT)``.
    """
    return min(MAX_TREE_DEPTH, stack_bytes() // STACK_PER_JOINT)
