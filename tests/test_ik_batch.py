"""Batched inverse kinematics (``robot.ik_batch``, :mod:`kinematics.ik.batch`).

References: forward kinematics of each returned configuration (Pinocchio, one at a time) and scipy's rotation
angle, independent of the batched code; the joint limits; the single-target solvers (``robot.ik``); numpy's
LAPACK solve for the vectorised Cholesky; counts of the batched passes (vectorisation, without timing).
"""

import sys

import numpy as np
import pytest
from samples import nearest_turns
from scipy.spatial.transform import Rotation

import kinematics as kin
from kinematics.ik import batch
from kinematics.ik.batch import rotation_error, rotation_error_lanes, spd_solve_lanes

TOL = 1e-6


@pytest.fixture(scope="module")
def ur5():
    return kin.load("ur5")


@pytest.fixture(scope="module")
def panda():
    return kin.load("panda")


def errors(robot, q, target):
    H = robot.fk(q)
    if np.shape(target) == (3,):
        return np.linalg.norm(target - H[:3, 3]), 0.0
    angle = np.linalg.norm(Rotation.from_matrix(target[:3, :3] @ H[:3, :3].T).as_rotvec())
    return np.linalg.norm(target[:3, 3] - H[:3, 3]), angle


def assert_honest(robot, result, targets, tol=TOL):
    """success exactly where forward kinematics agrees (to tol), every q within the limits."""
    assert result.q.shape == (len(targets), robot.dof)
    assert np.all(result.q >= robot.lower - 1e-12) and np.all(result.q <= robot.upper + 1e-12)
    for q, ok, p_err, o_err, target in zip(result.q, result.success, result.position_error,
                                           result.orientation_error, targets, strict=True):
        p, o = errors(robot, q, target)
        assert abs(p - p_err) < 1e-9 and abs(o - o_err) < 1e-7
        assert ok == (p <= tol and o <= tol)


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_400_random_poses_are_solved(name, request):
    robot = request.getfixturevalue(name)
    targets = robot.fk_batch(robot.random_q_batch(400, 11))
    result = robot.ik_batch(targets, rng=0)
    assert result.success.mean() >= 0.995
    assert_honest(robot, result, targets)
    assert result.iterations.dtype.kind == "i" and (result.iterations >= 0).all()


def test_targets_near_the_boundary_and_beyond_it(ur5):
    rng = np.random.default_rng(12)
    Q = ur5.random_q_batch(60, rng)
    Q[:, 2] = rng.uniform(-1e-3, 1e-3, 60)  # elbow stretched: on the boundary of the workspace, singular
    stretched = ur5.fk_batch(Q)
    beyond = stretched.copy()  # 3 cm further out from the shoulder, along the arm: mostly out of reach
    shoulder = ur5.fk_batch(Q, "shoulder_link")[:, :3, 3]
    direction = stretched[:, :3, 3] - shoulder
    beyond[:, :3, 3] += 0.03 * direction / np.linalg.norm(direction, axis=1, keepdims=True)
    targets = np.concatenate([stretched, beyond])
    result = ur5.ik_batch(targets, rng=1, restarts=3)
    assert_honest(ur5, result, targets)
    unreachable = np.array([len(ur5.ik_solutions(t)) == 0 for t in beyond])  # the analytic verdict
    assert unreachable.sum() >= 20 and not result.success[60:][unreachable].any()


def test_targets_at_wrist_and_shoulder_singularities(ur5):
    rng = np.random.default_rng(13)
    Q = ur5.random_q_batch(80, rng)
    Q[:40, 4] = rng.uniform(-1e-4, 1e-4, 40)  # wrist: axes 4 and 6 aligned
    Q[40:, 1], Q[40:, 2], Q[40:, 3] = -np.pi / 2, 0.0, -np.pi / 2  # the arm straight up
    targets = ur5.fk_batch(Q)
    result = ur5.ik_batch(targets, rng=2)
    assert_honest(ur5, result, targets)
    assert result.success.mean() >= 0.9


