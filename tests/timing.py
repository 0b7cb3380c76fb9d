"""A time limit for one test case, shared by the fuzz and hostile-URDF suites."""

import signal
from contextlib import contextmanager


@contextmanager
def time_limit(seconds: float, what: str = "case"):
    """Fail with TimeoutError if the block runs longer than ``seconds`` (interrupts Python code)."""

    def expired(*_):
        raise TimeoutError(f"a {what} ran longer than {seconds} s (a hang)")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
