"""Analytic inverse kinematics (:mod:`kinematics.ik.analytic`, EAIK built from the Pinocchio model).

References: the configuration that generated each target; the project's hand-derived UR closed form
(``kin.closed_form.ur_ik``, Hawkins' derivation); EAIK's own solver built independently from the published DH
parameters (``eaik.IK_DH.DhRobot``); forward kinematics of Pinocchio; scipy's rotation angle.
"""

from pathlib import Path

import numpy as np
import pytest
from eaik.IK_DH import DhRobot
from scipy.spatial.transform import Rotation

import kinematics as kin
from kinematics import closed_form as cf

ROOT = Path(__file__).resolve().parents[1]
UR_ALPHA = np.array([np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0])
TWO_PI = 2 * np.pi


def wrapped(a):
    return np.angle(np.exp(1j * np.asarray(a, dtype=float)))


def contains(rows, q, columns=None, tol=1e-7):
    """Whether some row equals q mod 2π (on ``columns``)."""
    columns = slice(None) if columns is None else columns
    return len(rows) > 0 and np.abs(wrapped(rows[:, columns] - q[columns])).max(axis=1).min() < tol


def within_limits_count(Q, is_ls, lower, upper):
    """EAIK's rows that are exact, distinct mod 2π and can be turned into the limits."""
    kept = []
    for q, ls in zip(np.asarray(Q), is_ls, strict=True):
        if ls:
            continue
        fits = True
        for angle, lo, hi in zip(q, lower, upper, strict=True):
            candidates = angle + TWO_PI * np.arange(-3, 4)
            fits &= bool(((candidates >= lo) & (candidates <= hi)).any())
        if fits and not any(np.abs(wrapped(q - k)).max() < 1e-7 for k in kept):
            kept.append(q)
    return len(kept)


def check_rows(robot, rows, T, frame=None):
    """Every row within the limits, each angle its representative nearest 0, reproducing T to 1e-9 by FK, and
    the rows distinct mod 2π."""
    assert rows.shape[1] == robot.dof
    assert np.all(rows >= robot.lower) and np.all(rows <= robot.upper)
    for q in rows:
        np.testing.assert_allclose(robot.fk(q, frame), T, atol=1e-9, rtol=0)
        for k in range(robot.dof):  # no other representative within the limits is nearer 0
            for other in (q[k] - TWO_PI, q[k] + TWO_PI):
                assert not (robot.lower[k] <= other <= robot.upper[k]) or abs(other) >= abs(q[k]) - 1e-12
    for i in range(len(rows)):
        for j in range(i):
            assert np.abs(wrapped(rows[i] - rows[j])).max() > 1e-7


@pytest.mark.parametrize("arm", ["ur3", "ur5", "ur10"])
def test_ur_arms_agree_with_the_hand_derived_closed_form_and_with_eaik_from_dh(arm):
    robot = kin.load(arm)
    d1, a2, a3, d4, d5, d6 = cf.UR_PARAMETERS[arm]
    reference = DhRobot(UR_ALPHA, np.array([0, a2, a3, 0, 0, 0]), np.array([d1, 0, 0, d4, d5, d6]))
    base = robot.fk(robot.neutral(), "base")  # DH frame {0} in the world
    rng = np.random.default_rng(1)
    for _ in range(25):
        q = robot.random_q(rng)
        T = robot.fk(q)
        rows = robot.ik_solutions(T)
        check_rows(robot, rows, T)
        assert contains(rows, q)
        T0 = np.linalg.inv(base) @ T
        hand = cf.ur_ik(T0, arm, robot.lower, robot.upper)
        assert len(hand) == len(rows)
        for h in hand:
            assert contains(rows, h)
        solution = reference.IK(T0)
        assert within_limits_count(solution.Q, solution.is_LS, robot.lower, robot.upper) == len(rows)


