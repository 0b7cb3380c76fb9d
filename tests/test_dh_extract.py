"""dh_from_robot: DH tables read off URDF chains (chapter §3.7.1).

References: Pinocchio's forward kinematics and Jacobian of the same URDF (the Jacobian's
columns give each joint's axis line independently of the extraction), the published DH
tables of the UR5 and the Panda, the chapter's planar 2R arm (Eq. 3.163 and the closed form
of Eq. 3.198), and the DH tables that DH-built robots were made from.
"""

from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinematics as kin
from kinematics.closed_form import planar_2r_fk
from kinematics.dh import DHLink, DHTable
from kinematics.robot.dh_table import dh_from_robot

# (robot, tip, base): every serial arm of example-robot-data with its default tip, and
# limbs of legged robots, humanoids and mobile manipulators as sub-chains.
CHAINS = [
    ("ur3", None, None), ("ur3_limited", None, None), ("ur3_gripper", None, None),
    ("ur5", None, None), ("ur5_limited", None, None), ("ur5_gripper", None, None),
    ("ur10", None, None), ("ur10_limited", None, None),
    ("panda", "panda_link8", None), ("panda", "panda_hand", None),
    ("kinova", None, None), ("z1", None, None), ("xarm7", None, None),
    ("so100", None, None), ("so101", None, None), ("talos_arm", None, None),
    ("double_pendulum", None, None), ("double_pendulum_continuous", None, None),
    ("double_pendulum_simple", None, None), ("finger_edu", None, None), ("asr_twodof", None, None),
    ("tiago_no_hand", None, None),  # prismatic torso lift, then the arm
    ("solo12", "FL_FOOT", "base_link"), ("anymal", "LH_FOOT", "base"),
    ("baxter", "left_gripper", "torso"), ("tiago", "arm_tool_link", "torso_lift_link"),
    ("pr2", "r_gripper_tool_frame", "torso_lift_link"),
    ("anymal_kinova", "j2s6s200_end_effector", "base"), ("b1_z1", "gripperMover", "base"),
    ("talos", "gripper_left_base_link", "torso_2_link"), ("allegro_right_hand", "link_3.0_tip", None),
]
IDS = [f"{name}:{base or 'root'}->{tip or 'ee'}" for name, tip, base in CHAINS]

PLANAR_2R = """<robot name="planar_2r">
  <link name="base"/><link name="link1"/><link name="link2"/><link name="tip"/>
  <joint name="theta1" type="continuous"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/></joint>
  <joint name="theta2" type="continuous"><parent link="link1"/><child link="link2"/>
    <origin xyz="0.7 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="tool" type="fixed"><parent link="link2"/><child link="tip"/><origin xyz="0.4 0 0"/></joint>
</robot>"""


@cache
def robot(name):
    return kin.load(name)


def chain_poses(r, table, Q, tip, base):
    """Robot poses of tip in base (world if None) for full configurations Q, and the chain's columns of Q."""
    idx = [r.joint_names.index(n) for n in table.joint_names]
    poses = r.fk_batch(Q, tip)
    if base is not None:
        poses = np.linalg.inv(r.fk_batch(Q, base)) @ poses
    return poses, Q[:, idx]


def joint_axes(r, table, q, tip, base):
    """Per chain joint: unit direction, and for a revolute joint the linear Jacobian column, in base axes;
    with the tip position in the base frame. From Pinocchio's Jacobian, not from the extraction."""
    idx = [r.joint_names.index(n) for n in table.joint_names]
    J = r.jacobian(q, tip, reference="world")[:, idx]
    R_wb = np.eye(3) if base is None else r.fk(q, base)[:3, :3]
    H_bt = chain_poses(r, table, q[None], tip, base)[0][0]
    out = []
    for k, link in enumerate(table.links):
        v, w = R_wb.T @ J[:3, k], R_wb.T @ J[3:, k]
        out.append((w, v) if link.joint == "revolute" else (v / np.linalg.norm(v), None))
    return out, H_bt[:3, 3]


def line_distance(p, u, r, w):
    """Distance between the lines p + s u and r + t w (u, w unit)."""
    c = np.cross(u, w)
    if np.linalg.norm(c) < 1e-12:
        d = r - p
        return np.linalg.norm(d - (d @ u) * u)
    return abs((r - p) @ c) / np.linalg.norm(c)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("name, tip, base", CHAINS, ids=IDS)
