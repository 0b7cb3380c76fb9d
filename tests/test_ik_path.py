"""Cartesian paths to joint paths (``robot.ik_path``, :mod:`kinematics.ik.path`).

References: forward kinematics of every returned configuration; the bound ‖Δq‖ ≤ ‖J⁺‖·‖Δx‖ of a continuous
path to first order, with J⁺ from numpy's pseudoinverse at each solution (§3.9.3); the analytic solver's
verdict on reachability.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import kinematics as kin


@pytest.fixture(scope="module")
def ur5():
    return kin.load("ur5")


@pytest.fixture(scope="module")
def panda():
    return kin.load("panda")


def line(start, offset, n):
    poses = np.repeat(start[None], n, axis=0)
    poses[:, :3, 3] += np.linspace(0.0, 1.0, n)[:, None] * np.asarray(offset)
    return poses


def circle(start, radius, n, normal=(0.0, 0.0, 1.0)):
    """A circle through start's position (its centre ``radius`` away along x), the orientation turning along."""
    poses = np.repeat(start[None], n, axis=0)
    t = np.linspace(0.0, 2 * np.pi, n)
    u, v = np.array([1.0, 0.0, 0.0]), np.cross(normal, [1.0, 0.0, 0.0])
    centre = start[:3, 3] + radius * u
    poses[:, :3, 3] = centre - radius * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
    poses[:, :3, :3] = Rotation.from_rotvec(0.3 * np.sin(t)[:, None] * np.asarray(normal)).as_matrix() @ start[:3, :3]
    return poses


def check_continuity(robot, result, poses, factor=2.0, columns=None):
    """Each pose reached (FK), and each joint step within factor·‖J⁺‖·‖Δx‖ (plus a second-order margin); J has
    the ``columns`` of the joints that move (all but the held ones)."""
    assert result.success.all(), result.message
    for q, T in zip(result.q, poses, strict=True):
        np.testing.assert_allclose(robot.fk(q), T, atol=1e-6)
    for k in range(1, len(poses)):
        dx = np.concatenate([poses[k, :3, 3] - poses[k - 1, :3, 3],
                             Rotation.from_matrix(poses[k, :3, :3] @ poses[k - 1, :3, :3].T).as_rotvec()])
        J = robot.jacobian(result.q[k - 1])[:, slice(None) if columns is None else columns]
        bound = np.linalg.norm(np.linalg.pinv(J), 2) * np.linalg.norm(dx)
        assert np.linalg.norm(result.q[k] - result.q[k - 1]) <= factor * bound + 1e-6, k
    assert np.abs(np.diff(result.q, axis=0)).max() < np.pi  # no 2π jumps
    assert not result.jumps.any()


def test_ur5_line_and_circle_analytic(ur5):
    q = np.array([0.3, -1.2, 1.4, -1.6, -1.5, 0.4])
    start = ur5.fk(q)
    for poses in (line(start, [0.0, 0.25, -0.15], 60), circle(start, 0.08, 80)):
        result = ur5.ik_path(poses, q0=q)
        assert result.method == "analytic"
        check_continuity(ur5, result, poses)
        np.testing.assert_allclose(result.q[0], q, atol=1e-8)  # the branch of q0


def test_ur5_numerical_path(ur5):
    q = np.array([0.3, -1.2, 1.4, -1.6, -1.5, 0.4])
    poses = line(ur5.fk(q), [0.1, 0.2, 0.0], 40)
    result = ur5.ik_path(poses, q0=q, method="dls")
    assert result.method == "dls"
    check_continuity(ur5, result, poses)


def test_the_numerical_keywords_of_ik_reach_each_solve(ur5):
    """max_iter and restarts bound each pose's iterations (as in robot.ik: iterations over all starts); the same
    rng gives the same path."""
    q = np.array([0.3, -1.2, 1.4, -1.6, -1.5, 0.4])
    poses = line(ur5.fk(q), [0.1, 0.2, 0.0], 10)
    far = q + 1.0  # far from the path: two steps per start are not enough for every pose
    tight = ur5.ik_path(poses, q0=far, method="dls", max_iter=2, restarts=1, rng=3)
    assert np.all(tight.iterations <= 2 * 2)
    assert not tight.success.all()
    again = ur5.ik_path(poses, q0=far, method="dls", max_iter=2, restarts=1, rng=3)
    np.testing.assert_array_equal(again.q, tight.q)
    roomy = ur5.ik_path(poses, q0=far, method="dls", max_iter=100, rng=3)
    assert roomy.success.all()
    for keyword, value in (("max_iter", 0), ("restarts", -1), ("respect_limits", "yes"), ("rng", "x")):
        with pytest.raises(kin.KinematicsError, match=keyword):
            ur5.ik_path(poses, **{keyword: value})


def test_panda_line_and_circle(panda):
    q = np.array([0.2, 0.5, 0.1, -2.0, 0.4, 1.8, 0.6, 0.02, 0.02])  # away from the singularities (q2, q6 ≠ 0)
    start = panda.fk(q)
    for poses in (line(start, [0.15, -0.2, 0.1], 50), circle(start, 0.06, 60, normal=(0.0, 1.0, 0.0))):
        result = panda.ik_path(poses, q0=q, method="dls")
        assert result.method == "dls"
        check_continuity(panda, result, poses)
        assert panda.ik_path(poses, q0=q).method == "dls"  # auto: analytic would have to hold a joint
        held = panda.ik_path(poses, q0=q, method="analytic")
        assert held.method == "analytic" and "panda_joint7" in held.message  # joint 7 held at q0
        np.testing.assert_array_equal(held.q[:, 6], q[6])
        check_continuity(panda, held, poses, columns=slice(0, 6))  # the bound of the six joints that move


def test_the_report_names_unreachable_and_singular_stretches(ur5):
    q = np.array([0.0, -1.0, 1.0, -1.5, 0.2, 0.0])
    start = ur5.fk(q)
    far = line(start, [1.5, 0.0, 0.0], 30)  # runs out of reach
    result = ur5.ik_path(far, q0=q)
    reachable = np.array([len(ur5.ik_solutions(T)) > 0 for T in far])
    assert not reachable.all() and reachable[0]
    np.testing.assert_array_equal(result.success, reachable)
    assert "unreachable at poses" in result.message
    # a path through the wrist singularity (joint 5 through 0): the rows there are flagged
    Q = np.repeat(q[None], 21, axis=0)
    Q[:, 4] = np.linspace(0.2, -0.2, 21)
    through = ur5.fk_batch(Q)
    result = ur5.ik_path(through, q0=q)
    assert result.success.all()
    sigma = np.array([np.linalg.svd(ur5.jacobian(x), compute_uv=False)[-1] for x in result.q])
    np.testing.assert_array_equal(result.singular, sigma < 1e-3)
    assert result.singular.any() and "near a singularity" in result.message


def test_bad_input(ur5):
    with pytest.raises(kin.KinematicsError, match="poses"):
        ur5.ik_path(np.zeros((3, 3)))
    with pytest.raises(kin.KinematicsError, match="poses"):
        ur5.ik_path(np.full((2, 4, 4), np.nan))
    with pytest.raises(kin.KinematicsError, match="method"):
        ur5.ik_path(ur5.fk_batch(ur5.random_q_batch(2, 0)), method="magic")