def test_unverified_rows_are_the_verified_ones():
    ur5 = kin.load("ur5")
    rng = np.random.default_rng(10)
    for _ in range(50):
        T = ur5.fk(ur5.random_q(rng))
        fast, checked = ur5.ik_solutions(T, verify=False), ur5.ik_solutions(T)
        assert len(fast) <= len(checked)
        for row in fast:
            assert contains(checked, row, tol=1e-12)
            np.testing.assert_allclose(ur5.fk(row), T, atol=1e-9, rtol=0)
    with pytest.raises(kin.KinematicsError, match="verify"):
        ur5.ik_solutions(T, verify="yes")


def test_puma560_from_its_dh_file_through_urdf():
    robot = kin.load(ROOT / "robots" / "puma560.toml")
    table = robot.dh
    alpha = np.array([link.alpha for link in table.links])
    a = np.array([link.a for link in table.links])
    d = np.array([link.d for link in table.links])
    assert all(link.theta == 0 and link.offset == 0 for link in table.links)  # EAIK's angles are the joints'
    reference = DhRobot(alpha, a, d)
    rng = np.random.default_rng(2)
    for _ in range(25):
        q = robot.random_q(rng)
        T = robot.fk(q)
        rows = robot.ik_solutions(T)
        check_rows(robot, rows, T)
        assert contains(rows, q)
        solution = reference.IK(table.fk(q))  # the DH product, independent of the URDF and of Pinocchio
        assert within_limits_count(solution.Q, solution.is_LS, robot.lower, robot.upper) == len(rows)


def test_panda_with_joint_7_held_and_the_fingers_held_automatically():
    panda = kin.load("panda")
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = panda.random_q(rng)
        q[7:] = np.clip(0.0, panda.lower[7:], panda.upper[7:])  # the fingers, held nearest 0
        T = panda.fk(q)
        rows = panda.ik_solutions(T, fixed={"panda_joint7": q[6]})
        check_rows(panda, rows, T)
        np.testing.assert_array_equal(rows[:, 6], q[6])
        assert contains(rows, q, slice(0, 7))


def test_redundant_arm_without_fixed_is_told_which_joint_to_hold():
    panda = kin.load("panda")
    with pytest.raises(kin.KinematicsError, match="hold the others with fixed"):
        panda.ik_solutions(panda.fk(panda.random_q(0)))


def test_kinova_j2s6s200_with_its_spherical_wrist_is_solved():
    kinova = kin.load("kinova")
    rng = np.random.default_rng(4)
    for _ in range(20):
        q = kinova.random_q(rng)
        T = kinova.fk(q)
        rows = kinova.ik_solutions(T)
        assert contains(rows, q)
        for row in rows:
            np.testing.assert_allclose(kinova.fk(row), T, atol=1e-9, rtol=0)


@pytest.mark.parametrize("name", ["puma560", "so101", "z1", "kinova"])
def test_a_branch_with_a_joint_exactly_on_its_limit_is_kept(name):
    """The solver returns such a branch a rounding error beyond the stop: it is put on the stop, not dropped
    (before, a third of these configurations lost their own branch, a fifth every branch)."""
    robot = kin.load(name)
    rng = np.random.default_rng(11)
    moving = np.abs(robot.jacobian(robot.random_q(rng))).max(axis=0) > 0  # the chain (a gripper is held at 0)
    bounded = np.flatnonzero(moving & np.isfinite(robot.lower) & (robot.upper - robot.lower < TWO_PI))
    tried = 0
    for _ in range(100):
        q = robot.random_q(rng)
        k = rng.choice(bounded)
        q[k] = robot.lower[k] if rng.random() < 0.5 else robot.upper[k]
        s = np.linalg.svd(robot.jacobian(q)[:, moving], compute_uv=False)
        if s[-1] < 1e-3 * s[0]:  # near a singularity the branch count is not the point
            continue
        tried += 1
        if tried > 12:
            break
        T = robot.fk(q)
        rows = robot.ik_solutions(T)
        check_rows(robot, rows, T)
        assert contains(rows, q, moving), (q, rows)
        result = robot.ik(T, method="analytic", q0=q)
        assert result.success and np.abs(wrapped(result.q - q)[moving]).max() < 1e-7
        batch = robot.ik_batch(T[None], method="analytic", q0=q)
        assert batch.success[0] and np.abs(wrapped(batch.q[0] - q)[moving]).max() < 1e-7
        assert np.all(batch.q[0] >= robot.lower) and np.all(batch.q[0] <= robot.upper)
    assert tried > 12