@pytest.mark.parametrize("small_batch", [0, batch.SMALL_BATCH])  # 50 targets: batched, and one by one
def test_targets_along_a_path_with_q0_per_target(panda, small_batch, monkeypatch):
    monkeypatch.setattr(batch, "SMALL_BATCH", small_batch)
    start = panda.fk(panda.random_q(14))
    line = np.repeat(start[None], 50, axis=0)
    line[:, :3, 3] += np.linspace(0.0, 0.3, 50)[:, None] * np.array([0.0, 1.0, -0.5])
    q0 = np.repeat(panda.random_q(15)[None], 50, axis=0)
    result = panda.ik_batch(line, q0=q0, rng=3)
    assert_honest(panda, result, line)
    single = panda.ik_batch(line, q0=q0[0], rng=3)  # one q0 for all
    assert_honest(panda, single, line)


def test_position_targets_and_a_tolerance(ur5):
    positions = ur5.fk_batch(ur5.random_q_batch(100, 16))[:, :3, 3]
    result = ur5.ik_batch(positions, tol=1e-8, rng=4)
    assert result.success.mean() >= 0.99
    assert_honest(ur5, result, positions, tol=1e-8)
    np.testing.assert_array_equal(result.orientation_error, 0.0)


@pytest.mark.parametrize("small_batch", [0, batch.SMALL_BATCH])  # 40 targets: batched, and one by one
@pytest.mark.parametrize("method", ["pinv", "transpose"])
def test_other_methods_from_nearby_starts(ur5, method, small_batch, monkeypatch):
    monkeypatch.setattr(batch, "SMALL_BATCH", small_batch)
    Q = ur5.random_q_batch(40, 17)
    targets = ur5.fk_batch(Q)
    result = ur5.ik_batch(targets, q0=Q + 0.05, method=method, rng=5, restarts=1)
    assert_honest(ur5, result, targets)
    assert result.success.mean() >= (0.9 if method == "pinv" else 0.6)  # the transpose: linear, as robot.ik (≈ 0.75)


def test_fixed_joints_keep_their_values(panda):
    Q = panda.random_q_batch(50, 18)
    Q[:, 6] = 0.3
    targets = panda.fk_batch(Q)
    result = panda.ik_batch(targets, fixed={"panda_joint7": 0.3}, rng=6)
    np.testing.assert_array_equal(result.q[:, 6], 0.3)
    assert_honest(panda, result, targets)
    assert result.success.mean() >= 0.95


def test_analytic_batch_is_the_single_analytic_solution_nearest_q0(ur5, panda):
    Q = ur5.random_q_batch(60, 19)
    targets = ur5.fk_batch(Q)
    q0 = ur5.random_q_batch(60, 20)
    result = ur5.ik_batch(targets, q0=q0, method="analytic")
    assert result.success.all()
    for k in range(60):
        single = ur5.ik(targets[k], q0=q0[k], method="analytic")
        np.testing.assert_allclose(result.q[k], single.q, atol=1e-9)
    assert_honest(ur5, result, targets, tol=1e-9)
    far = np.repeat(kin.make_transform(p=[2.0, 0.0, 0.0])[None], 3, axis=0)
    assert not ur5.ik_batch(far, method="analytic").success.any()
    Qp = panda.random_q_batch(30, 21)
    Qp[:, 6] = 0.2
    held = panda.ik_batch(panda.fk_batch(Qp), method="analytic", fixed={"panda_joint7": 0.2})
    assert held.success.all()
    np.testing.assert_array_equal(held.q[:, 6], 0.2)


def test_ik_batch_is_vectorised_a_few_dozen_batched_passes_for_2000_targets(ur5, monkeypatch):
    passes, singles = [], []
    original_pass = batch._Descent.poses_and_jacobians
    original_single = batch.solve_ik

    def counted_pass(self, Q):
        passes.append(len(Q))
        return original_pass(self, Q)

    def counted_single(*args, **kwargs):
        singles.append(1)
        return original_single(*args, **kwargs)

    monkeypatch.setattr(batch._Descent, "poses_and_jacobians", counted_pass)
    monkeypatch.setattr(batch, "solve_ik", counted_single)
    targets = ur5.fk_batch(ur5.random_q_batch(2000, 22))
    result = ur5.ik_batch(targets, rng=7)
    assert result.success.mean() >= 0.995
    assert passes[0] == 2000 and len(passes) <= 150  # not one pass per target
    assert len(singles) <= 2000 // batch.HANDOFF_FRACTION  # only the stragglers go one by one


