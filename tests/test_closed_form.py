"""Closed forms of the chapter against Pinocchio on the same arm, and the robot check."""

import numpy as np
import pytest

import kinematics as kin
from kinematics import closed_form as cf
from kinematics.crosscheck import axis_jacobian, check_robot, format_rows

L1, L2 = 0.7, 0.45


def planar_2r_urdf(l1=L1, l2=L2) -> str:
    limit = '<limit lower="-3.2" upper="3.2" effort="1" velocity="1"/>'
    return f"""<robot name="planar_2r">
      <link name="base"/><link name="link1"/><link name="link2"/><link name="tip"/>
      <joint name="theta1" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>{limit}</joint>
      <joint name="theta2" type="revolute"><parent link="link1"/><child link="link2"/>
        <origin xyz="{l1} 0 0"/><axis xyz="0 0 1"/>{limit}</joint>
      <joint name="tip" type="fixed"><parent link="link2"/><child link="tip"/><origin xyz="{l2} 0 0"/></joint>
    </robot>"""


@pytest.fixture(scope="module")
def arm():
    return kin.Robot.from_urdf(planar_2r_urdf())


def test_planar_2r_fk_equals_pinocchio(arm):
    rng = np.random.default_rng(0)
    Q = rng.uniform(-np.pi, np.pi, (1000, 2))
    x, y, phi = cf.planar_2r_fk(L1, L2, Q[:, 0], Q[:, 1])
    H = arm.fk_batch(Q)
    np.testing.assert_allclose(H[:, 0, 3], x, atol=1e-14)
    np.testing.assert_allclose(H[:, 1, 3], y, atol=1e-14)
    np.testing.assert_allclose(np.arctan2(H[:, 1, 0], H[:, 0, 0]), np.angle(np.exp(1j * phi)), atol=1e-12)


def test_planar_2r_jacobian_is_rows_of_pinocchio_jacobian(arm):
    # Eq. 3.221: the 6×2 Jacobian is Eq. 3.212 with zero rows for vz, ωx, ωy
    rng = np.random.default_rng(1)
    for t1, t2 in rng.uniform(-np.pi, np.pi, (200, 2)):
        J6 = arm.jacobian([t1, t2])
        J3 = cf.planar_2r_jacobian(L1, L2, t1, t2)
        np.testing.assert_allclose(J6[[0, 1, 5]], J3, atol=1e-14)
        np.testing.assert_allclose(J6[[2, 3, 4]], 0.0, atol=1e-14)


def test_planar_2r_jacobian_equals_finite_differences_of_eq_3_198():
    rng = np.random.default_rng(2)
    t1, t2 = rng.uniform(-np.pi, np.pi, (2, 100))
    h = 1e-6
    J = cf.planar_2r_jacobian(L1, L2, t1, t2)
    for k, (d1, d2) in enumerate([(h, 0.0), (0.0, h)]):
        plus = np.stack(cf.planar_2r_fk(L1, L2, t1 + d1, t2 + d2), axis=-1)
        minus = np.stack(cf.planar_2r_fk(L1, L2, t1 - d1, t2 - d2), axis=-1)
        np.testing.assert_allclose(J[:, :, k], (plus - minus) / (2 * h), atol=1e-9)


def test_geometric_construction_for_the_planar_arm_is_eq_3_221():
    t1, t2 = 0.4, -1.1
    p1 = [L1 * np.cos(t1), L1 * np.sin(t1), 0.0]  # Eq. 3.219
    x, y, _ = cf.planar_2r_fk(L1, L2, t1, t2)
    J = cf.geometric_jacobian([[0, 0, 1], [0, 0, 1]], [[0, 0, 0], p1], ["revolute", "revolute"], [x, y, 0])
    np.testing.assert_allclose(J[[0, 1, 5]], cf.planar_2r_jacobian(L1, L2, t1, t2), atol=1e-15)
    np.testing.assert_allclose(J[[2, 3, 4]], 0.0)


def test_geometric_construction_prismatic_columns_are_pure_translation():
    J = cf.geometric_jacobian([[1, 0, 0]], [[5, 5, 5]], ["prismatic"], [0, 0, 0])
    np.testing.assert_array_equal(J[:, 0], [1, 0, 0, 0, 0, 0])  # Eq. 3.214 and a zero J_Ω column
    with pytest.raises(kin.KinematicsError, match="kinds"):
        cf.geometric_jacobian([[1, 0, 0]], [[0, 0, 0]], ["spherical"], [0, 0, 0])


def test_bad_lengths_and_angles_are_rejected():
    with pytest.raises(kin.KinematicsError, match="l1"):
        cf.planar_2r_fk(-1.0, 1.0, 0.0, 0.0)
    with pytest.raises(kin.KinematicsError, match="theta2"):
        cf.planar_2r_jacobian(1.0, 1.0, 0.0, np.nan)


@pytest.mark.parametrize("name", ["ur5", "panda", "double_pendulum_continuous", "talos_arm"])
def test_check_passes_on_real_robots(name):
    rows = check_robot(kin.load(name), samples=30)
    assert all(row.ok for row in rows), format_rows(rows)
    assert any("yourdfpy" in row.name for row in rows)


def test_check_catches_a_wrong_jacobian(arm, monkeypatch):
    monkeypatch.setattr(type(arm), "jacobian", lambda self, q, frame=None, reference="world": np.zeros((6, 2)))
    rows = check_robot(arm, samples=5)
    failed = {row.name for row in rows if not row.ok}
    assert "Jacobian vs manifold finite differences" not in failed  # that one uses Pinocchio's raw Jacobian
    assert "Jacobian vs user-coordinate differences" in failed
    assert "Jacobian vs joint-axis construction (Eq. 3.217)" in failed


def test_axis_construction_matches_for_a_tree_with_a_branch(arm):
    panda = kin.load("panda")
    q = panda.random_q(0)
    J = axis_jacobian(panda, q, "panda_leftfinger")
    np.testing.assert_allclose(J, panda.jacobian(q, "panda_leftfinger"), atol=1e-12)
    assert np.all(J[:, 8] == 0.0)  # the right finger does not move the left one