@pytest.mark.parametrize("name, q", [
    ("ur5", [0.0, -np.pi / 2, 0.0, -np.pi / 2, 0.0, 0.0]),   # upright: wrist and shoulder singular
    ("ur5", [0.3, -1.0, 1.2, -0.5, 0.0, 0.7]),               # wrist singular (q5 = 0), generic otherwise
    ("ur5", [0.0, -np.pi / 2, 0.0, -np.pi / 2, 1e-6, 0.0]),  # just off it
    ("talos_arm", [1.642664, -2.443461, 0.0, 0.215239, 0.841239, 0.546099, 0.0]),  # elbow straight, at its stop
])
def test_a_singular_target_keeps_its_branches(name, q):
    """There a branch is a continuum and EAIK's rows miss the target (least squares, or 1e-8 off): they are
    repaired by damped steps, not dropped (before: k = 0, and the analytic ik failed, on reachable targets)."""
    robot = kin.load(name)
    q = np.array(q)
    T = robot.fk(q)
    rows = robot.ik_solutions(T)
    assert len(rows) >= 1
    check_rows(robot, rows, T)
    assert np.abs(wrapped(rows[:, 0] - q[0])).min() < 1e-6  # the generating shoulder branch is among them
    result = robot.ik(T, method="analytic", q0=q)
    assert result.success and result.position_error < 1e-9


def test_out_of_reach_gives_no_rows_even_after_repair():
    ur5 = kin.load("ur5")
    rng = np.random.default_rng(3)
    for _ in range(10):
        T = kin.make_transform(kin.rotvec_to_matrix(rng.normal(size=3)), rng.normal(size=3))
        T[:3, 3] *= 1.2 / np.linalg.norm(T[:3, 3])  # 1.2 m from the base: beyond the UR5's ~1 m reach
        assert len(ur5.ik_solutions(T)) == 0


def test_held_values_are_brought_into_the_limits_or_refused():
    """Every analytic row lies within the limits, the held joints too: a value outside is moved by whole turns
    (the same pose) where one brings it inside, else refused (fixed) or clipped (a start's value)."""
    panda = kin.load("panda")
    q = panda.random_q(np.random.default_rng(0))
    q[7:] = 0.0
    q[6] = 3.5 - 2 * np.pi  # within the limits; 3.5 is the same angle, beyond the upper limit 2.8973
    T = panda.fk(q)
    rows = panda.ik_solutions(T, fixed={"panda_joint7": 3.5})
    check_rows(panda, rows, T)
    assert len(rows) and np.allclose(rows[:, 6], q[6], atol=1e-12) and contains(rows, q)
    batch = panda.ik_batch(np.array([T, T]), method="analytic", fixed={"panda_joint7": 3.5})
    assert batch.success.all() and np.allclose(batch.q[:, 6], q[6], atol=1e-12)
    q0 = q.copy()
    q0[6] = 3.5
    result = panda.ik(T, method="analytic", q0=q0)  # joint 7 held at its q0 value, turned into the limits
    assert result.success and result.q[6] == pytest.approx(q[6], abs=1e-12)
    assert np.all(result.q >= panda.lower) and np.all(result.q <= panda.upper)
    with pytest.raises(kin.KinematicsError, match=r"fixed\['panda_joint7'\] = 3 lies outside the joint's limits"):
        panda.ik_solutions(T, fixed={"panda_joint7": 3.0})  # 3 − 2π = −3.28: no turn brings it inside


