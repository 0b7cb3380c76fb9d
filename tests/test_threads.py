"""Threads and forks: what one process shares — a Robot, file descriptor 2, a viewer server — stays right.

* One Robot used from several threads at once gives every call the answer it gives alone
  (the reference: the same calls made first in one thread).
* Robots loaded from several threads at once leave the process's stderr where it was (urdfdom's
  output is captured by redirecting fd 2, which belongs to the whole process).
* A child made by ``os.fork()`` that exits normally (running the ``atexit`` hooks it inherited)
  leaves its parent's viewer server running.

The process-level cases run in a subprocess, whose exit status and output are checked.
"""

import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import numpy as np

import kinematics as kin

ROOT = Path(__file__).resolve().parent.parent
THREADS = 8
CALLS = 300
SUBPROCESS_SECONDS = 120


def _run(body: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(body)], capture_output=True, text=True,
                          timeout=SUBPROCESS_SECONDS, cwd=ROOT)


def test_one_robot_shared_by_threads_gives_each_call_its_own_answer(panda):
    """fk, fk_frames and jacobian from 8 threads at once, on different q, against the answers of one thread."""
    rng = np.random.default_rng(18)
    Q = panda.random_q_batch(CALLS, rng)
    frames = ["panda_link3", None, "panda_hand"]
    expected = [(panda.fk(q, frames[k % 3]), panda.jacobian(q), panda.fk_frames(q)["panda_link5"])
                for k, q in enumerate(Q)]
    start, wrong = threading.Barrier(THREADS), []

    def work(offset: int) -> None:
        start.wait()
        for step in range(CALLS):
            k = (offset * 37 + step) % CALLS  # every thread walks the samples from another place
            H, J, H5 = panda.fk(Q[k], frames[k % 3]), panda.jacobian(Q[k]), panda.fk_frames(Q[k])["panda_link5"]
            for got, want in zip((H, J, H5), expected[k], strict=True):
                if not np.array_equal(got, want):
                    wrong.append((offset, k))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(THREADS)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert wrong == [], f"{len(wrong)} of {THREADS * CALLS * 3} answers were another call's"


def test_robots_loaded_from_several_threads_leave_stderr_in_place():
    """Before serialising the redirect, fd 2 ended up on a deleted temporary file and the marker was lost."""
    done = _run("""
        import os, sys, threading
        import kinematics as kin
        text = open("urdf/planar_2r.urdf").read()
        before = os.fstat(2)
        def work():
            for _ in range(25):
                kin.Robot.from_urdf(text)
        threads = [threading.Thread(target=work) for _ in range(8)]
        for t in threads: t.start()
        for t in threads: t.join()
        after = os.fstat(2)
        print("same", (before.st_dev, before.st_ino) == (after.st_dev, after.st_ino))
        os.write(2, b"MARKER on stderr\\n")
        print("same fd 2 for Python:", sys.stderr.fileno() == 2)
    """)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "same True" in done.stdout
    assert "MARKER on stderr" in done.stderr


def test_urdfdom_errors_still_become_the_message_when_threads_load_at_once():
    """The capture works under the lock: a URDF only urdfdom refuses (no robot name), loaded from 4 threads at
    once with a good one, gives urdfdom's own words every time."""
    good = (ROOT / "urdf" / "planar_2r.urdf").read_text()
    bad = (ROOT / "tests" / "data" / "hostile" / "robot_without_name.urdf").read_text()
    messages, start = [], threading.Barrier(4)

    def work() -> None:
        start.wait()
        for _ in range(10):
            kin.Robot.from_urdf(good)
            try:
                kin.Robot.from_urdf(bad)
            except kin.URDFError as error:
                messages.append(str(error))

    threads = [threading.Thread(target=work) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(messages) == 40
    assert all("No name given for the robot" in message for message in messages), set(messages)


def test_a_forked_child_that_exits_normally_leaves_the_parents_server_running():
    done = _run("""
        import os, sys, urllib.request
        from kinematics.viewer.server import Server
        server = Server()
        pid = os.fork()
        if pid == 0:
            sys.exit(0)  # a normal exit: the inherited atexit hooks run, the server's among them
        _, status = os.waitpid(pid, 0)
        print("child status", os.waitstatus_to_exitcode(status))
        print("server running", server.process.poll() is None)
        with urllib.request.urlopen(server.url, timeout=10) as page:
            print("page", page.status)
        server.close()
        print("closed by the owner", server.process.poll() is not None)
    """)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "child status 0" in done.stdout
    assert "server running True" in done.stdout and "page 200" in done.stdout
    assert "closed by the owner True" in done.stdout
