"""kin.exercises: every checker accepts the answer a second method gives (the package's own functions, Pinocchio,
the closed forms) and names what is off in the typical wrong answers, without showing the solution."""

import warnings
from pathlib import Path

import numpy as np
import pytest

import kinematics as kin
from kinematics.exercises import check

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
R_CHEST = kin.euler_to_matrix([np.pi / 2] * 3, "XYZ", "current")  # Example 3.4, Eq. 3.124


def wrong(exercise, answer, *words):
    feedback = check(exercise, answer)
    assert not feedback and not feedback.correct, feedback
    for word in words:
        assert word in feedback.message, feedback
    return feedback


def test_every_exercise_has_a_registered_checker_and_none_means_no_answer_yet():
    ids = kin.exercises.exercises()
    assert len(ids) >= 21 and all(len(kin.exercises.exercises(f"0{n}")) >= 3 for n in range(1, 8))
    for exercise in ids:
        feedback = check(exercise, None)
        assert not feedback and "no answer yet" in feedback.message
        assert exercise in kin.exercises.describe(exercise)
    with pytest.raises(kin.KinematicsError, match="exercise must be one of"):
        check("99.9", 1.0)
    assert "✔" in str(check("02.4", np.pi)) and "correct" in check("02.4", np.pi)._repr_markdown_()


def test_01_chest_rotation():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        angles = kin.matrix_to_euler(R_CHEST, "ZYZ")
    assert check("01.1", angles)
    wrong("01.1", np.degrees(angles), "degrees")
    wrong("01.1", [1.0, 2.0], "shape")
    locking = set()
    for order in ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            kin.matrix_to_euler(R_CHEST, order)
        if any(issubclass(w.category, kin.GimbalLockWarning) for w in caught):
            locking.add(order)
    assert check("01.2", locking)  # the package's warnings agree with the hand rule of the checker
    wrong("01.2", locking - {"XYZ"}, "missing")
    wrong("01.2", {"ABC"}, "not Euler orders")
    q = kin.matrix_to_quat(R_CHEST)
    assert check("01.3", q) and check("01.3", -q)
    wrong("01.3", kin.quat_to_xyzw(q) if abs(q[0]) > 1e-9 else np.roll(q, -1), "scalar")
    wrong("01.3", 2 * q, "unit")


def test_02_transforms():
    H21 = kin.make_transform([[0, -1, 0], [-1, 0, 0], [0, 0, -1]], [0.5, 0.5, 1.0])  # Eq. 3.145
    H31 = kin.make_transform([[0, 1, 0], [-1, 0, 0], [0, 0, 1]], [0.5, 0.5, 0.0])  # Eq. 3.147
    assert check("02.1", kin.invert_transform(H21) @ H31)
    wrong("02.1", H31 @ H21, "order")
    assert check("02.2", kin.make_transform(kin.rot_z(np.pi), [0.3, -0.2, 0.0]))  # a half turn, p ⟂ its axis
    wrong("02.2", kin.make_transform(kin.rot_z(np.pi), [0.3, -0.2, 0.5]), "R p + p")
    wrong("02.2", kin.make_transform(kin.rot_z(0.4), [0.3, 0.0, 0.0]), "half turn")
    wrong("02.2", np.eye(4), "identity")
    # the fixed point of c ↦ R c + p, from Pinocchio's log of the displacement: the axis point ω × v / |ω|²
    import pinocchio as pin

    twist = pin.log6(pin.SE3(kin.make_transform(kin.rot_z(0.9), [1.0, 0.4, 0.0])))
    v, w = twist.linear, twist.angular
    assert check("02.3", (np.cross(w, v) / (w @ w))[:2])
    wrong("02.3", [1.0, 0.4], "moves")
    assert check("02.4", np.pi)
    wrong("02.4", 0.0, "circle")


