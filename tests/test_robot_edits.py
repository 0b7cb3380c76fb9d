"""Frames relative to frames, joint subsets, user frames, name ↔ value maps, the gripper's fixed frame as
default end effector, pickling and multiprocessing, and one Robot used from four threads at once.

References: products of world poses (Eq. 3.136, 3.140), Pinocchio's full model with the held joints at
their values, finite differences, and each thread's results against the same calls made serially.
"""

import io
import multiprocessing
import pickle
import sys
import threading

import numpy as np
import pytest

import kinematics as kin
from kinematics.cli import main

FINGERS = {"panda_finger_joint1": 0.02, "panda_finger_joint2": 0.03}
TCP = kin.make_transform(kin.rot_z(-np.pi / 4), [0.0, 0.0, 0.1034])


def test_fk_relative_to_is_the_pose_in_the_other_frames_axes(panda):
    for q in panda.random_q_batch(10, 0):
        for frame, other in (("panda_hand", "panda_link3"), ("panda_link2", "panda_link7"), (None, "panda_link0")):
            expected = np.linalg.inv(panda.fk(q, other)) @ panda.fk(q, frame)
            np.testing.assert_allclose(panda.fk(q, frame, relative_to=other), expected, atol=1e-12)
    np.testing.assert_allclose(panda.fk(q, "panda_hand", relative_to="panda_hand"), np.eye(4), atol=1e-12)
    with pytest.raises(kin.KinematicsError, match="relative_to must be one of"):
        panda.fk(q, relative_to="nope")