def test_the_analytic_methods_honour_tol_and_check_it():
    kinova = kin.load("kinova")
    T = kinova.fk(kinova.random_q(np.random.default_rng(2)))
    tight = kinova.ik_batch(T[None], method="analytic", tol=1e-300)
    loose = kinova.ik_batch(T[None], method="analytic")
    assert loose.success[0] and not tight.success[0]  # the rows reproduce T to ~1e-13, not to 1e-300
    assert not kinova.ik_batch(T[None], method="analytic", orientation_tol=1e-300).success[0]
    assert not kinova.ik(T, method="analytic", tol=1e-300).success and kinova.ik(T, method="analytic").success
    for tol in (-1.0, 0.0, float("nan")):
        with pytest.raises(kin.KinematicsError, match="tol"):
            kinova.ik(T, method="analytic", tol=tol)
    for target in ("abc", [[1, 2], [3]]):
        with pytest.raises(kin.KinematicsError, match="target"):
            kinova.ik(target, method="analytic")


def test_planar_chains_2r_and_3r():
    for name, dof in (("planar_2r", 2), ("planar_3r", 3)):
        robot = kin.load(ROOT / "robots" / f"{name}.toml")
        rng = np.random.default_rng(5)
        for _ in range(10):
            q = robot.random_q(rng)
            T = robot.fk(q)
            rows = robot.ik_solutions(T)
            assert rows.shape[1] == dof and contains(rows, q)
            for row in rows:
                np.testing.assert_allclose(robot.fk(row), T, atol=1e-9, rtol=0)
    # the chapter's closed form (Eqs. 3.170-3.184, l1 = l2 = 0.5) gives both elbows of the tip position; a
    # full pose also fixes the tip's orientation φ = θ1 + θ2, which only one elbow has
    arm = kin.load(ROOT / "robots" / "planar_2r.toml")
    q = np.array([0.4, 1.1])
    branches = np.array(cf.planar_2r_ik(0.5, 0.5, *arm.fk(q)[:2, 3]))
    rows = arm.ik_solutions(arm.fk(q))
    matching = branches[np.abs(wrapped(branches.sum(axis=1) - q.sum())) < 1e-9]
    assert len(branches) == 2 and len(rows) == len(matching) == 1
    assert contains(rows, matching[0])


def test_a_least_squares_row_that_is_nearly_exact_is_polished_and_kept():
    ur5 = kin.load("ur5")
    q = ur5.random_q(2)
    q[2], q[4] = 0.0, 1e-6  # elbow stretched, wrist nearly singular: EAIK flags a row least squares, exact to ~1e-10
    T = ur5.fk(q)
    rows = ur5.ik_solutions(T)  # (EAIK's read-only array once made the polished row fail to be written back)
    check_rows(ur5, rows, T)
    assert len(rows) == len(ur5.ik_solutions(T, verify=False)) + 1
    usual = ur5.fk(ur5.random_q(3))  # every row exact and inside: the fast path
    assert all(r.flags.writeable for r in (rows, ur5.ik_solutions(usual), ur5.ik_solutions(usual, verify=False)))


def test_out_of_reach_gives_no_rows():
    ur5 = kin.load("ur5")
    far = kin.make_transform(p=[2.0, 0.0, 0.3])
    rows = ur5.ik_solutions(far)
    assert rows.shape == (0, 6)
    panda = kin.load("panda")
    assert panda.ik_solutions(far, fixed={"panda_joint7": 0.0}).shape == (0, 9)


def test_no_known_decomposition_raises():
    rng = np.random.default_rng(6)
    links = [kin.DHLink(a, alpha, d, 0.0) for a, alpha, d in
             zip(rng.uniform(0.1, 0.4, 6), rng.uniform(0.3, 1.2, 6), rng.uniform(0.1, 0.3, 6), strict=True)]
    generic = kin.Robot.from_dh(kin.DHTable(links, name="generic_6r"))
    with pytest.raises(kin.KinematicsError, match="no analytic solution is known"):
        generic.ik_solutions(generic.fk(np.zeros(6)))
    xarm = kin.load("xarm7")
    with pytest.raises(kin.KinematicsError, match="no analytic solution is known"):
        xarm.ik_solutions(xarm.fk(np.zeros(7)), fixed={"joint7": 0.0})
    stanford = kin.load(ROOT / "robots" / "stanford_arm.toml")  # a prismatic joint on the chain
    with pytest.raises(kin.KinematicsError, match="prismatic"):
        stanford.ik_solutions(stanford.fk(np.zeros(6)))


