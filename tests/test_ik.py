"""Numerical IK (chapter §3.9.3) on real robots of example-robot-data.

References: forward kinematics of the returned q against the target (position, and the
rotation angle of R_target Rᵀ from scipy); the joint limits; the closed forms (planar 2R elbows,
the analytic UR5 solutions); counts of the solver's own iterates through its callback.
"""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from samples import MOBILE_ARM, nearest_turns
from scipy.spatial.transform import Rotation

import kinematics as kin
from kinematics import closed_form as cf
from kinematics.ik.solver import solve_ik

ROOT = Path(__file__).resolve().parents[1]
TOL = 1e-6


@pytest.fixture(scope="module")
def kinova():
    return kin.load("kinova")  # three continuous joints: cos/sin pairs in Pinocchio's q


@pytest.fixture(scope="module")
def planar_2r():
    return kin.load(ROOT / "robots" / "planar_2r.toml")  # l1 = l2 = 0.5 m, continuous joints


def pose_errors(H, G):
    """Position error [m] and rotation angle [rad] of H against G, without the solver's code."""
    angle = np.linalg.norm(Rotation.from_matrix(G[:3, :3] @ H[:3, :3].T).as_rotvec())
    return np.linalg.norm(G[:3, 3] - H[:3, 3]), angle


def within_limits(robot, q):
    return bool(np.all(q >= robot.lower) and np.all(q <= robot.upper))


@pytest.mark.parametrize("name", ["panda", "ur5", "kinova", "talos_arm", "double_pendulum_continuous"])
def test_random_reachable_targets_are_solved_to_tol_within_the_limits(name):
    robot = kin.load(name)
    rng = np.random.default_rng(7)
    for _ in range(15):
        target = robot.fk(robot.random_q(rng))
        result = robot.ik(target, rng=rng)
        assert result.success, result.message
        position, angle = pose_errors(robot.fk(result.q), target)
        assert position <= TOL and angle <= TOL
        assert result.position_error == pytest.approx(position, abs=1e-9)
        assert result.orientation_error == pytest.approx(angle, abs=1e-9)
        assert within_limits(robot, result.q)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_any_ur5_configuration_within_the_limits_is_recovered_as_a_pose(ur5, seed):
    target = ur5.fk(ur5.random_q(np.random.default_rng(seed)))
    result = ur5.ik(target, rng=seed)
    assert result.success
    assert max(pose_errors(ur5.fk(result.q), target)) <= TOL and within_limits(ur5, result.q)


def test_planar_base_continuous_and_prismatic_joints_in_the_tangent_space():
    """nq = 7 ≠ nv = 5: the loop integrates on Pinocchio's manifold; J (6 × 5) has more rows than columns."""
    robot = kin.Robot.from_urdf(MOBILE_ARM)
    rng = np.random.default_rng(13)
    for _ in range(10):
        target = robot.fk(robot.random_q(rng))
        for goal in (target, target[:3, 3]):
            result = robot.ik(goal, rng=rng)
            assert result.success and within_limits(robot, result.q)
            H = robot.fk(result.q)
            assert np.linalg.norm(H[:3, 3] - target[:3, 3]) <= TOL
            if goal.shape == (4, 4):
                assert pose_errors(H, target)[1] <= TOL


ONE_JOINT = """<robot name="one"><link name="a"/><link name="b"/><link name="tip"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.3 0.1 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="b"/><child link="tip"/><origin xyz="0.2 0 0"/></joint></robot>"""


@pytest.mark.parametrize("method", ["dls", "pinv", "transpose"])
def test_a_single_joint_arm(method):
    """nv = 1: Pinocchio returns the one-column Jacobian as a vector."""
    robot = kin.Robot.from_urdf(ONE_JOINT)
    q_goal = np.array([0.4])
    for target in (robot.fk(q_goal), robot.fk(q_goal)[:3, 3]):
        result = robot.ik(target, q0=[-0.5], method=method, rng=0)
        assert result.success and result.q == pytest.approx(q_goal, abs=1e-6)
    beyond = robot.ik(robot.fk(np.array([1.5])), method=method, restarts=2, rng=0)  # the joint stops at 1
    assert not beyond.success and beyond.q == pytest.approx([1.0])