def test_cli_fk_relative_to(capsys):
    import json

    q = ["0.1", "-0.4", "0.3", "-2", "0.2", "1.5", "0.5", "0", "0"]
    assert main(["fk", "panda", "--q", *q, "--relative-to", "panda_link4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    panda = kin.load("panda")
    qa = np.array(q, dtype=float)
    np.testing.assert_allclose(out["transform"], np.linalg.inv(panda.fk(qa, "panda_link4")) @ panda.fk(qa), atol=1e-12)
    assert out["relative_to"] == "panda_link4"


def test_reduced_panda_is_the_arm_with_the_fingers_held(panda):
    arm = panda.reduced(FINGERS)
    assert arm.dof == 7 and arm.joint_names == panda.joint_names[:7] and arm.ee_frame == panda.ee_frame
    np.testing.assert_array_equal(arm.lower, panda.lower[:7])
    for q in arm.random_q_batch(10, 1):
        full = np.concatenate([q, [0.02, 0.03]])
        for frame in ("panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_link5"):
            np.testing.assert_allclose(arm.fk(q, frame), panda.fk(full, frame), atol=1e-12)
        np.testing.assert_allclose(arm.jacobian(q), panda.jacobian(full)[:, :7], atol=1e-12)
    target = panda.fk(np.concatenate([arm.random_q(2), [0.02, 0.03]]))
    result = arm.ik(target)
    assert result.success and result.q.shape == (7,)


def test_reduced_rejects_unknown_joints_and_bad_values(panda):
    with pytest.raises(kin.KinematicsError, match="locked joint must be one of"):
        panda.reduced({"nope": 0.0})
    with pytest.raises(kin.KinematicsError):
        panda.reduced({"panda_joint1": float("nan")})
    with pytest.raises(kin.KinematicsError, match="non-empty dict"):
        panda.reduced({})


def test_q_from_and_q_to_dict_map_names_in_any_order(panda):
    q = panda.random_q(3)
    values = panda.q_to_dict(q)
    assert list(values) == panda.joint_names and values["panda_joint4"] == q[3]
    shuffled = dict(reversed(list(values.items())))  # ROS joint_states come in another order
    np.testing.assert_array_equal(panda.q_from(shuffled), q)
    partial = {"panda_joint2": 0.5}
    expected = panda.neutral()
    expected[1] = 0.5
    np.testing.assert_array_equal(panda.q_from(partial, q0=panda.neutral()), expected)
    with pytest.raises(kin.KinematicsError, match="missing"):
        panda.q_from(partial)
    with pytest.raises(kin.KinematicsError, match="unknown joint"):
        panda.q_from({**values, "gripper": 1.0})
    np.testing.assert_array_equal(panda.q_from({**values, "gripper": 1.0}, ignore_unknown=True), q)


def test_added_frames_are_known_to_fk_jacobian_and_ik(panda):
    robot = kin.load("panda")
    robot.add_frame("tcp", "panda_hand", TCP)
    assert "tcp" in robot.frame_names and robot.added_frames == ["tcp"]
    q = robot.random_q(4)
    np.testing.assert_allclose(robot.fk(q, "tcp"), panda.fk(q) @ TCP, atol=1e-12)
    # the TCP's velocity: the hand's plus ω × (p_tcp − p_hand) (Eq. 3.195)
    J_hand, J_tcp = panda.jacobian(q), robot.jacobian(q, "tcp")
    r = robot.fk(q, "tcp")[:3, 3] - panda.fk(q)[:3, 3]
    np.testing.assert_allclose(J_tcp[:3], J_hand[:3] - kin.skew(r) @ J_hand[3:], atol=1e-12)
    target = robot.fk(robot.random_q(5), "tcp")
    result = robot.ik(target, frame="tcp")
    assert result.success
    np.testing.assert_allclose(robot.fk(result.q, "tcp"), target, atol=1e-5)
    robot.ee_frame = "tcp"
    np.testing.assert_allclose(robot.fk_batch(q[None])[0], robot.fk(q), atol=1e-12)
    with pytest.raises(kin.KinematicsError, match="already a frame"):
        robot.add_frame("tcp", "panda_hand", np.eye(4))
    with pytest.raises(kin.KinematicsError, match="parent must be one of"):
        robot.add_frame("camera", "nope", np.eye(4))
    with pytest.raises(kin.KinematicsError):
        robot.add_frame("camera", "panda_hand", np.ones((4, 4)))


def test_to_urdf_writes_added_frames_as_links_on_fixed_joints():
    """Reloaded by Pinocchio and by yourdfpy, every added frame (one on another, one on a joint's frame, one
    whose name needs XML escapes) has the pose it had."""
    import yourdfpy

    robot = kin.load("ur5")
    robot.add_frame("tcp", "tool0", kin.make_transform(kin.rot_x(0.3), [0.0, 0.0, 0.1]))
    robot.add_frame("tip", "tcp", kin.make_transform(kin.rot_z(-0.7), [0.01, 0.0, 0.02]))
    robot.add_frame('cam"&<', "wrist_2_joint", kin.make_transform(p=[0.1, 0.0, 0.0]))
    again = kin.load(robot.to_urdf())
    urdf = yourdfpy.URDF.load(io.BytesIO(robot.to_urdf().encode()), load_meshes=False, build_scene_graph=True)
    for q in robot.random_q_batch(5, 8):
        urdf.update_cfg(dict(zip(robot.joint_names, q, strict=True)))
        for name in robot.added_frames:
            np.testing.assert_allclose(again.fk(q, name), robot.fk(q, name), atol=1e-12)
            np.testing.assert_allclose(urdf.get_transform(name, "world"), robot.fk(q, name), atol=1e-12)


def test_a_robot_pickles_with_its_frames_reductions_and_end_effector():
    robot = kin.load("panda").reduced(FINGERS)
    robot.add_frame("tcp", "panda_hand", TCP)
    robot.ee_frame = "tcp"
    clone = pickle.loads(pickle.dumps(robot))
    assert (clone.dof, clone.joint_names, clone.ee_frame, clone.frame_names) == (
        robot.dof, robot.joint_names, "tcp", robot.frame_names)
    for q in robot.random_q_batch(5, 6):
        np.testing.assert_array_equal(clone.fk(q), robot.fk(q))
    puma = kin.load("puma560")
    assert pickle.loads(pickle.dumps(puma)).dh.links == puma.dh.links


def _worker_fk(args):
    robot, q = args
    return robot.fk(q), robot.jacobian(q)


def test_a_robot_works_in_multiprocessing_workers():
    robot = kin.load("ur5")
    robot.add_frame("camera", "wrist_2_link", kin.make_transform(kin.rot_x(0.3), [0.0, 0.05, 0.02]))
    robot.ee_frame = "camera"
    Q = robot.random_q_batch(4, 7)
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        results = pool.map(_worker_fk, [(robot, q) for q in Q])
    for q, (H, J) in zip(Q, results, strict=True):
        np.testing.assert_array_equal(H, robot.fk(q))
        np.testing.assert_array_equal(J, robot.jacobian(q))


@pytest.mark.parametrize("name, jaw, fixed", [("so101", "moving_jaw_so101_v1_link", "gripper_frame_link"),
                                              ("z1", "gripperMover", "gripperStator")])
def test_the_default_end_effector_is_the_grippers_fixed_frame_not_the_moving_jaw(name, jaw, fixed):
    robot = kin.load(name)
    assert robot.ee_frame == fixed
    gripper = robot.joint_names[-1]  # the jaw's joint moves the jaw and leaves the gripper's fixed frame alone
    q = robot.random_q(8)
    moved = q.copy()
    moved[-1] = robot.lower[-1] if q[-1] != robot.lower[-1] else robot.upper[-1]
    np.testing.assert_allclose(robot.fk(moved), robot.fk(q), atol=1e-12)
    assert not np.allclose(robot.fk(moved, jaw), robot.fk(q, jaw)), gripper


def test_one_robot_from_four_threads_gives_each_call_its_serial_result():
    """4 threads × 1000 interleaved calls (fk, jacobian, fk_batch, ik) with a switch interval of 1 µs."""
    robot = kin.load("panda")
    rng = np.random.default_rng(9)
    Q = robot.random_q_batch(250, rng)
    targets = robot.fk_batch(robot.random_q_batch(250, rng))
    calls = [(kind, k) for k in range(250) for kind in ("fk", "jacobian", "fk_batch", "ik")]

    def call(kind, k):
        if kind == "fk":
            return robot.fk(Q[k], "panda_link5" if k % 2 else None)
        if kind == "jacobian":
            return robot.jacobian(Q[k], reference="local" if k % 2 else "world")
        if kind == "fk_batch":
            return robot.fk_batch(Q[k:k + 3])
        return robot.ik(targets[k], rng=k).q

    serial = [call(kind, k) for kind, k in calls]
    fresh = kin.load("panda")  # a robot whose caches the threads build concurrently
    robot = fresh
    results: dict[int, list] = {}
    errors = []

    def work(t):
        try:
            order = np.random.default_rng(t).permutation(len(calls))
            results[t] = [(i, call(*calls[i])) for i in order]
        except Exception as error:  # a failure in a thread must fail the test
            errors.append(error)

    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    try:
        threads = [threading.Thread(target=work, args=(t,)) for t in range(4)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    finally:
        sys.setswitchinterval(old)
    assert not errors, errors
    assert sum(len(r) for r in results.values()) == 4 * len(calls)
    for outcome in results.values():
        for i, value in outcome:
            np.testing.assert_array_equal(value, serial[i], err_msg=str(calls[i]))


def test_to_urdf_of_a_reduced_or_mjcf_robot_says_where_the_text_is(panda):
    arm = panda.reduced(FINGERS)
    with pytest.raises(kin.KinematicsError, match=r"robot\.source\.text"):
        arm.to_urdf()
    assert arm.source.text == panda.to_urdf()
    from kinematics.viewer import Viewer
    from kinematics.viewer.scene import unpack

    q = arm.random_q(3)
    viewer = Viewer(arm, q, serve=False)  # the viewer draws a reduced robot from its source's visuals
    node = viewer.window.node("/meshcat/robot/panda_leftfinger")
    H = np.array(unpack(node.transform)["matrix"]).reshape(4, 4).T
    np.testing.assert_allclose(H, panda.fk(np.concatenate([q, [0.02, 0.03]]), "panda_leftfinger"), atol=1e-12)