def test_racing_lanes_draw_one_start_per_target_from_its_budget():
    active = np.array([0, 1, 1, 2, 3])  # target 1 races two lanes
    starts_left = np.array([2, 1, 0, 5])
    lanes = batch._Descent.draw(np.array([0, 1, 2, 3, 4]), active, starts_left)
    np.testing.assert_array_equal(lanes, [0, 1, 4])  # target 2 has no start left; target 1 gets one, not two
    np.testing.assert_array_equal(starts_left, [1, 0, 0, 4])


def test_ik_batch_races_the_slow_targets(ur5, monkeypatch):
    """Slow targets get more lanes (and none without racing); the answers stay honest either way."""
    lanes, racing = [], []
    original = batch._Descent.poses_and_jacobians

    def watched(self, Q):
        caller = sys._getframe(1).f_locals
        lanes.append(len(Q))
        racing.append(len(caller["active"]) - len(np.unique(caller["active"])))
        return original(self, Q)

    monkeypatch.setattr(batch._Descent, "poses_and_jacobians", watched)
    targets = ur5.fk_batch(ur5.random_q_batch(1000, 41))
    result = ur5.ik_batch(targets, rng=3)
    assert max(racing) > 0 and lanes[0] == 1000  # one lane per target, then some targets on several
    assert_honest(ur5, result, targets)
    assert result.success.mean() >= 0.995
    racing.clear()
    monkeypatch.setattr(batch, "RACE_AFTER", 10**9)
    alone = ur5.ik_batch(targets, rng=3)
    assert max(racing) == 0
    assert_honest(ur5, alone, targets)
    assert alone.success.mean() >= 0.995


def test_vectorised_cholesky_and_rotation_error_against_references():
    rng = np.random.default_rng(23)
    J = rng.normal(size=(200, 6, 7))
    A = J @ J.transpose(0, 2, 1) + 1e-3 * np.eye(6)
    b = rng.normal(size=(200, 6))
    lanes = spd_solve_lanes(A.transpose(1, 2, 0), b.T).T
    np.testing.assert_allclose(lanes, np.linalg.solve(A, b[..., None])[..., 0], rtol=1e-8, atol=1e-10)
    R1 = Rotation.random(300, random_state=1).as_matrix()
    R2 = Rotation.random(300, random_state=2).as_matrix()
    # either side of the switch to the quaternion route (HALF_TURN_SINE = 1e-5), a half turn, and near zero
    near_pi = Rotation.from_rotvec([[np.pi - 1e-9, 0, 0], [0, 3.1, 0], [1e-12, 0, 0], [0, 0, np.pi - 2e-5],
                                    [0, np.pi - 5e-6, 0], [np.pi, 0, 0], [0, 0, 0]]).as_matrix()
    R1 = np.concatenate([R1, near_pi])
    R2 = np.concatenate([R2, np.repeat(np.eye(3)[None], len(near_pi), axis=0)])
    reference = Rotation.from_matrix(R1 @ R2.transpose(0, 2, 1)).as_rotvec()
    ours = rotation_error(R1, R2)
    lanes = [np.ascontiguousarray(R.transpose(1, 2, 0)) for R in (R1, R2)]
    np.testing.assert_allclose(rotation_error_lanes(*lanes).T, ours, atol=1e-13)
    angle = np.linalg.norm(reference, axis=1)
    np.testing.assert_allclose(np.linalg.norm(ours, axis=1), angle, atol=1e-9)
    away = angle < np.pi - 1e-6  # at a half turn ±axis are the same rotation
    np.testing.assert_allclose(ours[away], reference[away], atol=1e-9)