def test_position_only_target(ur5, panda):
    rng = np.random.default_rng(3)
    for robot in (ur5, panda):
        p = robot.fk(robot.random_q(rng))[:3, 3]
        result = robot.ik(p, rng=rng)
        assert result.success and result.orientation_error == 0.0
        assert np.linalg.norm(robot.fk(result.q)[:3, 3] - p) <= TOL
        assert within_limits(robot, result.q)


def test_masked_axes_are_met_and_the_others_left_free(ur5):
    rng = np.random.default_rng(4)
    target = ur5.fk(ur5.random_q(rng))
    target[2, 3] += 0.05  # z is not constrained below
    result = ur5.ik(target, mask=[1, 1, 0, 1, 1, 0], q0=ur5.random_q(rng), rng=rng)
    assert result.success, result.message
    H = ur5.fk(result.q)
    rotvec = Rotation.from_matrix(target[:3, :3] @ H[:3, :3].T).as_rotvec()  # world axes
    assert np.all(np.abs((target[:3, 3] - H[:3, 3])[:2]) <= TOL) and np.all(np.abs(rotvec[:2]) <= TOL)
    assert abs(H[2, 3] - target[2, 3]) > 1e-3  # the free z was not reached by accident
    # mask [1, 1, 1, 0, 0, 0] on a pose is the position-only target
    position_only = ur5.ik(target, mask=[True, True, True, False, False, False], rng=rng)
    assert position_only.success and position_only.orientation_error == 0.0
    assert np.linalg.norm(ur5.fk(position_only.q)[:3, 3] - target[:3, 3]) <= TOL


def test_separate_position_and_orientation_tolerances(ur5):
    rng = np.random.default_rng(5)
    target = ur5.fk(ur5.random_q(rng))
    result = ur5.ik(target, tol=1e-3, orientation_tol=1e-9, rng=rng)
    position, angle = pose_errors(ur5.fk(result.q), target)
    assert result.success and position <= 1e-3 and angle <= 1e-9 + 1e-12


def test_unreachable_target_fails_with_a_message_and_never_raises(ur5, panda):
    for robot in (ur5, panda):
        target = robot.fk(robot.neutral().clip(robot.lower, robot.upper))
        target[:3, 3] += [3.0, 0.0, 0.0]
        result = robot.ik(target, restarts=3, rng=0)
        assert not result.success
        assert "out of reach" in result.message and "4 starts" in result.message
        assert result.position_error > 1.0 and within_limits(robot, result.q)
        far = robot.ik(np.array([5.0, 5.0, 5.0]), restarts=2, rng=0)
        assert not far.success and far.position_error > 4.0


def test_q0_outside_the_limits_is_projected_with_a_note(panda):
    q_goal = panda.random_q(np.random.default_rng(6))
    q0 = q_goal.copy()
    q0[3] = 1.0  # joint 4 lives in [-3.07, -0.07]
    result = panda.ik(panda.fk(q_goal), q0=q0, rng=0)
    assert result.success and within_limits(panda, result.q)
    assert "q0 was outside the joint limits" in result.message
    # without limits q0 stays where it is: it already solves its own pose
    free = panda.ik(panda.fk(q0), q0=q0, respect_limits=False)
    assert free.success and free.iterations == 0 and np.array_equal(free.q, q0)


def ur5_solutions(ur5, target):
    """Every analytic solution (closed form), with each angle also one turn up and down when within the limits."""
    T_base = np.linalg.inv(ur5.fk(ur5.neutral(), "base")) @ target  # the DH frame {0} is the 'base' link
    solutions = []
    for q in cf.ur_ik(T_base):
        choices = [[a + k * 2 * np.pi for k in (-1, 0, 1) if lo <= a + k * 2 * np.pi <= hi]
                   for a, lo, hi in zip(q, ur5.lower, ur5.upper, strict=True)]
        solutions += [np.array(c) for c in np.stack(np.meshgrid(*choices), -1).reshape(-1, 6)]
    return np.array(solutions)


def test_the_solution_nearest_q0_is_preferred_on_the_ur5(ur5):
    rng = np.random.default_rng(8)
    for _ in range(5):
        q_known = ur5.random_q(rng)
        target = ur5.fk(q_known)
        at_known = ur5.ik(target, q0=q_known)
        assert at_known.success and at_known.iterations == 0 and np.array_equal(at_known.q, q_known)
        q0 = q_known + rng.uniform(-0.05, 0.05, 6)
        result = ur5.ik(target, q0=q0, rng=rng)
        solutions = ur5_solutions(ur5, target)
        nearest = solutions[np.argmin(np.linalg.norm(solutions - q0, axis=1))]
        np.testing.assert_allclose(result.q, nearest, atol=1e-5)
        np.testing.assert_allclose(nearest, q_known, atol=1e-6)


