"""Deep URDF trees: Pinocchio's parser recurses once per joint and used to kill the process (SIGSEGV).

Measured (see :mod:`kinematics.urdf.depth`): a chain of about 3,770 joints, fixed or moving,
overflows the default 8 MiB stack inside ``buildModelFromXML``; about 470 overflow a 1 MiB
thread stack. Each shape near the limit is loaded in a process of its own, whose exit status
must be 0 whatever happens (a crash would be -11 / 139): trees up to the depth limit load and
compute, deeper ones raise URDFError before Pinocchio sees them — the issue's 515 KB file of 4,000
fixed joints included.
"""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import kinematics as kin
from kinematics.urdf.depth import MAX_TREE_DEPTH, STACK_PER_JOINT

ROOT = Path(__file__).resolve().parent.parent
SUBPROCESS_SECONDS = 180

WORKER = textwrap.dedent(r"""
    import json, resource, sys, threading
    cases, stack, in_thread = json.loads(sys.argv[1]), int(sys.argv[2]), sys.argv[3] == "thread"

    def urdf(shape, depth):
        def joint(i, parent, child, kind):
            moving = ('<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
                      if kind == "revolute" else "")
            return (f'<joint name="j{child}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                    f'<origin xyz="0.001 0 0" rpy="0 0 0.01"/>{moving}</joint>')
        links, joints = ['<link name="root"/>'], []
        branches = 4 if shape == "tree" else 1
        for b in range(branches):
            parent = "root"
            for i in range(depth):
                child = f"b{b}_{i}"
                period = max(depth // 120, 1)  # 120 moving joints spread along the chain (at most 128 DOF)
                kind = "revolute" if shape == "mixed" and i % period == 0 and i // period < 120 else "fixed"
                links.append(f'<link name="{child}"/>')
                joints.append(joint(i, parent, child, kind))
                parent = child
        return f'<robot name="{shape}">{"".join(links)}{"".join(joints)}</robot>'

    def run():
        import kinematics as kin
        from kinematics.urdf.depth import tree_depth_limit
        for name, shape, depth in cases:
            depth = tree_depth_limit() if depth == "limit" else depth  # as this thread's stack allows
            try:
                robot = kin.load(urdf(shape, depth))
                H = robot.fk(robot.random_q(0))
                report = {"loaded": True, "depth": depth, "dof": robot.dof, "frames": len(robot.frame_names),
                          "H": H.tolist()}
            except kin.KinematicsError as error:
                report = {"loaded": False, "error": type(error).__name__, "message": str(error)}
            print(json.dumps([name, report]), flush=True)

    if stack and not in_thread:
        resource.setrlimit(resource.RLIMIT_STACK, (stack, resource.getrlimit(resource.RLIMIT_STACK)[1]))
    if in_thread:
        if stack:
            threading.stack_size(stack)
        worker = threading.Thread(target=run)
        worker.start()
        worker.join()
    else:
        run()
""")


PROCESSES = [  # (stack [bytes], in the main thread or a new one, cases (name, shape, depth)); 0: the usual stack
    (0, "main", [("fixed at the limit", "fixed", MAX_TREE_DEPTH)]),
    (0, "main", [("mixed at the limit", "mixed", MAX_TREE_DEPTH)]),
    (0, "main", [("tree at the limit", "tree", MAX_TREE_DEPTH)]),
    (0, "main", [("fixed above the limit", "fixed", MAX_TREE_DEPTH + 1), ("fixed 4000", "fixed", 4000),
                 ("mixed 3800", "mixed", 3800), ("tree above the limit", "tree", MAX_TREE_DEPTH + 1)]),
    *[(2**20, where, [(f"1 MiB {where} stack at its limit", "fixed", "limit"),
                      (f"1 MiB {where} stack, 460", "fixed", 460)]) for where in ("main", "thread")],
]
CASES = {name: (shape, depth) for _, _, cases in PROCESSES for name, shape, depth in cases}