def test_03_configuration_spaces():
    assert check("03.1", (8, "ℝ³ × SO(3) × 𝕊 × ℝ")) and check("03.1", (8, "R^3 x S^3 x S x R"))
    urdf = """<robot name="drone"><link name="world"/><link name="body"/><link name="l1"/><link name="l2"/>
      <joint name="fly" type="floating"><parent link="world"/><child link="body"/></joint>
      <joint name="turn" type="revolute"><parent link="body"/><child link="l1"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="slide" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/>
        <limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>"""
    space = kin.Robot.from_urdf(urdf).configuration_space()
    assert check("03.1", (space.dimension, str(space)))  # what the library says, read by the checker
    wrong("03.1", (8, "ℝ³ × 𝕊 × 𝕊 × 𝕊 × 𝕊 × ℝ"), "three circles")
    wrong("03.1", (6, "ℝ³ × SO(3) × 𝕊 × ℝ"), "dimension")
    wrong("03.1", (8, "ℝ³ × SO(3) × 𝕊"), "lines")
    wrong("03.1", "ℝ³", "pair")
    arm = kin.load(ROBOTS / "planar_2r.toml").configuration_space()
    assert check("03.2", arm.difference([-3.0, 2.9], [3.0, -2.9]))
    wrong("03.2", [-6.0, 5.8], "numbers")
    pan_tilt = kin.Robot.from_urdf("""<robot name="pt"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="pan" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
      <joint name="tilt" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/></joint></robot>""")
    d = np.array([0.5, 0.5, -np.sqrt(0.5)])
    # second method: numerical IK from many starts, keeping the distinct solutions
    found = []
    for start in np.random.default_rng(0).uniform(-np.pi, np.pi, (40, 2)):
        q = start
        for _ in range(50):  # Gauss–Newton on the pointing direction
            e = d - pan_tilt.fk(q, "c")[:3, 0]
            J = np.column_stack([(pan_tilt.fk(q + h, "c")[:3, 0] - pan_tilt.fk(q - h, "c")[:3, 0]) / 2e-6
                                 for h in np.eye(2) * 1e-6])
            q = q + np.linalg.lstsq(J, e, rcond=None)[0]
        q = kin.wrap_angle(q)
        if np.linalg.norm(d - pan_tilt.fk(q, "c")[:3, 0]) < 1e-10 and not any(np.allclose(q, f) for f in found):
            found.append(q)
    assert len(found) == 2 and check("03.3", found)
    wrong("03.3", found[:1], "1 of the 2")
    wrong("03.3", [found[0], found[0] + [2 * np.pi, 0]], "same point")
    # the continuous lift of Rz(2πt): slerp-free, sign chosen step by step to stay near the previous quaternion
    lifts = []
    for turns in (1, 2):
        q = np.array([1.0, 0.0, 0.0, 0.0])
        for t in np.linspace(0, 1, 201)[1:]:
            nxt = kin.matrix_to_quat(kin.rot_z(2 * np.pi * turns * t))
            q = nxt if nxt @ q >= 0 else -nxt
        lifts.append(q)
    assert check("03.4", lifts)
    wrong("03.4", [[1, 0, 0, 0], [1, 0, 0, 0]], "canonical")


def table_rows(robot_file):
    table = kin.load_description(ROBOTS / robot_file)
    return table, [(l.a, l.alpha, l.d, l.theta, l.joint) for l in table.links]


def test_04_dh_tables_through_pinocchio():
    assert check("04.1", kin.load_description(ROBOTS / "planar_2r.toml"))
    stanford, rows = table_rows("stanford_arm.toml")
    assert check("04.2", stanford) and check("04.2", rows)
    revolute = [(*row[:4], "revolute") for row in rows]
    wrong("04.2", revolute, "joint 3", "prismatic")
    shifted = [*rows[:1], (rows[1][0], rows[1][1], 0.2, rows[1][3], rows[1][4]), *rows[2:]]
    wrong("04.2", shifted, "row 2")
    no_offset = [*rows[:2], (0.0, 0.0, 0.0, 0.0, "prismatic"), *rows[3:]]
    wrong("04.2", no_offset, "mm")
    wrong("04.2", rows[:5], "6 joints")
    scara, rows = table_rows("scara.toml")
    assert check("04.3", scara)
    wrong("04.3", [*rows[:1], (rows[1][0], 0.0, *rows[1][2:]), *rows[2:]], "from the SCARA")
    wrong("04.3", "a table", "DHTable")