def test_ik_analytic_returns_the_branch_nearest_q0():
    ur5 = kin.load("ur5")
    rng = np.random.default_rng(7)
    for _ in range(20):
        T = ur5.fk(ur5.random_q(rng))
        q0 = ur5.random_q(rng)
        result = ur5.ik(T, q0=q0, method="analytic")
        rows = ur5.ik_solutions(T)
        # by hand: every branch with each angle turned (whole turns, within the limits) nearest q0
        best = None
        for row in rows:
            shifted = row.copy()
            for k in range(6):
                options = row[k] + TWO_PI * np.arange(-2, 3)
                options = options[(options >= ur5.lower[k]) & (options <= ur5.upper[k])]
                shifted[k] = options[np.argmin(np.abs(options - q0[k]))]
            distance = np.linalg.norm(shifted - q0)
            if best is None or distance < best[0]:
                best = (distance, shifted)
        assert result.success and result.iterations == 0
        np.testing.assert_allclose(result.q, best[1], atol=1e-9)
        H = ur5.fk(result.q)
        assert np.linalg.norm(H[:3, 3] - T[:3, 3]) < 1e-9
        assert np.linalg.norm(Rotation.from_matrix(T[:3, :3] @ H[:3, :3].T).as_rotvec()) < 1e-9


def test_ik_analytic_holds_the_redundant_joint_at_q0_and_says_so():
    panda = kin.load("panda")
    q = panda.random_q(8)
    q0 = panda.random_q(9)
    q0[6] = q[6]
    result = panda.ik(panda.fk(q), q0=q0, method="analytic")
    assert result.success and result.q[6] == q0[6]
    assert "panda_joint7" in result.message and "held" in result.message
    held = panda.ik(panda.fk(q), q0=q0, method="analytic", fixed={"panda_joint7": q[6]})
    assert held.success and "held at" not in held.message
    unreachable = panda.ik(kin.make_transform(p=[3.0, 0, 0]), method="analytic", fixed={"panda_joint7": 0.0})
    assert not unreachable.success and "no branch" in unreachable.message


@pytest.mark.parametrize("target, fixed, match", [
    (np.full((4, 4), np.nan), None, "target"),
    (np.eye(3), None, "target"),
    ([0.4, 0.1, 0.3], None, r"one 4×4 pose; got shape \(3,\) \(robot.ik takes a position"),
    (np.tile(np.eye(4), (2, 1, 1)), None, r"one 4×4 pose; got shape \(2, 4, 4\).*ik_batch"),
    (np.eye(4), {"no_such_joint": 0.0}, "fixed must name joints"),
    (np.eye(4), {"shoulder_pan_joint": np.inf}, "fixed"),
    (np.eye(4), [("shoulder_pan_joint", 0.0)], "fixed must be a dict"),
])
def test_bad_input_raises_kinematics_error(target, fixed, match):
    ur5 = kin.load("ur5")
    with pytest.raises(kin.KinematicsError, match=match):
        ur5.ik_solutions(target, fixed=fixed)


def test_bad_input_of_ik_analytic():
    ur5 = kin.load("ur5")
    with pytest.raises(kin.KinematicsError, match="target"):
        ur5.ik([0.3, 0.1, 0.2], method="analytic")
    with pytest.raises(kin.KinematicsError, match="q0"):
        ur5.ik(ur5.fk(ur5.neutral()), q0=[np.nan] * 6, method="analytic")
    with pytest.raises(kin.KinematicsError, match="fixed applies"):
        ur5.ik(ur5.fk(ur5.neutral()), fixed={"shoulder_pan_joint": 0.0})
    with pytest.raises(kin.KinematicsError, match="analytic"):
        ur5.ik(ur5.fk(ur5.neutral()), method="closed")