@pytest.fixture(scope="module")
def reports():
    """Every process run (two at a time): case name -> (exit status of its process, its report or stderr)."""
    out, pending = {}, list(PROCESSES)
    running: list[tuple[list, subprocess.Popen]] = []
    while pending or running:
        while pending and len(running) < 2:
            stack, where, cases = pending.pop(0)
            command = [sys.executable, "-c", WORKER, json.dumps(cases), str(stack), where]
            running.append((cases, subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                                    text=True, cwd=ROOT)))
        cases, process = running.pop(0)
        stdout, stderr = process.communicate(timeout=SUBPROCESS_SECONDS)
        found = dict(json.loads(line) for line in stdout.splitlines())
        for name, _, _ in cases:
            out[name] = (process.returncode, found.get(name, stderr[-1500:]))
    return out


def load_in_a_process(reports: dict, name: str) -> dict:
    """The report of case ``name``; its process must have ended with status 0 (a crash is -11)."""
    status, report = reports[name]
    assert status == 0, f"{name}: exit status {status}: {report}"
    return report


def expected_pose(depth: int) -> np.ndarray:
    """The tip of the fixed chain: ``depth`` times the same joint placement (x 1 mm, yaw 0.01 rad), by hand."""
    c, s = np.cos(0.01), np.sin(0.01)
    step = np.array([[c, -s, 0, 0.001], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    return np.linalg.matrix_power(step, depth)


@pytest.mark.parametrize("name", [name for name in CASES if name.endswith("at the limit")])
def test_trees_as_deep_as_the_limit_load_and_compute(reports, name):
    report = load_in_a_process(reports, name)
    assert report["loaded"], report
    shape, depth = CASES[name]
    if shape == "fixed":
        np.testing.assert_allclose(report["H"], expected_pose(depth), atol=1e-12)
    if shape == "mixed":
        assert report["dof"] == 120
    if shape == "tree":
        assert report["frames"] == 2 * 4 * depth + 1  # a body and a joint frame per link, and the root


@pytest.mark.parametrize("name", ["fixed above the limit", "fixed 4000", "mixed 3800",
                                  "tree above the limit"])
def test_deeper_trees_are_refused_before_pinocchio_sees_them(reports, name):
    """4,000 fixed joints (the issue's 515 KB file) and 3,800 with moving ones used to end in SIGSEGV."""
    report = load_in_a_process(reports, name)
    assert report == {"loaded": False, "error": "URDFError", "message": report["message"]}
    depth = CASES[name][1]
    assert f"{depth} joints deep" in report["message"] and f"at most {MAX_TREE_DEPTH}" in report["message"]


@pytest.mark.parametrize("where", ["main", "thread"])
def test_a_smaller_stack_lowers_the_limit_to_what_it_holds(reports, where):
    """With 1 MiB of stack (``ulimit -s 1024``, or ``threading.stack_size``) Pinocchio dies near 470 joints:
    the limit becomes 1 MiB / STACK_PER_JOINT = 256 (255 where the C library counts the guard page out)."""
    at_limit = load_in_a_process(reports, f"1 MiB {where} stack at its limit")
    assert at_limit["loaded"] and 2**20 // STACK_PER_JOINT - 2 <= at_limit["depth"] <= 2**20 // STACK_PER_JOINT
    report = load_in_a_process(reports, f"1 MiB {where} stack, 460")
    assert not report["loaded"] and f"at most {at_limit['depth']} are accepted" in report["message"], report


def test_the_depth_counts_joints_on_the_deepest_path_not_links():
    """2,000 links in a tree of branching 4 (6 levels) load: the depth of the deepest path is what counts."""
    links = "".join(f'<link name="l{i}"/>' for i in range(2000))
    joints = "".join(f'<joint name="j{i}" type="fixed"><parent link="l{(i - 1) // 4}"/><child link="l{i}"/></joint>'
                     for i in range(1, 2000))
    robot = kin.load(f'<robot name="wide">{links}{joints}</robot>')
    assert len(robot.frame_names) == 2 * 2000 - 1