def test_05_inverse_kinematics():
    solutions = kin.closed_form.planar_3r_ik(0.5, 0.5, 0.2, 0.6, 0.5, 0.3)
    assert check("05.1", solutions)
    # second method: Pinocchio's numerical IK on robots/planar_3r.toml reaches one of them
    arm = kin.load(ROBOTS / "planar_3r.toml")
    H = kin.make_transform(kin.rot_z(0.3), [0.6, 0.5, 0.0])
    result = arm.ik(H, q0=np.array(solutions[0]) + 0.1)
    assert result.success and check("05.1", [result.q, solutions[1]])
    wrong("05.1", solutions[:1], "there are 2")
    wrong("05.1", [solutions[0], solutions[0]], "same configuration")
    wrong("05.1", [[0.0, 0.0, 0.0]], "mm")
    assert check("05.2", (0.3, 0.9))
    wrong("05.2", (0.0, 0.9), "hole")
    J = kin.closed_form.planar_2r_jacobian(0.5, 0.5, 0.3, 0.05)[:2]
    e = np.array([0.05, 0.02])
    assert check("05.3", kin.inverse_velocity(J, e, method="dls", damping=0.1))
    wrong("05.3", np.linalg.solve(J, e), "undamped")
    wrong("05.3", J.T @ np.linalg.solve(J @ J.T + 0.1 * np.eye(2), e), "λ² I")


def test_06_velocity_kinematics():
    q = np.array([8 * np.pi / 15, -np.pi / 2])
    arm = kin.load(ROBOTS / "planar_2r.toml")  # l1 = l2 = 0.5 m, through Pinocchio
    v = arm.jacobian(q)[:2] @ [-1.0, 1.0]
    np.testing.assert_allclose(v, [0.497261, 0.052264], atol=1e-6)  # Eq. 3.228 as printed
    assert check("06.1", v / v[0])  # it reaches the short rail x = 1 m first
    wrong("06.1", [1.0, -v[1] / v[0]], "sign")
    rates = kin.inverse_velocity(arm.jacobian(q)[:2], [0.0, 10.0], method="inverse")
    assert check("06.2", rates)
    corner = kin.inverse_velocity(arm.jacobian(q)[:2], 10 * np.array([2.0, 1.0]) / np.sqrt(5), method="inverse")
    np.testing.assert_allclose(corner, [-18.725, 25.751], atol=2e-3)  # Eq. 3.234 as printed
    wrong("06.2", corner, "corner pocket")
    wrong("06.2", 2 * rates, "m/s")
    arm3 = kin.load(ROBOTS / "planar_3r.toml")
    N = kin.null_space(arm3.jacobian([0.3, 0.8, -0.5])[:2])
    assert N.shape == (3, 1) and check("06.3", N[:, 0])
    wrong("06.3", [0.0, 0.0, 0.0], "zero")
    wrong("06.3", [1.0, 0.0, 0.0], "still moves")


def test_07_mobile_robots():
    # four-wheel steering: every wheel's axle aimed at (0, 2)
    P = np.array([(-0.6, -0.4), (0.6, -0.4), (0.6, 0.4), (-0.6, 0.4)])
    Y = np.array([0.0, 2.0]) - P
    assert kin.mobile.instantaneous_center(P, Y).consistent  # the package agrees: one centre
    assert check("07.1", (P, Y))
    wrong("07.1", (P, np.tile([0.0, 1.0], (4, 1))), "infinity")  # the unsteered cart of Fig. 3.5
    turned = Y.copy()
    turned[3] = [1.0, 0.0]
    assert not kin.mobile.instantaneous_center(P, turned).consistent
    assert check("07.2", (P, turned))
    wrong("07.2", (P, np.tile([0.0, 1.0], (4, 1))), "drive straight")  # A t = b inconsistent, yet it moves
    wrong("07.2", (P, Y), "turn")
    wrong("07.1", (P[:3], Y[:3]), "shape")
    drive = kin.mobile.DifferentialDrive(0.4)
    speeds = drive.inverse(0.6, 0.6 / 1.5)
    assert check("07.3", speeds)
    path = kin.mobile.simulate(drive, [0, 0, 0], [drive.forward(*speeds)] * 100, 2 * np.pi / 0.4 / 100)
    np.testing.assert_allclose(path[-1], [0, 0, 0], atol=1e-9)  # one lap closes
    wrong("07.3", speeds[::-1], "swapped")
    bike = kin.mobile.Bicycle(1.2)
    alpha = bike.steering_angle(-1.0, 0.5)
    assert check("07.4", alpha)
    wrong("07.4", np.arctan2(1.2 * 0.5, -1.0), "±90°")  # Eq. 3.47 as printed
    wrong("07.4", np.degrees(alpha), "degrees")