def test_solutions_k_returns_the_nearest_of_k(ur5):
    rng = np.random.default_rng(9)
    target = ur5.fk(ur5.random_q(rng))
    q0 = ur5.random_q(rng)
    first = ur5.ik(target, q0=q0, rng=1)
    several = ur5.ik(target, q0=q0, rng=1, solutions=6)
    assert several.success and "the nearest to q0 of 6 solutions" in several.message
    assert np.linalg.norm(several.q - q0) <= np.linalg.norm(first.q - q0) + 1e-12
    assert max(pose_errors(ur5.fk(several.q), target)) <= TOL


def test_continuous_angles_come_back_within_pi_of_q0(kinova):
    rng = np.random.default_rng(10)
    q_goal = kinova.random_q(rng)
    q0 = q_goal + rng.uniform(-0.1, 0.1, 6)
    q0[[0, 3, 5]] += [4 * np.pi, -6 * np.pi, 2 * np.pi]  # the continuous joints, whole turns away
    result = kinova.ik(kinova.fk(q_goal), q0=q0, rng=rng)
    assert result.success
    assert np.all(np.abs(result.q[[0, 3, 5]] - q0[[0, 3, 5]]) <= np.pi)
    assert max(pose_errors(kinova.fk(result.q), kinova.fk(q_goal))) <= TOL


@pytest.mark.parametrize("method", ["dls", "pinv", "transpose"])
def test_every_method_reaches_both_elbows_of_the_planar_2r(planar_2r, method):
    """Eqs. 3.170-3.184: the two closed-form elbows; each is reached from a start near it."""
    x, y = 0.6, 0.3
    elbows = cf.planar_2r_ik(0.5, 0.5, x, y)
    assert len(elbows) == 2
    for elbow in elbows:
        q0 = np.array(elbow) + 0.2
        result = planar_2r.ik(np.array([x, y, 0.0]), q0=q0, method=method, mask=[1, 1, 0, 0, 0, 0], restarts=0)
        assert result.success, result.message
        np.testing.assert_allclose(result.q, elbow, atol=1e-5)


@pytest.mark.parametrize("method", ["dls", "pinv", "transpose"])
def test_every_method_converges_on_the_ur5_near_the_seed(ur5, method):
    q_known = ur5.random_q(np.random.default_rng(11))
    result = ur5.ik(ur5.fk(q_known), q0=q_known + 0.1, method=method, restarts=0)
    assert result.success, result.message
    np.testing.assert_allclose(result.q, q_known, atol=1e-5)


def test_step_factor_slows_the_descent(ur5):
    q_known = ur5.random_q(np.random.default_rng(12))
    full = ur5.ik(ur5.fk(q_known), q0=q_known + 0.1, restarts=0)
    half = ur5.ik(ur5.fk(q_known), q0=q_known + 0.1, restarts=0, step=0.5)
    assert full.success and half.success and half.iterations > full.iterations


def test_iterations_are_counted_over_starts_and_the_callback_sees_every_iterate(ur5):
    target = np.array([3.0, 0.0, 0.5])  # out of reach: every start runs its max_iter steps
    seen = []
    result = ur5.ik(target, max_iter=5, restarts=3, patience=100, rng=0,
                    callback=lambda q, position_error, orientation_error: seen.append((q, position_error)))
    assert not result.success and result.iterations == 4 * 5 and "4 starts" in result.message
    assert len(seen) == 4 * (5 + 1)  # every start evaluates its first q and each step's result
    assert all(within_limits(ur5, q) for q, _ in seen)
    q, position_error = seen[-1]
    assert position_error == pytest.approx(np.linalg.norm(ur5.fk(q)[:3, 3] - target), abs=1e-12)


def test_the_result_is_a_frozen_ikresult_exported_at_the_top_level(ur5):
    result = ur5.ik(ur5.fk(ur5.neutral()))
    assert isinstance(result, kin.IKResult)
    with pytest.raises(AttributeError):
        result.success = False
    assert result.q.dtype == np.float64 and result.q.shape == (6,)