def test_fk_matches_pinocchio(name, tip, base, convention):
    r = robot(name)
    table = dh_from_robot(r, tip=tip, base=base, convention=convention)
    Q = np.random.default_rng(7).uniform(-np.pi, np.pi, (200, r.dof))  # every joint moves, not only the chain's
    expected, q_chain = chain_poses(r, table, Q, tip, base)
    assert table.convention == convention
    np.testing.assert_allclose(table.fk(q_chain), expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name, tip, base", CHAINS, ids=IDS)
def test_names_and_limits_are_copied(name, tip, base):
    r = robot(name)
    table = dh_from_robot(r, tip=tip, base=base)
    idx = [r.joint_names.index(n) for n in table.joint_names]
    assert len(set(idx)) == len(idx) == table.dof == len(table.links)
    np.testing.assert_array_equal(table.lower, r.lower[idx])
    np.testing.assert_array_equal(table.upper, r.upper[idx])
    kinds = {j.name: j.kind for j in r.coordinates.joints}
    assert [link.joint for link in table.links] == [
        "prismatic" if kinds[n] == "prismatic" else "revolute" for n in table.joint_names
    ]


@pytest.mark.parametrize("name, tip, base", CHAINS, ids=IDS)
def test_standard_frames_follow_the_chapter_procedure(name, tip, base):
    """At q = 0: ẑ_{i−1} is joint i's axis line (from Pinocchio's Jacobian), x̂_i ⟂ ẑ_{i−1} and meets it,
    a_i >= 0, d_i = 0 for parallel axes, a_i = 0 and 0 < α_i < π for intersecting axes."""
    r = robot(name)
    table = dh_from_robot(r, tip=tip, base=base)
    q = np.zeros(r.dof)
    axes, p_tip = joint_axes(r, table, q, tip, base)
    frames = table.frames(np.zeros(table.dof))
    n = len(table.links)
    for k, ((w, v), link) in enumerate(zip(axes, table.links, strict=True)):
        z, o = frames[k][:3, 2], frames[k][:3, 3]
        np.testing.assert_allclose(z, w, atol=1e-9)  # ẑ_{k} along joint k+1, its positive direction
        if v is not None:  # revolute: the joint's velocity column is ẑ × (p_tip − o) iff o is on the axis
            np.testing.assert_allclose(np.cross(z, p_tip - o), v, atol=1e-9)
        x_next, o_next = frames[k + 1][:3, 0], frames[k + 1][:3, 3]
        assert abs(x_next @ z) < 1e-9
        assert line_distance(o_next, x_next, o, z) < 1e-9
        assert link.a >= -1e-9
        if k + 1 < n:
            w_next = axes[k + 1][0]
            if np.linalg.norm(np.cross(w, w_next)) < 1e-9:
                assert abs(link.d + (link.offset if link.joint == "prismatic" else 0.0)) < 1e-9
            elif axes[k][1] is not None and axes[k + 1][1] is not None and line_distance(
                o, w, frames[k + 1][:3, 3], w_next
            ) < 1e-9:
                assert abs(link.a) < 1e-9 and 0 < link.alpha < np.pi


@pytest.mark.parametrize("name, tip, base", CHAINS[::3], ids=IDS[::3])
def test_modified_frames_follow_craig(name, tip, base):
    """Craig's frame {i} has ẑ_i on joint i's axis; x̂_{i−1} ⟂ ẑ_i and meets it."""
    r = robot(name)
    table = dh_from_robot(r, tip=tip, base=base, convention="modified")
    axes, p_tip = joint_axes(r, table, np.zeros(r.dof), tip, base)
    frames = table.frames(np.zeros(table.dof))
    for k, (w, v) in enumerate(axes):
        z, o = frames[k + 1][:3, 2], frames[k + 1][:3, 3]
        np.testing.assert_allclose(z, w, atol=1e-9)
        if v is not None:
            np.testing.assert_allclose(np.cross(z, p_tip - o), v, atol=1e-9)
        x_prev, o_prev = frames[k][:3, 0], frames[k][:3, 3]
        assert abs(x_prev @ z) < 1e-9 and line_distance(o_prev, x_prev, o, z) < 1e-9


def test_ur5_matches_the_published_table():
    # Universal Robots' published UR5 DH table (standard convention):
    #   a = (0, −0.425, −0.39225, 0, 0, 0), d = (0.089159, 0, 0, 0.10915, 0.09465, 0.0823),
    #   α = (π/2, 0, 0, π/2, −π/2, 0).
    # The extraction keeps a_i >= 0 (x̂_2, x̂_3 point away from the previous axis, where UR points
    # them back) and, for the intersecting axes 4-5, x̂_5 = ẑ_4 × ẑ_5 gives α_5 = +π/2 where UR picked
    # the opposite x̂_5; the axis lines, hence the magnitudes, are the same. d_6 = 0.0823 because
    # frame {6} is put at the tip tool0, 0.0823 m out along the last axis; UR's frame {0} is
    # base_link turned by π about ẑ, which shows up as θ offsets of π, not in |a|, |d|, |α|.
    table = dh_from_robot(robot("ur5"))
    assert robot("ur5").ee_frame == "tool0"
    np.testing.assert_allclose([abs(l.a) for l in table.links], [0, 0.425, 0.39225, 0, 0, 0], atol=1e-9)
    np.testing.assert_allclose([abs(l.d) for l in table.links], [0.089159, 0, 0, 0.10915, 0.09465, 0.0823], atol=1e-9)
    np.testing.assert_allclose([abs(l.alpha) for l in table.links], np.pi / 2 * np.array([1, 0, 0, 1, 1, 0]), atol=1e-9)


def test_panda_matches_the_published_modified_table():
    # Franka Emika's published Panda table (Craig's modified convention), joints 1-7 then the flange:
    #   a = (0, 0, 0, 0.0825, −0.0825, 0, 0.088 | 0), d = (0.333, 0, 0.316, 0, 0.384, 0, 0 | 0.107),
    #   α = (0, −π/2, π/2, π/2, −π/2, π/2, π/2 | 0).
    # With the tip at the flange (panda_link8) the extraction puts frame {7} on the last axis at the
    # flange, so the flange's d = 0.107 becomes d_7; signs differ as for the UR5 (a >= 0, x̂ = ẑ × ẑ').
    table = dh_from_robot(robot("panda"), tip="panda_link8", convention="modified")
    np.testing.assert_allclose([abs(l.a) for l in table.links], [0, 0, 0, 0.0825, 0.0825, 0, 0.088], atol=1e-9)
    np.testing.assert_allclose([abs(l.d) for l in table.links], [0.333, 0, 0.316, 0, 0.384, 0, 0.107], atol=1e-9)
    np.testing.assert_allclose(
        [abs(l.alpha) for l in table.links], np.pi / 2 * np.array([0, 1, 1, 1, 1, 1, 1]), atol=1e-9
    )
    np.testing.assert_allclose(table.tool[:3, 3], 0, atol=1e-12)  # the flange is frame {7}'s origin


def test_planar_2r_gives_the_chapter_table():
    table = dh_from_robot(kin.Robot.from_urdf(PLANAR_2R), tip="tip")
    np.testing.assert_allclose([l.a for l in table.links], [0.7, 0.4], atol=1e-12)
    np.testing.assert_allclose([[l.alpha, l.d, l.theta, l.offset] for l in table.links], 0, atol=1e-12)
    np.testing.assert_allclose(table.base, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(table.tool, np.eye(4), atol=1e-12)
    rng = np.random.default_rng(3)
    for t1, t2 in rng.uniform(-np.pi, np.pi, (20, 2)):
        x, y, phi = planar_2r_fk(0.7, 0.4, t1, t2)  # Eq. 3.198 and φ = θ1 + θ2
        expected = kin.make_transform(kin.rot_z(phi), [x, y, 0.0])
        np.testing.assert_allclose(table.fk([t1, t2]), expected, atol=1e-12)


def test_coincident_and_parallel_axes():
    # Joints 1 and 2 turn about the same vertical line, joint 3 about a parallel one 0.3 m away;
    # the tip sits 0.25 m beyond joint 3. Coincident: a = d = 0; parallel: the normal through the
    # previous origin (d = 0); the last frame reaches the tip: a_3 = 0.25, d_3 = 0.2.
    urdf = """<robot name="coaxial">
      <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tip"/>
      <joint name="j1" type="continuous"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/></joint>
      <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
        <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/></joint>
      <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
        <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/></joint>
      <joint name="t" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0.25 0 0"/></joint>
    </robot>"""
    r = kin.Robot.from_urdf(urdf)
    table = dh_from_robot(r, tip="tip")
    np.testing.assert_allclose([l.a for l in table.links], [0, 0.3, 0.25], atol=1e-12)
    np.testing.assert_allclose([l.d for l in table.links], [0, 0, 0.2], atol=1e-12)
    np.testing.assert_allclose([[l.alpha, l.offset] for l in table.links], 0, atol=1e-12)
    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (50, 3))
    np.testing.assert_allclose(table.fk(Q), r.fk_batch(Q, "tip"), atol=1e-12)


def tilted_arm(eps):
    return kin.Robot.from_urdf(f"""<robot name="tilted">
      <link name="l0"/><link name="l1"/><link name="l2"/><link name="tip"/>
      <joint name="j1" type="continuous"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/></joint>
      <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/>
        <axis xyz="{float(np.sin(eps))!r} 0 {float(np.cos(eps))!r}"/></joint>
      <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.3 0 0"/></joint>
    </robot>""")


def test_parallel_tol_chooses_the_case():
    # Two coplanar axes 1e-6 rad from parallel: by default they intersect 0.5 m / eps below the base
    # (exact, d_1 ≈ −5e5 m); with parallel_tol above 1e-6 they count as parallel (d_1 = 0, a_1 = 0.5),
    # at an FK error of order eps × reach.
    eps, reach = 1e-6, 0.8
    r = tilted_arm(eps)
    Q = np.random.default_rng(1).uniform(-np.pi, np.pi, (50, 2))
    exact = dh_from_robot(r, tip="tip")
    assert abs(exact.links[0].d + 0.5 / np.tan(eps)) < 1e-6 and abs(exact.links[0].alpha - eps) < 1e-12
    np.testing.assert_allclose(exact.fk(Q), r.fk_batch(Q, "tip"), atol=1e-9)
    parallel = dh_from_robot(r, tip="tip", parallel_tol=1e-5)
    assert abs(parallel.links[0].d) < 1e-15 and abs(parallel.links[0].a - 0.5) < 1e-9
    error = np.abs(parallel.fk(Q) - r.fk_batch(Q, "tip")).max()
    assert 0 < error < 10 * eps * reach


def test_intersect_tol_chooses_the_case():
    # Joint 2's axis passes 1e-7 m from joint 1's: skew by default (a_1 = 1e-7 along the normal),
    # intersecting with intersect_tol = 1e-6 (x̂_1 = ẑ_0 × ẑ_1, so α_1 = +π/2). Both are exact.
    urdf = """<robot name="offset">
      <link name="l0"/><link name="l1"/><link name="l2"/><link name="tip"/>
      <joint name="j1" type="continuous"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/></joint>
      <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
        <origin xyz="0 -1e-7 0.3"/><axis xyz="1 0 0"/></joint>
      <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0 0.2 0"/></joint>
    </robot>"""
    r = kin.Robot.from_urdf(urdf)
    Q = np.random.default_rng(2).uniform(-np.pi, np.pi, (50, 2))
    for tol, a1, alpha1 in ((1e-9, 1e-7, -np.pi / 2), (1e-6, 1e-7, np.pi / 2)):
        table = dh_from_robot(r, tip="tip", intersect_tol=tol)
        link = table.links[0]
        assert abs(abs(link.a) - a1) < 1e-12 and abs(link.alpha - alpha1) < 1e-12
        np.testing.assert_allclose(table.fk(Q), r.fk_batch(Q, "tip"), atol=1e-12)


def test_prismatic_joints():
    # A Stanford-like R-R-P arm: the prismatic joint's d carries q, with its zero-configuration value as offset.
    urdf = """<robot name="rrp">
      <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tip"/>
      <joint name="waist" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.4"/>
        <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
      <joint name="shoulder" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0.15 0"/>
        <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="boom" type="prismatic"><parent link="l2"/><child link="l3"/>
        <origin xyz="0.1 0 0.05" rpy="0.2 0.1 0"/>
        <axis xyz="1 0 0"/><limit lower="0" upper="0.6" effort="1" velocity="1"/></joint>
      <joint name="t" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0.05 0.02 0"/></joint>
    </robot>"""
    r = kin.Robot.from_urdf(urdf)
    table = dh_from_robot(r, tip="tip")
    assert [l.joint for l in table.links] == ["revolute", "revolute", "prismatic"]
    assert table.links[2].d == 0 and (table.lower[2], table.upper[2]) == (0.0, 0.6)
    Q = np.random.default_rng(4).uniform(-1, 1, (100, 3))
    np.testing.assert_allclose(table.fk(Q), r.fk_batch(Q, "tip"), atol=1e-12)


PLANAR_BASE = """<robot name="mobile">
  <link name="world"/><link name="cart"/><link name="arm"/><link name="tip"/>
  <joint name="drive" type="planar"><parent link="world"/><child link="cart"/><axis xyz="0 0 1"/></joint>
  <joint name="shoulder" type="continuous"><parent link="cart"/><child link="arm"/>
    <origin xyz="0.1 0 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="t" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="0 0 0.5"/></joint>
</robot>"""


def test_planar_joint_in_the_chain_is_rejected():
    r = kin.Robot.from_urdf(PLANAR_BASE)
    with pytest.raises(kin.KinematicsError, match="'drive'"):
        dh_from_robot(r, tip="tip")
    table = dh_from_robot(r, tip="tip", base="cart")  # the arm above the planar base is a DH chain
    assert table.joint_names == ("shoulder",)


def test_bad_arguments():
    r = robot("solo12")
    with pytest.raises(kin.KinematicsError, match="base must be a frame on the path"):
        dh_from_robot(r, tip="FL_FOOT", base="FR_FOOT")
    with pytest.raises(kin.KinematicsError, match="no movable joint"):
        dh_from_robot(r, tip="base_link", base="base_link")
    with pytest.raises(kin.KinematicsError, match="tip must be one of"):
        dh_from_robot(r, tip="nowhere")
    with pytest.raises(kin.KinematicsError, match="convention"):
        dh_from_robot(r, convention="craig")
    with pytest.raises(kin.KinematicsError, match="parallel_tol"):
        dh_from_robot(r, parallel_tol=0.0)
    assert kin.dh_from_robot is dh_from_robot


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0.05, 0.5), st.booleans(), st.floats(0.3, 2.8), st.floats(-0.5, 0.5),
                       st.floats(-3.1, 3.1)), min_size=4, max_size=4),
    st.sampled_from(["standard", "modified"]),
)
def test_a_dh_robot_gives_back_its_table(rows, convention):
    """Rows 2 … n−1 of a standard table are fixed by the axis lines up to the sign s_i of x̂_i:
    a = |a|, α = s_i α, d unchanged, θ shifted by π where s_{i−1} ≠ s_i. The FK agrees in both conventions."""
    links = [DHLink(a if positive else -a, (alpha if positive else -alpha), d, theta)
             for a, positive, alpha, d, theta in rows]
    original = DHTable(links, base=kin.make_transform(kin.rot_x(0.4), [0.1, -0.2, 0.3]))
    r = kin.Robot.from_dh(original)
    table = dh_from_robot(r, convention=convention)
    Q = np.random.default_rng(5).uniform(-np.pi, np.pi, (20, 4))
    np.testing.assert_allclose(table.fk(Q), original.fk(Q), atol=1e-9)
    if convention == "modified":
        return
    signs = [np.sign(l.a) for l in original.links]
    wrap = lambda angle: (angle + np.pi) % (2 * np.pi) - np.pi  # noqa: E731
    for i in range(1, 3):
        old, new = original.links[i], table.links[i]
        assert abs(new.a - abs(old.a)) < 1e-9
        assert abs(wrap(new.alpha - signs[i] * old.alpha)) < 1e-9
        assert abs(new.d - old.d) < 1e-9
        shift = 0.0 if signs[i - 1] == signs[i] else np.pi
        assert abs(wrap(new.offset - old.theta - shift)) < 1e-9
    first, old = table.links[0], original.links[0]  # row 1's a, α depend only on axes 1 and 2
    assert abs(first.a - abs(old.a)) < 1e-9 and abs(wrap(first.alpha - signs[0] * old.alpha)) < 1e-9
