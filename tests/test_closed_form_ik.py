"""Closed-form inverse kinematics (chapter §3.8.3): the planar 2R by algebra (Eqs. 3.170–3.184) and by
geometry (Eqs. 3.185–3.189), the planar 3R, and the analytic UR solver against DH tables, Pinocchio and
example-robot-data's URDFs."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinematics as kin
from kinematics import closed_form as cf

ROOT = Path(__file__).resolve().parents[1]
METHODS = [cf.planar_2r_ik, cf.planar_2r_ik_geometric]
lengths = st.floats(0.05, 2.0)
angles = st.floats(-np.pi, np.pi)


def wrapped(a):
    return np.angle(np.exp(1j * np.asarray(a, dtype=float)))


def tip(l1, l2, solution):
    x, y, _ = cf.planar_2r_fk(l1, l2, *solution)
    return np.array([x, y])


# -- planar 2R ---------------------------------------------------------------------------------------

@settings(max_examples=200, deadline=None)
@given(l1=lengths, l2=lengths, t1=angles, t2=angles)
def test_2r_both_methods_agree_and_reproduce_the_target(l1, l2, t1, t2):
    target = tip(l1, l2, (t1, t2))
    r, outer = np.hypot(*target), l1 + l2
    if min(outer - r, r - abs(l1 - l2)) < 1e-6 * outer:  # boundary cases are tested separately
        return
    algebraic, geometric = (f(l1, l2, *target) for f in METHODS)
    assert len(algebraic) == len(geometric) == 2
    np.testing.assert_allclose(wrapped(np.subtract(algebraic, geometric)), 0.0, atol=1e-8)
    for s in algebraic:
        np.testing.assert_allclose(tip(l1, l2, s), target, atol=1e-12)
    for s in geometric:
        np.testing.assert_allclose(tip(l1, l2, s), target, atol=1e-10)
    # elbow up and down are mirror images: θ2 of opposite signs, the original among them
    assert algebraic[0][1] < 0 < algebraic[1][1]
    assert min(np.abs(wrapped(np.subtract(s, (t1, t2)))).max() for s in algebraic) < 1e-6


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("l1, l2", [(0.5, 0.5), (0.7, 0.45), (0.3, 0.8)])
def test_2r_on_the_boundary_gives_one_solution(method, l1, l2):
    rng = np.random.default_rng(10)
    for radius, theta2 in [(l1 + l2, 0.0), (abs(l1 - l2), np.pi)]:
        for beta in rng.uniform(-np.pi, np.pi, 20):
            for shift in (0.0, 5e-10, -5e-10):  # within a relative 1e-9 of the circle
                r = radius + shift * (l1 + l2)
                if r < 0:
                    continue
                target = r * np.array([np.cos(beta), np.sin(beta)])
                (solution,) = method(l1, l2, *target)
                assert solution[1] == theta2
                np.testing.assert_allclose(tip(l1, l2, solution), target, atol=2e-9)


@pytest.mark.parametrize("method", METHODS)
def test_2r_outside_the_annulus_is_unreachable(method):
    with pytest.raises(kin.UnreachableError, match=r"0\.25 m <= r <= l1 \+ l2 = 1\.15 m"):
        method(0.7, 0.45, 1.2, 0.1)
    with pytest.raises(kin.UnreachableError, match="outside the workspace"):
        method(0.7, 0.45, 0.1, 0.1)  # inside the hole |l1 − l2| = 0.25
    with pytest.raises(kin.UnreachableError):
        method(0.7, 0.45, 1.15 * (1 + 2e-9), 0.0)
    with pytest.raises(kin.KinematicsError, match="l1 must be > 0"):
        method(0.0, 0.45, 0.1, 0.1)


def test_2r_base_of_an_equal_link_arm_is_one_folded_solution():
    for method in METHODS:
        assert method(0.5, 0.5, 0.0, 0.0) == [(0.0, np.pi)]


def test_2r_ik_agrees_with_pinocchio_fk():
    robot = kin.load(ROOT / "robots" / "planar_2r.toml")
    rng = np.random.default_rng(11)
    Q = rng.uniform(-np.pi, np.pi, (200, 2))
    H = robot.fk_batch(Q)
    for k in range(len(Q)):
        solutions = np.array(cf.planar_2r_ik(0.5, 0.5, H[k, 0, 3], H[k, 1, 3]))
        np.testing.assert_allclose(robot.fk_batch(solutions)[:, :2, 3], np.tile(H[k, :2, 3], (2, 1)), atol=1e-12)


# -- planar 3R ---------------------------------------------------------------------------------------

def test_3r_every_solution_reproduces_position_and_orientation():
    robot = kin.load(ROOT / "robots" / "planar_3r.toml")  # l = 0.5, 0.5, 0.2 m
    rng = np.random.default_rng(12)
    Q = rng.uniform(-np.pi, np.pi, (300, 3))
    H = robot.fk_batch(Q)
    counts = []
    for k, q in enumerate(Q):
        x, y, phi = H[k, 0, 3], H[k, 1, 3], np.arctan2(H[k, 1, 0], H[k, 0, 0])
        solutions = cf.planar_3r_ik(0.5, 0.5, 0.2, x, y, phi)
        counts.append(len(solutions))
        got = robot.fk_batch(np.array(solutions))
        np.testing.assert_allclose(got[:, :3, 3], np.tile(H[k, :3, 3], (len(solutions), 1)), atol=1e-12)
        np.testing.assert_allclose(got[:, :3, :3], np.tile(H[k, :3, :3], (len(solutions), 1, 1)), atol=1e-12)
        assert min(np.abs(wrapped(np.subtract(s, q))).max() for s in solutions) < 1e-6
    assert set(counts) == {2}  # Fig. 3.23: two arm configurations for one pose


def test_3r_wrist_out_of_reach_is_unreachable():
    with pytest.raises(kin.UnreachableError, match="with orientation phi = 0 rad the wrist"):
        cf.planar_3r_ik(0.5, 0.5, 0.2, 1.25, 0.0, 0.0)  # the wrist would be 1.05 m out
    assert len(cf.planar_3r_ik(0.5, 0.5, 0.2, 1.2, 0.0, 0.0)) == 1  # wrist on the outer circle


# -- the UR family -------------------------------------------------------------------------------------

def ur_table(model):
    d1, a2, a3, d4, d5, d6 = cf.UR_PARAMETERS[model]
    h = np.pi / 2
    rows = [(0, h, d1), (a2, 0, 0), (a3, 0, 0), (0, h, d4), (0, -h, d5), (0, 0, d6)]
    return kin.DHTable([kin.DHLink(a, alpha, d, 0.0) for a, alpha, d in rows], name=model)


def test_ur5_parameters_are_those_of_robots_ur5_toml():
    table = kin.load_description(ROOT / "robots" / "ur5_dh.toml")
    np.testing.assert_array_equal(table.base, np.eye(4))
    assert table.tool is None
    for mine, theirs in zip(ur_table("ur5").links, table.links, strict=True):
        assert (mine.a, mine.alpha, mine.d, mine.theta, mine.offset) == pytest.approx(
            (theirs.a, theirs.alpha, theirs.d, theirs.theta, theirs.offset), abs=1e-15)


@pytest.mark.parametrize("model", sorted(cf.UR_PARAMETERS))
def test_ur_fk_is_the_dh_product(model):
    table, rng = ur_table(model), np.random.default_rng(13)
    Q = rng.uniform(-2 * np.pi, 2 * np.pi, (300, 6))
    H = table.fk(Q)
    for k, q in enumerate(Q):
        np.testing.assert_allclose(cf.ur_fk(q, model), H[k], atol=1e-14)


def contains(solutions, q, tol=1e-7):
    return any(np.abs(wrapped(s - q)).max() < tol for s in solutions)


def test_ur5_ik_finds_every_random_configuration_and_only_exact_solutions():
    robot = kin.load("ur5")  # example-robot-data: ±2π, the elbow ±π
    table = kin.load_description(ROOT / "robots" / "ur5_dh.toml")
    lower, upper = robot.lower, robot.upper
    rng = np.random.default_rng(14)
    Q = robot.random_q_batch(1000, rng)
    targets = table.fk(Q)
    for q, target in zip(Q, targets, strict=True):
        solutions = cf.ur_ik(target, "ur5", lower, upper)
        assert 1 <= len(solutions) <= 8
        assert contains(solutions, q)
        assert np.all((solutions >= lower) & (solutions <= upper))
        np.testing.assert_allclose(table.fk(solutions), np.broadcast_to(target, (len(solutions), 4, 4)),
                                   rtol=0, atol=1e-9)
        # the solutions are distinct configurations
        assert all(not contains(solutions[:i], s, 1e-6) for i, s in enumerate(solutions))


@pytest.mark.parametrize("model", sorted(cf.UR_PARAMETERS))
def test_ur_ik_batch_gives_the_same_solutions_as_single_calls(model):
    robot, rng = kin.load(model), np.random.default_rng(16)
    Q = robot.random_q_batch(300, rng)
    Q[:20, 4] = 0.0  # wrist singular
    targets = ur_table(model).fk(Q)
    targets[-1] = kin.make_transform(p=[3.0, 0.0, 0.0])  # out of reach
    batch = cf.ur_ik_batch(targets, model, robot.lower, robot.upper)
    assert batch.shape == (300, 8, 6)
    for k, target in enumerate(targets):
        single = cf.ur_ik(target, model, robot.lower, robot.upper)
        found = batch[k][np.isfinite(batch[k, :, 0])]
        assert np.isnan(batch[k]).all(axis=1).sum() == 8 - len(found)  # a branch is all numbers or all NaN
        if k >= 20:  # away from coinciding branches the rows are the same, in the same order
            np.testing.assert_allclose(found, single, atol=1e-12)
        else:
            assert all(contains(found, s) for s in single) and all(contains(single, s) for s in found)


@pytest.mark.parametrize("model", sorted(cf.UR_PARAMETERS))
def test_ur_ik_agrees_with_example_robot_data_up_to_the_base_link(model):
    # DH frame {0} is the URDF's "base" link and frame {6} its "tool0" (see test_dh_urdf)
    robot, rng = kin.load(model), np.random.default_rng(15)
    for _ in range(100):
        q = robot.random_q(rng)
        base = robot.fk(q, "base")
        target = np.linalg.inv(base) @ robot.fk(q, "tool0")
        solutions = cf.ur_ik(target, model, robot.lower, robot.upper)
        assert contains(solutions, q)
        for s in solutions:
            np.testing.assert_allclose(robot.fk(s, "tool0"), robot.fk(q, "tool0"), rtol=0, atol=1e-9)


def test_ur_ik_has_eight_solutions_for_a_generic_pose():
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.8, 0.2])
    solutions = cf.ur_ik(cf.ur_fk(q))
    assert solutions.shape == (8, 6)
    # 2 shoulders × 2 wrists × 2 elbows: θ1 takes two values, θ5 and θ3 each come in ± pairs
    assert len(np.unique(solutions[:, 0].round(9))) == 2
    np.testing.assert_allclose(np.sort(solutions[:, 2]), -np.sort(solutions[:, 2])[::-1], atol=1e-12)


def test_ur_ik_filters_by_joint_limits():
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.8, 0.2])
    target = cf.ur_fk(q)
    everything = cf.ur_ik(target)
    lower, upper = np.full(6, -np.pi), np.full(6, np.pi)
    lower[4], upper[4] = 0.0, 2 * np.pi  # wrist 2 only turns one way
    lower[0], upper[0] = 0.2, 0.4  # shoulder pan within 0.1 rad of 0.3
    kept = cf.ur_ik(target, lower=lower, upper=upper)
    assert 0 < len(kept) < len(everything)
    assert np.all((kept >= lower) & (kept <= upper))
    expected = [s for s in everything if 0.2 <= s[0] <= 0.4]
    assert len(kept) == len(expected) and all(contains(kept, s) for s in expected)
    # an angle outside the limits is moved by 2π when that brings it inside
    shifted = cf.ur_ik(target, lower=np.zeros(6), upper=np.full(6, 2 * np.pi))
    assert np.all(shifted >= 0) and all(contains(shifted, s) for s in everything)


def test_ur_ik_at_and_near_the_wrist_singularity_and_out_of_reach():
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.0, 0.2])  # θ5 = 0: joints 4 and 6 line up, θ6 is free
    target = cf.ur_fk(q)
    solutions = cf.ur_ik(target)
    singular = [s for s in solutions if abs(s[4]) < 1e-12]
    assert singular and all(s[5] == 0.0 for s in singular)
    np.testing.assert_allclose(kin.load_description(ROOT / "robots" / "ur5_dh.toml").fk(solutions),
                               np.broadcast_to(target, (len(solutions), 4, 4)), atol=1e-9)
    for t5 in (1e-7, -1e-9, np.pi - 1e-8):  # close to it, the original is still found
        q[4] = t5
        assert contains(cf.ur_ik(cf.ur_fk(q)), q, tol=1e-6)
    far = kin.make_transform(p=[2.0, 0.0, 0.5])
    assert cf.ur_ik(far).shape == (0, 6)


def test_ur_ik_rejects_bad_input():
    with pytest.raises(kin.KinematicsError, match="rotation"):
        cf.ur_ik(np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(kin.KinematicsError, match="finite"):
        cf.ur_ik(np.full((4, 4), np.nan))
    with pytest.raises(kin.KinematicsError, match="shape"):
        cf.ur_ik(np.eye(3))
    with pytest.raises(kin.KinematicsError, match="ur3, ur5, ur10"):
        cf.ur_ik(np.eye(4), arm="ur7")
    with pytest.raises(kin.KinematicsError, match="lower must be 6 joint limits"):
        cf.ur_ik(np.eye(4), lower=[0.0, 1.0])
    for limits in (np.full(6, np.nan), [np.nan] * 6):
        with pytest.raises(kin.KinematicsError, match="upper must be 6 joint limits"):
            cf.ur_ik(np.eye(4), upper=limits)
        with pytest.raises(kin.KinematicsError, match="upper must be 6 joint limits"):
            cf.ur_ik_batch(np.eye(4)[None], upper=limits)


def test_ur_batch_trigonometry_is_exact_to_rounding():
    # ur_ik_batch takes cos and sin from one tangent of the half angle
    # (its wrapping is kin.wrap_angle's, tests/test_angles.py)
    from kinematics.closed_form.ur import _cos_sin

    rng = np.random.default_rng(17)
    edges = [0.0, 1e-300, 1e-9, np.pi / 2, np.pi, np.nextafter(np.pi, 0.0), np.pi - 1e-9]
    angles = np.concatenate([rng.uniform(-np.pi, np.pi, 100_000), edges, np.negative(edges)])
    c, s = _cos_sin(angles)
    np.testing.assert_allclose(c, np.cos(angles), rtol=0, atol=4.5e-16)
    np.testing.assert_allclose(s, np.sin(angles), rtol=0, atol=4.5e-16)