def test_seed_table_turns_the_first_and_last_joints_exactly(ur5, panda, kinova):
    """A table entry turned about the base and tool axes is found again, turned to fit (ik_seeds)."""
    from kinematics.ik.seeds import SeedTable
    from kinematics.ik.solver import SEED_LENGTH, SEED_WINDOW

    # the talos arm's jaw, not its default end effector (the gripper base, whose origin is off the wrist axis)
    for robot in (ur5, panda, kinova, kin.load("talos_arm", ee_frame="gripper_left_motor_double_link")):
        fid = robot.frame_id()
        Q = robot.coordinates.sample(np.random.default_rng(5), 4000)
        table = SeedTable(robot, fid, Q, SEED_LENGTH, SEED_WINDOW, 0.0)  # distance alone: the entry itself is nearest
        assert table.base is not None and table.roll is not None
        for k in (3, 400, 777):
            q = table.Q[k].copy()
            q[table.base[2]] += 0.7
            q[table.roll[1]] -= 1.1
            seed = next(table.seeds(robot.fk(q)))
            np.testing.assert_allclose(robot.fk(seed), robot.fk(q), atol=1e-12)


def test_batched_seed_search_gives_the_single_searches_seeds(ur5, panda):
    """SeedTable.nearest (blocks of targets scored in one product) yields what seeds() yields, target by target."""
    from kinematics.ik.solver import chain

    for robot in (ur5, panda):
        table = chain(robot, robot.frame_id()).seed_table
        T = robot.fk_batch(robot.random_q_batch(150, 31))
        T[:5] = robot.fk_batch(table.Q[[0, 1, -2, -1, 100]])  # targets at the table's ends: windows clipped
        nearest = table.nearest(T, count=3)
        positions = table.nearest(T[:, :3, 3], True, False, count=2)
        for k in range(len(T)):
            seeds = table.seeds(T[k])
            for rank in range(3):
                np.testing.assert_allclose(nearest[rank, k], next(seeds), atol=1e-12)
            seeds = table.seeds(T[k, :3, 3])
            for rank in range(2):
                np.testing.assert_allclose(positions[rank, k], next(seeds), atol=1e-12)


def test_seed_table_prefers_well_conditioned_entries(ur5):
    """With the manipulability term, a near-singular entry loses to a nearby better-conditioned one."""
    from kinematics.ik.seeds import SeedTable, _log_manipulability
    from kinematics.ik.solver import SEED_CONDITIONING, SEED_LENGTH, SEED_WINDOW

    fid = ur5.frame_id()
    Q = ur5.coordinates.sample(np.random.default_rng(6), 4000)
    plain = SeedTable(ur5, fid, Q, SEED_LENGTH, SEED_WINDOW, 0.0)
    weighted = SeedTable(ur5, fid, Q, SEED_LENGTH, SEED_WINDOW, SEED_CONDITIONING)
    log_m = _log_manipulability(ur5, fid, plain.Q)
    # ln m against Yoshikawa's measure from robot.manipulability (the world Jacobian has the same singular values)
    for k in (0, 1000, 3999):
        assert log_m[k] == pytest.approx(np.log(ur5.manipulability(plain.Q[k])), abs=1e-9)
    for k in np.argsort(log_m)[:5]:  # the most nearly singular entries
        target = ur5.fk(plain.Q[k])
        np.testing.assert_allclose(next(plain.seeds(target)), plain.Q[k], atol=1e-12)
        chosen = next(weighted.seeds(target))
        assert np.log(ur5.manipulability(chosen)) > log_m[k] + 1.0


BAD_INPUTS = [
    ({"target": np.eye(3)}, "target"),
    ({"target": np.full((4, 4), np.nan)}, "target"),
    ({"target": np.diag([2.0, 1.0, 1.0, 1.0])}, "target"),  # not a rotation
    ({"target": [1.0, np.inf, 0.0]}, "target"),
    ({"target": "far away"}, "target"),
    ({"frame": "no_such_frame"}, "frame"),
    ({"method": "newton"}, "method"),
    ({"tol": 0.0}, "tol"),
    ({"tol": -1e-6}, "tol"),
    ({"tol": np.nan}, "tol"),
    ({"orientation_tol": 0.0}, "orientation_tol"),
    ({"max_iter": 0}, "max_iter"),
    ({"max_iter": 2.5}, "max_iter"),
    ({"restarts": -1}, "restarts"),
    ({"patience": 0}, "patience"),
    ({"q0": np.zeros(5)}, "q0"),
    ({"q0": [0, 0, np.nan, 0, 0, 0]}, "q0"),
    ({"mask": [1, 1, 1]}, "mask"),
    ({"mask": [0] * 6}, "mask"),
    ({"mask": [1, 1, 1, 1, 1, 2]}, "mask"),
    ({"step": 1.5}, "step"),
    ({"step": 0.0}, "step"),
    ({"damping": -1.0}, "damping"),
    ({"solutions": 2}, "q0"),
    ({"solutions": 0, "q0": np.zeros(6)}, "solutions"),
    ({"respect_limits": "yes"}, "respect_limits"),
    ({"rng": "seed"}, "rng"),
    ({"callback": 3}, "callback"),
]