def test_a_small_batch_is_solved_one_by_one_as_robot_ik_would(ur5, panda):
    """Below SMALL_BATCH targets (no held joint), each target goes to robot.ik's solver: the same answers as robot.ik
    with the batch's restarts, in far less time than batched passes would take (a pass costs several solves)."""
    for robot in (ur5, panda):
        Q = robot.random_q_batch(7, 52)
        targets = robot.fk_batch(Q)
        result = robot.ik_batch(targets, rng=0)
        assert "one by one" in result.message and result.success.all()
        assert_honest(robot, result, targets)
        for k in range(7):  # robot.ik's first start is the seed table's nearest entry: no rng needed to compare
            single = robot.ik(targets[k], restarts=batch.BATCH_RESTARTS)
            if single.iterations == result.iterations[k]:
                np.testing.assert_allclose(result.q[k], single.q, atol=1e-12)
        with_q0 = robot.ik_batch(targets, q0=Q, rng=0)
        np.testing.assert_array_equal(with_q0.iterations, 0)  # each start is its own solution
        np.testing.assert_allclose(with_q0.q, Q, atol=1e-12)
    held = panda.ik_batch(panda.fk_batch(Q), fixed={"panda_joint7": 0.3}, rng=0)  # held joints: batched
    assert "one by one" not in held.message


def test_empty_batch(ur5):
    result = ur5.ik_batch(np.zeros((0, 4, 4)))
    assert result.q.shape == (0, 6) and result.success.shape == (0,)


@pytest.mark.parametrize("targets, kwargs, match", [
    (np.full((3, 4, 4), np.nan), {}, "targets"),
    (np.zeros((3, 4, 3)), {}, "targets must have shape"),
    (np.zeros((3, 2)), {}, "targets must have shape"),
    (None, {"q0": np.zeros((2, 6))}, "q0 must have shape"),
    (None, {"q0": [np.nan] * 6}, "q0"),
    (None, {"method": "newton"}, "method must be one of"),
    (None, {"tol": -1.0}, "tol"),
    (None, {"fixed": {"nope": 0.0}}, "fixed must name joints"),
])
def test_bad_input_raises_kinematics_error(ur5, targets, kwargs, match):
    if targets is None:
        targets = ur5.fk_batch(ur5.random_q_batch(3, 24))
    with pytest.raises(kin.KinematicsError, match=match):
        ur5.ik_batch(targets, **kwargs)
    with pytest.raises(kin.KinematicsError, match="full poses"):
        ur5.ik_batch(np.zeros((2, 3)), method="analytic")


def test_far_targets_are_unreachable_with_their_true_errors_and_no_overflow(ur5):
    """Targets 1e200 m away (beyond FAR_TARGET, as for robot.ik): success False, the real distance as the
    position error, the near targets of the same batch solved, and no floating-point warning on the way."""
    import warnings

    targets = ur5.fk_batch(ur5.random_q_batch(6, 51))
    reachable = targets[3:].copy()
    targets[:3, :3, 3] += 1e200
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        results = [ur5.ik_batch(targets, rng=0), ur5.ik_batch(targets, method="analytic"),
                   ur5.ik_batch(targets[:, :3, 3], rng=0), ur5.ik_path(targets)]
    for result in results:
        assert not result.success[:3].any() and result.success[3:].all()
        np.testing.assert_allclose(result.position_error[:3], np.sqrt(3.0) * 1e200, rtol=1e-12)
    for q, target in zip(results[0].q[3:], reachable, strict=True):  # the near ones, by Pinocchio's FK
        assert max(errors(ur5, q, target)) <= TOL


def test_batch_answers_are_the_turns_nearest_the_start_and_joints_off_the_chain_keep_theirs(ur5, panda):
    rng = np.random.default_rng(12)
    T = ur5.fk_batch(ur5.random_q_batch(100, rng))
    Q0 = ur5.random_q_batch(100, rng)
    for q0, centre in ((None, 0.0), (Q0, Q0)):
        result = ur5.ik_batch(T, q0=q0, rng=3)
        assert result.success.all()
        assert nearest_turns(ur5, result.q, centre)  # every UR5 joint turns ±2π
        assert np.all((result.q >= ur5.lower) & (result.q <= ur5.upper))
        np.testing.assert_allclose(ur5.fk_batch(result.q), T, atol=1e-6)
    fingers = [panda.joint_names.index(n) for n in ("panda_finger_joint1", "panda_finger_joint2")]
    T = panda.fk_batch(panda.random_q_batch(100, rng))
    np.testing.assert_array_equal(panda.ik_batch(T, rng=3).q[:, fingers], 0.0)
    Q0 = panda.random_q_batch(100, rng)
    np.testing.assert_array_equal(panda.ik_batch(T, q0=Q0, rng=3).q[:, fingers], Q0[:, fingers])
