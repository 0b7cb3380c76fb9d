"""collision_free inverse kinematics (kinematics.ik.collision and the solver's collision_free=True).

References: raw Pinocchio collision checks (its own geometry model and SRDF reader), forward kinematics for
the targets, and the UR5's analytic branches (kin.closed_form.ur_ik) checked by FK.
"""

import numpy as np
import pinocchio as pin
import pytest

import kinematics as kin
from kinematics.robot.example_robot_data import share_dir, srdf_path, urdf_path

FOLDED = np.array([0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.01, 0.01])


def raw_checker(name: str, robot: kin.Robot):
    """in_collision by raw Pinocchio: its geometry, its SRDF reader, and adjacent bodies (a joint and its
    parent) removed."""
    geometry = pin.buildGeomFromUrdf(robot.model, str(urdf_path(name)), pin.COLLISION, package_dirs=[str(share_dir())])
    geometry.addAllCollisionPairs()
    srdf = srdf_path(name) or urdf_path(name).parent.parent / "srdf" / f"{urdf_path(name).stem}.srdf"
    pin.removeCollisionPairs(robot.model, geometry, str(srdf))
    parents, objects = robot.model.parents, geometry.geometryObjects
    for pair in list(geometry.collisionPairs):
        a, b = objects[pair.first].parentJoint, objects[pair.second].parentJoint
        if parents[a] == b or parents[b] == a:
            geometry.removeCollisionPair(pair)
    data, geometry_data = robot.model.createData(), pin.GeometryData(geometry)

    def collides(q):
        return pin.computeCollisions(robot.model, data, geometry, geometry_data, robot.pinocchio_q(q), True)

    return collides


@pytest.fixture(scope="module")
def panda():
    return kin.load("panda")


@pytest.fixture(scope="module")
def raw_panda(panda):
    return raw_checker("panda", panda)


def test_a_colliding_start_is_traded_for_a_collision_free_solution(panda, raw_panda):
    Q = panda.random_q_batch(400, rng=3)
    q_hit = next(q for q in Q if raw_panda(q) and panda.ik(panda.fk(q), q0=q, collision_free=True, rng=1).success)
    target = panda.fk(q_hit)
    plain = panda.ik(target, q0=q_hit)
    assert plain.success and plain.in_collision is None and raw_panda(plain.q)  # not checked: q0 itself
    result = panda.ik(target, q0=q_hit, collision_free=True, rng=1)
    assert result.success and result.in_collision is False and not raw_panda(result.q)
    assert "in self-collision rejected" in result.message
    assert np.abs(panda.fk(result.q) - target).max() < 1e-5
    assert np.all(result.q >= panda.lower) and np.all(result.q <= panda.upper)


def test_a_target_reached_only_through_itself_fails_and_says_so(panda, raw_panda):
    target = panda.fk(FOLDED)  # the hand inside link 1: every configuration that reaches it collides
    result = panda.ik(target, q0=FOLDED, collision_free=True, rng=0, restarts=20)
    assert not result.success and result.in_collision is True
    assert raw_panda(result.q) and result.position_error <= 1e-6
    assert "self-collision" in result.message


def test_without_q0_and_for_a_free_target_nothing_changes(panda, raw_panda):
    target = panda.fk(panda.named_q("default"))
    result = panda.ik(target, collision_free=True, rng=2)
    assert result.success and result.in_collision is False and not raw_panda(result.q)
    failed = panda.ik(np.array([3.0, 0.0, 0.0]), collision_free=True, restarts=2, rng=0)  # out of reach
    assert not failed.success and failed.in_collision == raw_panda(failed.q)


@pytest.mark.parametrize("value", [1, 0, "yes", None, np.array([True])])
def test_collision_free_must_be_a_boolean(panda, value):
    with pytest.raises(kin.KinematicsError, match="collision_free"):
        panda.ik(panda.fk(FOLDED), collision_free=value)


def test_ur5_branches_that_collide_are_filtered_as_raw_pinocchio_says():
    """1000 random targets: the analytic branches (§3.8), each checked by FK, then filtered for self-collision."""
    ur5 = kin.load("ur5")
    raw = raw_checker("ur5", ur5)
    to_dh = np.linalg.inv(ur5.fk(ur5.neutral(), "base"))  # world → the UR's DH frame {0} (README tour)
    rng = np.random.default_rng(0)
    losing, dropped, total = 0, 0, 0
    for _ in range(1000):
        target = ur5.fk(ur5.random_q(rng), "tool0")
        branches = kin.closed_form.ur_ik(to_dh @ target, "ur5", ur5.lower, ur5.upper)
        mask = kin.ik.collision_free_mask(ur5, branches)
        assert mask.tolist() == [not raw(q) for q in branches]
        kept = kin.ik.drop_colliding(ur5, branches)
        np.testing.assert_array_equal(kept, branches[mask])
        for q in kept:
            assert np.abs(ur5.fk(q, "tool0") - target).max() < 1e-9
        losing += not mask.all()
        dropped += int((~mask).sum())
        total += len(branches)
    # about a fifth of the targets lose at least one branch to self-collision (224 of 1000 with this seed)
    assert 100 < losing < 400 and 0 < dropped < total


