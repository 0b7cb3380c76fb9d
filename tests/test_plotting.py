"""kinematics.plotting: every function draws what it claims — read back from matplotlib (``drawn``) and compared
with hand derivations, scipy, Pinocchio or the chapter's figures."""

import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import kinematics as kin
from kinematics import plotting
from kinematics.plotting import drawn

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def axes3d():
    return plt.figure().add_subplot(projection="3d")


def test_importing_plotting_loads_no_matplotlib():
    code = ("import sys, kinematics.plotting\n"
            "print(sorted(m for m in sys.modules if m.startswith(('matplotlib', 'ipywidgets'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_plot_transform_draws_the_columns_of_the_rotation_from_the_origin():
    rng = np.random.default_rng(0)
    R = Rotation.random(random_state=1).as_matrix()
    p = rng.uniform(-1, 1, 3)
    ax = plotting.plot_transform(axes3d(), kin.make_transform(R, p), s=0.3, name="{B}", gid="B")
    for k, axis in enumerate("xyz"):
        segment = drawn(ax, f"B:{axis}")
        np.testing.assert_allclose(segment[0], p, atol=1e-12)
        np.testing.assert_allclose(segment[1] - segment[0], 0.3 * R[:, k], atol=1e-12)
    assert "B:name" in plotting.gids(ax)
    # a rotation alone sits at the origin; a non-rotation is refused, as is a 2D axes
    ax = plotting.plot_transform(ax, R, gid="R")
    np.testing.assert_allclose(drawn(ax, "R:z")[1], R[:, 2], atol=1e-12)
    with pytest.raises(kin.KinematicsError, match="H"):
        plotting.plot_transform(ax, np.diag([1.0, 2.0, 1.0]))
    with pytest.raises(kin.KinematicsError, match="3D"):
        plotting.plot_transform(plt.figure().add_subplot(), np.eye(4))
    with pytest.raises(kin.KinematicsError, match="gid"):
        drawn(ax, "nothing")


def test_plot_frame_2d_draws_the_heading_and_its_normal():
    x, y, theta = 0.4, -0.2, 2.1
    ax = plotting.plot_frame_2d(None, (x, y, theta), s=0.5, name="{B}")
    np.testing.assert_allclose(drawn(ax, "frame:x"), [[x, y], [x + 0.5 * np.cos(theta), y + 0.5 * np.sin(theta)]])
    np.testing.assert_allclose(drawn(ax, "frame:y"), [[x, y], [x - 0.5 * np.sin(theta), y + 0.5 * np.cos(theta)]])
    H = np.array([[np.cos(theta), -np.sin(theta), x], [np.sin(theta), np.cos(theta), y], [0, 0, 1]])
    ax2 = plotting.plot_frame_2d(None, H, s=0.5)
    np.testing.assert_allclose(drawn(ax2, "frame:x"), drawn(ax, "frame:x"), atol=1e-12)
    with pytest.raises(kin.KinematicsError, match="pose"):
        plotting.plot_frame_2d(None, [1.0, 2.0])


def test_set_axes_equal_gives_a_cube_of_limits():
    ax = axes3d()
    ax.plot([0, 2.0], [0, 0.1], [0, 0.5])
    plotting.set_axes_equal(ax, margin=0.0)
    spans = [np.ptp(ax.get_xlim3d()), np.ptp(ax.get_ylim3d()), np.ptp(ax.get_zlim3d())]
    np.testing.assert_allclose(spans, spans[0])
    assert spans[0] >= 2.0 - 1e-12
    np.testing.assert_allclose(ax.get_box_aspect() / ax.get_box_aspect()[0], 1.0)


def test_the_skeleton_of_a_planar_2r_arm_is_base_elbow_hand():
    arm = kin.load(ROBOTS / "planar_2r.toml")  # l1 = l2 = 0.5 m
    q = np.array([0.7, -1.2])
    P = plotting.skeleton_points(arm, q)
    elbow = 0.5 * np.array([np.cos(q[0]), np.sin(q[0]), 0.0])
    hand = elbow + 0.5 * np.array([np.cos(q.sum()), np.sin(q.sum()), 0.0])
    np.testing.assert_allclose(P[0], 0.0, atol=1e-12)
    assert any(np.allclose(p, elbow, atol=1e-12) for p in P)
    np.testing.assert_allclose(P[-1], hand, atol=1e-12)
    ax = plotting.plot_robot(plt.figure().add_subplot(), arm, q)  # a 2D axes: the top view
    np.testing.assert_allclose(drawn(ax, "robot")[-1], hand[:2], atol=1e-12)


def test_the_skeleton_of_the_ur5_ends_at_the_hand_and_passes_every_joint():
    ur5 = kin.load("ur5")
    q = ur5.random_q(3)
    ax = plotting.plot_robot(None, ur5, q, triads=True)
    chain = drawn(ax, "robot")
    np.testing.assert_allclose(chain[-1], ur5.fk(q)[:3, 3], atol=1e-12)
    for joint in ("shoulder_lift_joint", "elbow_joint", "wrist_1_joint"):
        assert np.min(np.linalg.norm(chain - ur5.fk(q, joint)[:3, 3], axis=1)) < 1e-12
    ee = ur5.fk(q)
    np.testing.assert_allclose(drawn(ax, "robot:ee:z")[1] - drawn(ax, "robot:ee:z")[0],
                               ee[:3, 2] * np.linalg.norm(drawn(ax, "robot:ee:z")[1] - drawn(ax, "robot:ee:z")[0]),
                               atol=1e-12)


def eq_3_162(a, alpha, d, theta):
    """The standard DH matrix of Eq. 3.162, written out entry by entry."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


def test_dh_steps_end_in_eq_3_162_and_the_drawing_shows_the_four_parameters():
    a, alpha, d, theta = 0.45, -0.9, 0.35, 2.2
    frames = plotting.dh_steps(a, alpha, d, theta)
    np.testing.assert_allclose(frames[-1], eq_3_162(a, alpha, d, theta), atol=1e-12)
    ax = plotting.plot_dh_construction(None, a=a, alpha=alpha, d=d, theta=theta, s=0.2)
    z_prev = np.diff(drawn(ax, "dh:z_prev"), axis=0)[0]
    z_next = np.diff(drawn(ax, "dh:z_next"), axis=0)[0]
    normal = np.diff(drawn(ax, "dh:a"), axis=0)[0]
    # a is the common normal: perpendicular to both joint axes, of length a
    assert abs(normal @ z_prev) < 1e-12 and abs(normal @ z_next) < 1e-12
    assert np.linalg.norm(normal) == pytest.approx(a)
    # d runs along z_{i−1}; θ turns x_{i−1} = (1, 0, 0) about it; α turns z_{i−1} into z_i about x_i
    d_segment = np.diff(drawn(ax, "dh:d"), axis=0)[0]
    np.testing.assert_allclose(d_segment, [0, 0, d], atol=1e-12)
    arc = drawn(ax, "dh:theta")
    start, end = arc[0] - arc[0, 2] * np.array([0, 0, 1]), arc[-1] - arc[-1, 2] * np.array([0, 0, 1])
    assert np.arctan2(np.cross(start, end)[2], start @ end) == pytest.approx(theta)
    arc = drawn(ax, "dh:alpha") - frames[-1][:3, 3]
    x_i = frames[-1][:3, 0]
    assert np.arctan2(np.cross(arc[0], arc[-1]) @ x_i, arc[0] @ arc[-1]) == pytest.approx(alpha)
    np.testing.assert_allclose(np.diff(drawn(ax, "dh:frame4:z"), axis=0)[0] / 0.2, frames[-1][:3, 2], atol=1e-12)
    # the steps can be drawn one at a time
    partial = plotting.plot_dh_construction(None, a=a, alpha=alpha, d=d, theta=theta, upto=2)
    assert "dh:d" in plotting.gids(partial) and "dh:a" not in plotting.gids(partial)
    with pytest.raises(kin.KinematicsError, match="upto"):
        plotting.plot_dh_construction(None, upto=5)
    # step 1 only turns: {i−1} and the frame of step 1 share their origin, and their names do not sit on each other
    turned = plotting.plot_dh_construction(None, a=a, alpha=alpha, d=d, theta=theta, s=0.2, upto=1)
    assert np.linalg.norm(drawn(turned, "dh:frame1:name") - drawn(turned, "dh:frame0:name")) > 0.2


def test_plot_dh_frames_draws_the_frames_that_pinocchio_computes():
    table = kin.DHTable(
        [kin.DHLink(0.3, np.pi / 2, 0.2, 0.0), kin.DHLink(0.4, 0.0, 0.0, 0.3), kin.DHLink(0.0, -np.pi / 2, 0.1, 0.0)])
    q = np.array([0.4, -0.7, 1.1])
    ax = plotting.plot_dh_frames(None, table, q, s=0.1)
    robot = kin.Robot.from_dh(table)
    H = robot.fk(q, table.ee_frame)
    segment = drawn(ax, "dh:frame3:x")
    np.testing.assert_allclose(segment[0], H[:3, 3], atol=1e-12)
    np.testing.assert_allclose((segment[1] - segment[0]) / 0.1, H[:3, 0], atol=1e-12)


def test_ellipse_axes_are_the_singular_values_and_the_outline_is_the_ellipse_equation():
    rng = np.random.default_rng(2)
    J = rng.normal(size=(2, 3))
    radii, U = plotting.ellipse_axes(J)
    # second method: eigen-decomposition of J Jᵀ
    eigenvalues, vectors = np.linalg.eigh(J @ J.T)
    np.testing.assert_allclose(radii, np.sqrt(eigenvalues[::-1]), rtol=1e-12)
    assert np.prod(radii) == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)))
    for k in range(2):
        assert abs(abs(U[:, k] @ vectors[:, 1 - k]) - 1.0) < 1e-12
    centre = np.array([0.3, -0.1])
    ax = plotting.plot_ellipse(None, J, centre, scale=0.5)
    outline = drawn(ax, "ellipse") - centre
    # every point obeys pᵀ (J Jᵀ)⁻¹ p = scale²
    np.testing.assert_allclose(np.einsum("ni,ij,nj->n", outline, np.linalg.inv(J @ J.T), outline), 0.25, rtol=1e-9)
    for k in range(2):
        assert np.linalg.norm(np.diff(drawn(ax, f"ellipse:axis{k}"), axis=0)) == pytest.approx(0.5 * radii[k])
    # a singular Jacobian has a zero axis
    radii, _ = plotting.ellipse_axes([[1.0, 2.0], [2.0, 4.0]])
    assert radii[1] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(kin.KinematicsError, match="rows"):
        plotting.ellipse_axes(np.ones((6, 2)))


def test_plot_ellipsoid_axes():
    J = np.diag([0.5, 0.2, 0.1]) @ Rotation.random(random_state=3).as_matrix()
    ax = plotting.plot_ellipsoid(None, J, scale=2.0)
    lengths = sorted(np.linalg.norm(np.diff(drawn(ax, f"ellipsoid:axis{k}"), axis=0)) for k in range(3))
    np.testing.assert_allclose(lengths, [0.2, 0.4, 1.0], rtol=1e-12)


def test_plot_workspace_scatters_the_points_with_a_labelled_colour_bar():
    rng = np.random.default_rng(4)
    P = rng.uniform(-1, 1, (50, 3))
    values = rng.uniform(0, 1, 50)
    ax = plotting.plot_workspace(None, P, values, label="manipulability")
    np.testing.assert_allclose(drawn(ax, "workspace"), P)
    assert any(cb_ax.get_ylabel() == "manipulability" for cb_ax in ax.figure.axes[1:])

    class Map:  # the fields of a ReachabilityMap
        centers = P[:, :2]
        reachability = values

    ax = plotting.plot_workspace(None, Map())
    np.testing.assert_allclose(drawn(ax, "workspace"), P[:, :2])
    assert any("reachability" in cb_ax.get_ylabel() for cb_ax in ax.figure.axes[1:])


def test_the_2r_workspace_is_an_annulus_and_a_disk_for_equal_links():
    ax = plotting.plot_annulus(None, 0.2, 1.0)
    np.testing.assert_allclose(np.linalg.norm(drawn(ax, "annulus:outer"), axis=1), 1.0)
    np.testing.assert_allclose(np.linalg.norm(drawn(ax, "annulus:inner"), axis=1), 0.2)
    disk = plotting.plot_annulus(None, 0.0, 1.0)
    assert "annulus:inner" not in plotting.gids(disk)
    region = drawn(disk, "annulus")
    assert np.linalg.norm(region, axis=1).min() < 1e-9  # the filled region reaches the centre: a disk
    with pytest.raises(kin.KinematicsError, match="r_inner"):
        plotting.plot_annulus(None, 1.0, 0.5)


def test_pose_path_and_wheel_geometry():
    ax = plotting.plot_pose_2d(None, (1.0, 2.0, np.pi / 2), size=0.3)
    np.testing.assert_allclose(drawn(ax, "pose")[0], [1.0, 2.3], atol=1e-12)  # the tip, along the heading
    path = kin.mobile.simulate(kin.mobile.Unicycle(), [0, 0, 0], [[1.0, 0.5]] * 30, 0.1)
    ax = plotting.plot_path(None, path)
    np.testing.assert_allclose(drawn(ax, "path"), path[:, :2])
    ax = plotting.plot_wheel(None, (1.0, 1.0), (1.0, 1.0), extent=2.0)
    axle = drawn(ax, "wheel:axle")
    np.testing.assert_allclose(axle, [[1 - np.sqrt(2), 1 - np.sqrt(2)], [1 + np.sqrt(2), 1 + np.sqrt(2)]])


def line_distance(point, line):
    """Distance of a point from the line through the two points of ``line``."""
    a, b = line
    u = (b - a) / np.linalg.norm(b - a)
    r = point - a
    return abs(r[0] * u[1] - r[1] * u[0])


FIG_3_7 = np.array([(-1.0, -1.0), (1.0, -1.0), (0.0, 1.0)])


def test_the_tricycles_of_fig_3_7():
    # Fig. 3.7a: "all three lines ... meet at the origin"
    ax = plotting.plot_icr(None, FIG_3_7, [(-1, -1), (-1, 1), (0, -1)])
    centre = drawn(ax, "icr:center")[0]
    np.testing.assert_allclose(centre, [0.0, 0.0], atol=1e-12)
    for i in (1, 2, 3):
        assert line_distance(centre, drawn(ax, f"icr:wheel{i}:axle")) < 1e-12
    # Fig. 3.7b: no single point; the three pairwise intersections are drawn instead
    ax = plotting.plot_icr(None, FIG_3_7, [(-1, -1), (-1, 1), (-1, 0)])
    assert "icr:center" not in plotting.gids(ax)
    pairs = drawn(ax, "icr:pairs")
    assert len(pairs) == 3 and np.ptp(pairs, axis=0).max() > 0.1
    for pair in pairs:  # each lies on two axle lines
        assert sorted(line_distance(pair, drawn(ax, f"icr:wheel{i}:axle")) < 1e-9 for i in (1, 2, 3)) == [0, 1, 1]


@pytest.mark.parametrize(
    "positions, y_axes, kind",
    [
        (FIG_3_7, [(-1, -1), (-1, 1), (0, -1)], "centre"),  # Fig. 3.7a
        (FIG_3_7, [(-1, -1), (-1, 1), (-1, 0)], "immobilised"),  # Fig. 3.7b
        ([(-1, -0.5), (1, -0.5), (1, 0.5), (-1, 0.5)], [(0, 1)] * 4, "translation"),  # the cart, Fig. 3.6c
        ([(0, 0.2), (0, -0.2)], [(0, 1), (0, -1)], "axle"),  # differential drive, Fig. 3.6d
        ([(0, 0), (1.2, 0)], [(0, 1), (-np.sin(0.4), np.cos(0.4))], "centre"),  # bicycle, Fig. 3.6b
    ],
)
def test_wheel_layouts_of_figs_3_6_and_3_7(positions, y_axes, kind):
    assert plotting.wheel_layout(positions, y_axes).kind == kind


def test_an_arc_lies_on_its_circle():
    q, v, omega = np.array([0.5, 0.2, 0.8]), 1.2, -0.6
    ax = plotting.plot_arc(None, q, v, omega, duration=4.0)
    centre = drawn(ax, "arc:center")[0]
    r = v / omega  # Eq. 3.18, on the body y axis
    np.testing.assert_allclose(centre, q[:2] + r * np.array([-np.sin(q[2]), np.cos(q[2])]), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(drawn(ax, "arc") - centre, axis=1), abs(r), atol=1e-12)
    ax = plotting.plot_arc(None, q, v, 0.0, duration=2.0)
    assert "arc:center" not in plotting.gids(ax)
    np.testing.assert_allclose(drawn(ax, "arc")[-1], q[:2] + 2.4 * np.array([np.cos(0.8), np.sin(0.8)]), atol=1e-12)


def test_fig_3_8a_differential_drive_radii_follow_eqs_3_36_and_3_37():
    b, v_l, v_r = 0.5, 0.4, 1.0
    ax = plotting.plot_differential_drive(None, b, v_l, v_r, duration=3.0)
    r = b / 2 * (v_r + v_l) / (v_r - v_l)  # Eqs. 3.35 and 3.40 by hand: r = v/ω
    centre = drawn(ax, "diffdrive:center")[0]
    np.testing.assert_allclose(centre, [0.0, r], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(drawn(ax, "diffdrive:path") - centre, axis=1), r, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(drawn(ax, "diffdrive:left-path") - centre, axis=1), r - b / 2, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(drawn(ax, "diffdrive:right-path") - centre, axis=1), r + b / 2,
                               atol=1e-12)


def test_fig_3_8b_bicycle_triangle_follows_eqs_3_44_to_3_46():
    b, v, alpha = 1.5, 2.0, -0.5
    ax = plotting.plot_bicycle(None, b, v, alpha, duration=2.0)
    rear, front, centre, closing = drawn(ax, "bicycle:triangle")
    np.testing.assert_allclose(closing, rear)
    np.testing.assert_allclose([rear, front], [[0, 0], [b, 0]], atol=1e-12)
    h, r = np.linalg.norm(centre - front), np.linalg.norm(centre - rear)
    assert b == pytest.approx(h * abs(np.sin(alpha))) and r == pytest.approx(h * np.cos(alpha))  # Eqs. 3.44–3.45
    np.testing.assert_allclose(centre, [0.0, b / np.tan(alpha)], atol=1e-12)
    # the rear wheel drives on the circle about that centre, the front axle line passes through it
    np.testing.assert_allclose(np.linalg.norm(drawn(ax, "bicycle:path") - centre, axis=1), r, atol=1e-12)
    assert line_distance(centre, drawn(ax, "bicycle:front:axle")) < 1e-12
    with pytest.raises(kin.KinematicsError, match="steering angle"):
        plotting.plot_bicycle(None, b, v, 2.0)


def arc_angle(arc, centre):
    a, b = arc[0] - centre, arc[-1] - centre
    return np.arctan2(a[0] * b[1] - a[1] * b[0], a @ b)


def test_figs_3_25_and_3_26_the_geometric_2r_solution():
    l1, l2, x, y = 0.6, 0.4, 0.5, 0.55
    ax = plotting.plot_2r_ik_geometry(None, l1, l2, x, y)
    r = np.hypot(x, y)
    for k in (0, 1):
        base, elbow, hand = drawn(ax, f"ik:solution{k}")
        np.testing.assert_allclose([base, hand], [[0, 0], [x, y]], atol=1e-12)
        assert np.linalg.norm(elbow) == pytest.approx(l1) and np.linalg.norm(hand - elbow) == pytest.approx(l2)
    beta_arc, psi_arc = drawn(ax, "ik:beta"), drawn(ax, "ik:psi")
    assert arc_angle(beta_arc, np.zeros(2)) == pytest.approx(np.arctan2(y, x))  # Eq. 3.187 from the x axis
    # Eq. 3.188 by hand: the law of cosines in the triangle base – elbow – hand
    assert np.cos(arc_angle(psi_arc, np.zeros(2))) == pytest.approx((r**2 + l1**2 - l2**2) / (2 * l1 * r))
    elbow = drawn(ax, "ik:solution0")[1]
    inner = abs(arc_angle(drawn(ax, "ik:elbow"), elbow))
    assert r**2 == pytest.approx(l1**2 + l2**2 - 2 * l1 * l2 * np.cos(inner))  # Eq. 3.185 with 180° + θ2
    with pytest.raises(kin.UnreachableError):
        plotting.plot_2r_ik_geometry(None, l1, l2, 1.5, 0.0)


def sweep(arc, centre):
    """The signed angle an arc turns through, summed along its points (not wrapped into (−π, π])."""
    a, b = arc[:-1] - centre, arc[1:] - centre
    return float(np.sum(np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], np.einsum("ij,ij->i", a, b))))


@pytest.mark.parametrize("x, y", [(0.5, 0.55), (-0.6, 0.05), (-0.6, -0.05), (-0.3, -0.4)])
def test_the_psi_arc_turns_the_short_way_from_the_reach_line_to_the_upper_arm(x, y):
    l1 = l2 = 0.5
    ax = plotting.plot_2r_ik_geometry(None, l1, l2, x, y)
    r = np.hypot(x, y)
    psi = sweep(drawn(ax, "ik:psi"), np.zeros(2))
    assert abs(psi) == pytest.approx(np.arccos((r**2 + l1**2 - l2**2) / (2 * l1 * r)))  # Eq. 3.188, |ψ| < π
    elbow = drawn(ax, "ik:solution0")[1]
    assert kin.wrap_angle(np.arctan2(y, x) + psi - np.arctan2(elbow[1], elbow[0])) == pytest.approx(0.0, abs=1e-9)


def test_fig_3_26a_the_stretched_arm_has_a_straight_elbow_and_no_zero_angle_labels():
    ax = plotting.plot_2r_ik_geometry(None, 0.6, 0.4, 1.0, 0.0)  # on the outer boundary: θ2 = 0, β = ψ = 0
    base, elbow, hand = drawn(ax, "ik:solution0")
    np.testing.assert_allclose([base, elbow, hand], [[0, 0], [0.6, 0], [1.0, 0]], atol=1e-12)  # stretched along x
    assert abs(abs(arc_angle(drawn(ax, "ik:elbow"), elbow)) - np.pi) < 1e-9  # 180° + θ2 with θ2 = 0 (Fig. 3.26a)
    assert "ik:label:elbow" in plotting.gids(ax)
    assert "ik:label:β" not in plotting.gids(ax) and "ik:label:ψ" not in plotting.gids(ax)


def test_plot_vector_2d_and_3d():
    ax = plotting.plot_vector(None, (1.0, 2.0), (0.5, -0.5), scale=2.0, label="v")
    np.testing.assert_allclose(drawn(ax, "vector"), [[1.0, 2.0], [2.0, 1.0]])
    ax = plotting.plot_vector(axes3d(), (0.0, 0.0, 1.0), (0.0, 0.3, 0.0), label="ω × r")
    np.testing.assert_allclose(drawn(ax, "vector"), [[0, 0, 1], [0, 0.3, 1]])
    assert "vector:head" in plotting.gids(ax)  # a filled cone, visible from every side
    assert all(np.isfinite(lim).all() and np.ptp(lim) < 10 for lim in (ax.get_xlim3d(), ax.get_ylim3d(),
                                                                       ax.get_zlim3d()))


def test_every_plotting_function_rejects_what_is_not_axes():
    """Each public plot_* function (given the arguments it needs) says that ax must be axes, none fails inside."""
    robot = kin.load(ROBOTS / "planar_2r.toml")
    needs = {
        "plot_chain": {"points": np.zeros((3, 3))},
        "plot_dh_frames": {"table": kin.DHTable([kin.DHLink(0.3, 0.0, 0.0, 0.0)])},
        "plot_ellipse": {"J": np.eye(2)},
        "plot_ellipsoid": {"J": np.eye(3)},
        "plot_robot": {"robot": robot},
        "plot_workspace": {"points": np.zeros((4, 2))},
        "plot_vector": {"origin": (0.0, 0.0, 0.0), "vector": (1.0, 0.0, 0.0)},
    }
    names = sorted(name for name in plotting.__all__ if name.startswith("plot_"))
    assert len(names) >= 15
    for name in names:
        kwargs = needs.get(name, {})
        with pytest.raises(kin.KinematicsError, match="ax must be"):
            getattr(plotting, name)(ax="not axes", **kwargs)


def test_a_3d_vector_on_2d_axes_is_drawn_as_its_top_view():
    ax = plotting.plot_vector(plt.figure().add_subplot(), (0.1, 0.2, 0.3), (1.0, -2.0, 5.0), scale=0.5)
    np.testing.assert_allclose(drawn(ax, "vector"), [[0.1, 0.2], [0.6, -0.8]], atol=1e-12)  # (x, y), z dropped


def test_plot_robot_needs_a_robot_and_plot_dh_frames_a_table():
    robot = kin.load(ROBOTS / "planar_2r.toml")
    for bad in ("planar_2r", None):  # a name, with or without q: load it first
        with pytest.raises(kin.KinematicsError, match=r"robot must be a kinematics Robot \(kin\.load"):
            plotting.plot_robot(None, bad)
        with pytest.raises(kin.KinematicsError, match=r"robot must be a kinematics Robot \(kin\.load"):
            plotting.plot_robot(None, bad, q=[0.0, 0.0])
    for bad in ("planar_2r", robot, None):
        with pytest.raises(kin.KinematicsError, match=r"table must be a DHTable \(a Robot's: kin\.robot_to_dh"):
            plotting.plot_dh_frames(None, bad)


@pytest.mark.parametrize("name, kwargs", [
    ("plot_2r_ik_geometry", {}),
    ("plot_ellipse", {"J": np.eye(2)}),
    ("plot_icr", {}),
    ("plot_bicycle", {}),
])
def test_planar_drawings_refuse_3d_axes_before_drawing(name, kwargs):
    ax = axes3d()
    with pytest.raises(kin.KinematicsError, match="ax must be a 2D axes"):
        getattr(plotting, name)(ax, **kwargs)
    assert plotting.gids(ax) == []
    assert getattr(plotting, name)(plt.figure().add_subplot(), **kwargs).name == "rectilinear"  # 2D axes still work


def test_plot_path_every_and_plot_arc_n_must_be_whole_counts():
    path = np.column_stack([np.linspace(0, 1, 30), np.zeros(30), np.zeros(30)])
    for bad in (0, -1, 1.5, True, "2"):
        with pytest.raises(kin.KinematicsError, match="every must be an integer >= 1"):
            plotting.plot_path(None, path, every=bad)
        with pytest.raises(kin.KinematicsError, match="n must be an integer >= 1"):
            plotting.plot_arc(None, n=bad)
    ax = plotting.plot_path(None, path, every=np.int64(7))  # poses 0, 7, 14, 21, 28
    assert [g for g in plotting.gids(ax) if ":pose" in g] == [f"path:pose{k}" for k in range(5)]
    assert len(drawn(plotting.plot_arc(None, n=np.int64(5)), "arc")) == 5
    assert len(drawn(plotting.plot_arc(None, n=1), "arc")) == 2  # as documented: at least 2 are drawn


def test_a_jacobian_of_a_wrong_shape_is_told_the_shape_it_needs():
    for J in (np.ones(2), np.eye(3), np.ones((4, 2))):
        with pytest.raises(kin.KinematicsError, match=r"J must have shape \(2, N\), got shape"):
            plotting.plot_ellipse(None, J)
    with pytest.raises(kin.KinematicsError, match=r"J must have shape \(3, N\), got shape \(2, 2\)"):
        plotting.plot_ellipsoid(None, np.eye(2))