@pytest.mark.parametrize("kwargs, name", BAD_INPUTS, ids=[f"{name}-{i}" for i, (_, name) in enumerate(BAD_INPUTS)])
def test_bad_input_raises_kinematics_error_naming_the_argument(ur5, kwargs, name):
    kwargs = {"target": ur5.fk(ur5.neutral()), **kwargs}
    with pytest.raises(kin.KinematicsError, match=name):
        ur5.ik(**kwargs)


def test_a_position_target_with_a_rotation_mask_is_bad_input(ur5):
    with pytest.raises(kin.KinematicsError, match="mask"):
        solve_ik(ur5, [0.3, 0.1, 0.4], mask=[1, 1, 1, 0, 0, 1])


def test_joints_held_at_their_stops_keep_newton_fast():
    """The z1's gripper joint (limits [−π/2, 0]) is in the chain to its jaw, gripperMover. Projecting each
    step onto the limits alone leaves the descent at a linear rate once a joint sits at a stop; holding
    it there and solving again without its column (ik._onto_limits) keeps Newton's rate."""
    from kinematics.ik.solver import chain as ik_chain

    robot, rng = kin.load("z1", ee_frame="gripperMover"), np.random.default_rng(3)
    targets = [robot.fk(robot.random_q(rng)) for _ in range(120)]
    chain = ik_chain(robot, robot.frame_id())

    def mean_iterations():
        counts = []
        for target in targets:
            result = robot.ik(target, rng=0)
            assert result.success and np.all(result.q >= robot.lower) and np.all(result.q <= robot.upper)
            np.testing.assert_allclose(robot.fk(result.q), target, atol=3e-6)
            counts.append(result.iterations)
        return np.mean(counts)

    held = mean_iterations()
    stops, chain.stops = chain.stops, []  # projection only
    try:
        projected = mean_iterations()
    finally:
        chain.stops = stops
    assert held <= 10 and projected >= 3 * held  # measured: about 7 against 50


def test_answers_are_the_turns_nearest_the_start_and_joints_off_the_chain_keep_theirs(ur5, panda):
    rng = np.random.default_rng(11)
    for _ in range(20):  # the UR5's joints turn ±2π: an answer differs from 0, or from q0, by at most half a turn
        T = ur5.fk(ur5.random_q(rng))
        q = ur5.ik(T).q
        assert np.abs(q).max() <= np.pi + 1e-12 and within_limits(ur5, q)
        np.testing.assert_allclose(ur5.fk(q), T, atol=1e-6)
        q0 = ur5.random_q(rng)
        q = ur5.ik(T, q0=q0).q
        assert nearest_turns(ur5, q, q0) and within_limits(ur5, q)
        np.testing.assert_allclose(ur5.fk(q), T, atol=1e-6)
    fingers = [panda.joint_names.index(n) for n in ("panda_finger_joint1", "panda_finger_joint2")]
    T = panda.fk(panda.random_q(rng))
    np.testing.assert_array_equal(panda.ik(T, rng=1).q[fingers], 0.0)  # nearest 0 within [0, 0.04], not a seed's
    q0 = panda.random_q(rng)
    np.testing.assert_array_equal(panda.ik(T, q0=q0, rng=1).q[fingers], q0[fingers])


def test_a_frame_that_no_joint_moves_is_refused_at_once(ur5):
    base = ur5.fk(ur5.random_q(0), "base")
    np.testing.assert_array_equal(ur5.fk(ur5.random_q(1), "base"), base)  # the same pose at every q
    for solve in (lambda: ur5.ik(base, frame="base"), lambda: ur5.ik_batch(base[None], frame="base"),
                  lambda: ur5.ik_path(base[None], frame="base")):
        with pytest.raises(kin.KinematicsError, match=r"no joint moves 'base'.*robot\.ee_frame is 'tool0'"):
            solve()