def test_the_filters_take_bad_input_as_everywhere_else():
    robot = kin.load("robots/planar_3r.toml")
    assert kin.ik.drop_colliding(robot, np.zeros((0, 3))).shape == (0, 3)
    for bad in (np.zeros((2, 2)), "Q", np.full((1, 3), np.nan)):
        with pytest.raises(kin.KinematicsError, match="Q"):
            kin.ik.collision_free_mask(robot, bad)
        with pytest.raises(kin.KinematicsError, match="Q"):
            kin.ik.drop_colliding(robot, bad)


def test_every_ik_entry_point_filters_self_collision():
    """ik_solutions, ik(method="analytic"), ik_batch, ik_path and reachability_map with collision_free=True
    return only configurations that raw in_collision calls free (the UR5, whose branches collide often)."""
    robot = kin.load("ur5")
    rng = np.random.default_rng(11)
    Q = robot.random_q_batch(60, rng)
    targets = robot.fk_batch(Q)
    lost = 0
    for T in targets:
        every = robot.ik_solutions(T)
        free = robot.ik_solutions(T, collision_free=True)
        expected = every[~np.array([robot.in_collision(q) for q in every], dtype=bool)] if len(every) else every
        np.testing.assert_array_equal(free, expected)
        lost += len(every) - len(free)
        nearest = robot.ik(T, method="analytic", q0=Q[0], collision_free=True)
        assert nearest.in_collision is (len(free) == 0)
        if len(free):
            assert nearest.success and not robot.in_collision(nearest.q)
    assert lost > 0  # the filter had something to drop
    batch = robot.ik_batch(targets, collision_free=True, rng=0)
    assert batch.in_collision is not None and batch.in_collision.shape == (60,)
    np.testing.assert_array_equal(batch.in_collision, robot.in_collision_batch(batch.q))
    assert not np.any(batch.success & batch.in_collision)
    assert batch.success.mean() >= 0.9
    analytic = robot.ik_batch(targets, method="analytic", collision_free=True)
    np.testing.assert_array_equal(analytic.in_collision, robot.in_collision_batch(analytic.q))
    assert not np.any(analytic.success & analytic.in_collision)
    path = robot.ik_path(robot.fk_batch(np.linspace(Q[1], Q[2], 8)), q0=Q[1], collision_free=True)
    np.testing.assert_array_equal(path.in_collision, robot.in_collision_batch(path.q))
    assert not np.any(path.success & path.in_collision)
    with pytest.raises(kin.KinematicsError, match="collision_free"):
        robot.ik_batch(targets, collision_free="yes")


def test_a_held_joint_stays_held_when_colliding_solutions_are_solved_again(panda):
    """ik_batch with fixed= and collision_free=True: the targets of colliding configurations (panda_joint7 at 0.5),
    started from them, are solved again from random starts with the joint still held (robot.ik, which holds no
    joint, used to move it and report success)."""
    rng = np.random.default_rng(41)
    Q = panda.random_q_batch(3000, rng)
    Q = Q[panda.in_collision_batch(Q)][:8]
    Q[:, 6] = 0.5
    Q = Q[panda.in_collision_batch(Q)][:4]
    result = panda.ik_batch(panda.fk_batch(Q), q0=Q, fixed={"panda_joint7": 0.5}, collision_free=True, rng=1)
    assert "solved again" in result.message
    np.testing.assert_array_equal(result.q[:, 6], 0.5)
    assert not np.any(result.success & panda.in_collision_batch(result.q))
    for T, q, ok in zip(panda.fk_batch(Q), result.q, result.success, strict=True):
        if ok:
            np.testing.assert_allclose(panda.fk(q), T, atol=1e-5)


def test_reachability_counts_only_collision_free_reach():
    robot = kin.load("ur5")
    plain = kin.workspace.reachability_map(robot, resolution=0.4, orientations=6, rng=1, scheduler="sync")
    free = kin.workspace.reachability_map(robot, resolution=0.4, orientations=6, rng=1, scheduler="sync",
                                          collision_free=True)
    np.testing.assert_array_equal(free.centers, plain.centers)
    assert np.all(free.reached <= plain.reached)  # never more reach
    # every orientation still counted reached has a collision-free analytic solution
    for c, row in zip(free.centers, free.reached, strict=True):
        for quat, reached in zip(free.orientations, row, strict=True):
            T = kin.make_transform(kin.quat_to_matrix(quat), c)
            assert reached == (len(robot.ik_solutions(T, free.frame, collision_free=True)) > 0)
