"""The explorers' update callbacks draw what they claim: triads are the rotation's columns (scipy), σ_min is
that of finite differences of R, ellipse axes are the Jacobian's singular values (Pinocchio), centres are
where the axle lines meet (hand derivations of Eqs. 3.18–3.46, the chapter's Fig. 3.7)."""

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import kinematics as kin
from kinematics import plotting

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def segment(explorer, gid):
    points = explorer.drawn(gid)
    return points[0], points[-1] - points[0]


def line_distance(point, line):
    a, b = line[0], line[-1]
    u = (b - a) / np.linalg.norm(b - a)
    r = point - a
    return abs(r[0] * u[1] - r[1] * u[0])


def numeric_rate_map(order, frame, angles, h=1e-6):
    """Columns ω_k with [ω_k]× = ∂R/∂angle_k Rᵀ, from scipy's rotations by central differences."""
    seq = order if frame == "current" else order.lower()  # scipy: upper case intrinsic, lower case extrinsic

    def R(x):
        return Rotation.from_euler(seq, x).as_matrix()

    columns = []
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        W = (R(angles + e) - R(angles - e)) / (2 * h) @ R(angles).T
        columns.append([W[2, 1], W[0, 2], W[1, 0]])
    return np.array(columns).T


@pytest.mark.parametrize("order, frame", [("ZYX", "current"), ("XYZ", "fixed"), ("ZYZ", "current")])
def test_euler_explorer_triad_is_the_rotation_and_sigma_min_that_of_finite_differences(order, frame):
    explorer = plotting.euler_explorer(order, frame)
    rng = np.random.default_rng(0)
    for angles in rng.uniform(-3, 3, (5, 3)):
        info = explorer.update(alpha=angles[0], beta=angles[1], gamma=angles[2])
        seq = order if frame == "current" else order.lower()
        R = Rotation.from_euler(seq, angles).as_matrix()
        for k, axis in enumerate("xyz"):
            origin, direction = segment(explorer, f"body:{axis}")
            np.testing.assert_allclose(origin, 0.0, atol=1e-12)
            np.testing.assert_allclose(direction, R[:, k], atol=1e-12)
        sigma = np.linalg.svd(numeric_rate_map(order, frame, angles), compute_uv=False)
        np.testing.assert_allclose(info["sigma"], sigma, atol=1e-7)
        # the dashed gimbal axes are the columns of the rate map
        for k, name in enumerate("αβγ"):
            _, direction = segment(explorer, f"gimbal:{name}")
            np.testing.assert_allclose(direction / 2.4, info["E"][:, k], atol=1e-12)


def test_the_gimbal_lock_light():
    explorer = plotting.euler_explorer("ZYX")
    assert explorer.info["light"] == "green" and not explorer.info["gimbal_lock"]
    info = explorer.update(beta=np.pi / 2)  # Eq. 3.82: the middle angle at ±π/2 for a Tait–Bryan order
    assert info["gimbal_lock"] and info["light"] == "red" and info["sigma_min"] < 1e-12
    assert explorer.update(beta=np.pi / 2 - 0.15)["light"] == "amber"
    proper = plotting.euler_explorer("ZYZ", angles=(0.3, 0.0, 0.2))  # a proper order locks at β = 0
    assert proper.info["light"] == "red"


def test_explorer_controls_are_checked():
    explorer = plotting.euler_explorer()
    with pytest.raises(kin.KinematicsError, match="alpha"):
        explorer.update(alpha=10.0)
    with pytest.raises(kin.KinematicsError, match="controls"):
        explorer.update(delta=0.1)
    with pytest.raises(kin.KinematicsError, match="order"):
        plotting.euler_explorer("XXY")


@pytest.mark.parametrize("make, kwargs", [
    (plotting.dh_explorer, {"a": "wide"}), (plotting.dh_explorer, {"d": [1.0, 2.0]}),
    (plotting.differential_drive_explorer, {"v_l": "fast"}), (plotting.bicycle_explorer, {"alpha": None}),
    (plotting.bicycle_explorer, {"v": np.inf}),
])
def test_explorer_start_values_that_are_not_numbers_are_refused(make, kwargs):
    with pytest.raises(kin.KinematicsError, match=next(iter(kwargs))):
        make(**kwargs)


def test_moving_a_slider_calls_the_callback_and_refreshes_the_picture():
    explorer = plotting.euler_explorer()
    before = explorer.widget.children[2].value
    sliders = explorer.controls_widgets()
    sliders["beta"].value = 1.2
    assert explorer.values["beta"] == pytest.approx(1.2)
    R = kin.euler_to_matrix([explorer.values["alpha"], 1.2, explorer.values["gamma"]], "ZYX")
    np.testing.assert_allclose(segment(explorer, "body:z")[1], R[:, 2], atol=1e-12)
    assert explorer.widget.children[2].value != before  # the PNG shown was redrawn
    assert "Euler angles" in explorer.widget.children[1].value
    assert "σ_min" in next(t.get_text() for t in explorer.figure.texts if t.get_gid() == "status")
    bundle = explorer._repr_mimebundle_()
    assert {"image/png", "text/plain", "application/vnd.jupyter.widget-view+json"} <= set(bundle)


def eq_3_162(a, alpha, d, theta):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


def test_dh_explorer_frames_follow_eq_3_162_step_by_step():
    explorer = plotting.dh_explorer()
    info = explorer.update(theta=-1.0, d=0.25, a=0.6, alpha=1.3)
    H = eq_3_162(0.6, 1.3, 0.25, -1.0)
    np.testing.assert_allclose(info["H"], H, atol=1e-12)
    origin, direction = segment(explorer, "dh:frame4:z")
    np.testing.assert_allclose(origin, H[:3, 3], atol=1e-12)
    np.testing.assert_allclose(direction / np.linalg.norm(direction), H[:3, 2], atol=1e-12)
    shown = []
    for step in range(5):
        explorer.update(step=step)
        shown.append({g for g in ("dh:theta", "dh:d", "dh:a", "dh:alpha") if g in explorer.gids()})
    assert [len(s) for s in shown] == [0, 1, 2, 3, 4]
    # after step 2 the current frame sits d up the joint axis, after step 3 at the end of the common normal
    explorer.update(step=3)
    np.testing.assert_allclose(segment(explorer, "dh:frame3:x")[0], H[:3, 3], atol=1e-12)


def fk_2r(l1, l2, q):
    return np.array([l1 * np.cos(q[0]) + l2 * np.cos(q[0] + q[1]), l1 * np.sin(q[0]) + l2 * np.sin(q[0] + q[1])])


def test_ik_2r_explorer_reaches_the_target_with_the_chosen_elbow_and_draws_the_pinocchio_ellipse():
    arm = kin.load(ROBOTS / "planar_2r.toml")  # l1 = l2 = 0.5 m, the explorer's default
    explorer = plotting.ik_2r_explorer()
    for x, y in [(0.6, 0.4), (-0.3, 0.5), (0.1, -0.8)]:
        for elbow in ("up", "down"):
            info = explorer.update(x=x, y=y, elbow=elbow)
            chain = explorer.drawn("arm")
            np.testing.assert_allclose(chain[-1], [x, y], atol=1e-12)
            np.testing.assert_allclose(fk_2r(0.5, 0.5, info["q"]), [x, y], atol=1e-12)
            side = x * chain[1][1] - y * chain[1][0]  # > 0: the elbow on the left of base → target
            assert (side > 0) == (elbow == "up")
            sigma = np.linalg.svd(arm.jacobian(info["q"])[:2], compute_uv=False)
            lengths = sorted((np.linalg.norm(segment(explorer, f"ellipse:axis{k}")[1]) / 0.25 for k in (0, 1)),
                             reverse=True)
            np.testing.assert_allclose(lengths, sigma, atol=1e-12)
    info = explorer.update(x=1.05, y=0.0)
    assert not info["reachable"] and info["light"] == "red"
    np.testing.assert_allclose(explorer.drawn("arm")[-1], [1.0, 0.0], atol=1e-12)  # stretched toward the target
    unequal = plotting.ik_2r_explorer(0.6, 0.3, target=(0.2, 0.1))  # inside the hole of the annulus
    assert not unequal.info["reachable"]
    np.testing.assert_allclose(np.linalg.norm(unequal.drawn("annulus:inner"), axis=1), 0.3)


def test_icr_explorer_default_is_fig_3_7a_and_wheel_3_turned_gives_fig_3_7b():
    explorer = plotting.icr_explorer()
    assert explorer.info["kind"] == "centre"
    centre = explorer.drawn("icr:center")[0]
    np.testing.assert_allclose(centre, [0.0, 0.0], atol=1e-12)  # "meet at the origin" (Fig. 3.7a)
    for i in (1, 2, 3):
        assert line_distance(centre, explorer.drawn(f"icr:wheel{i}:axle")) < 1e-12
    info = explorer.update(phi3=np.pi)  # y3 = (−1, 0): the table before Eq. 3.30
    assert info["kind"] == "immobilised" and info["light"] == "red"
    np.testing.assert_allclose(info["residual"], [-1 / 3, -1 / 3, 0, 2 / 3], atol=1e-12)  # as printed after Eq. 3.34
    # any other axle direction of wheel 3 through the origin works again: the centre is where lines 1 and 2 meet
    info = explorer.update(phi3=np.pi / 2)
    np.testing.assert_allclose(info["center"], [0.0, 0.0], atol=1e-12)


def test_differential_drive_explorer_centre_and_radii():
    explorer = plotting.differential_drive_explorer(b=0.4)
    info = explorer.update(v_l=-0.2, v_r=0.6, duration=3.0)
    r = 0.2 * (0.6 - 0.2) / (0.6 + 0.2)  # r = (b/2)(v_r + v_l)/(v_r − v_l), Eqs. 3.35 and 3.40
    assert info["r"] == pytest.approx(r) and info["omega"] == pytest.approx(0.8 / 0.4)
    centre = explorer.drawn("diffdrive:center")[0]
    np.testing.assert_allclose(centre, [0.0, r], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(explorer.drawn("diffdrive:left-path") - centre, axis=1), abs(r - 0.2),
                               atol=1e-12)
    info = explorer.update(v_l=0.5, v_r=0.5)
    assert info["center"] is None and info["light"] == "amber"
    np.testing.assert_allclose(explorer.drawn("diffdrive:path")[:, 1], 0.0, atol=1e-12)  # straight along x


def test_bicycle_explorer_triangle_and_reversing():
    explorer = plotting.bicycle_explorer(b=1.2)
    for v in (1.5, -1.5):  # reversing turns the other way round the same centre
        info = explorer.update(v=v, alpha=0.6)
        centre = explorer.drawn("bicycle:center")[0]
        np.testing.assert_allclose(centre, [0.0, 1.2 / np.tan(0.6)], atol=1e-12)
        assert info["omega"] == pytest.approx(v * np.tan(0.6) / 1.2)  # Eq. 3.46
        rear, front, c, _ = explorer.drawn("bicycle:triangle")
        assert np.linalg.norm(front - rear) == pytest.approx(np.linalg.norm(c - front) * np.sin(0.6))  # Eq. 3.44
        np.testing.assert_allclose(np.linalg.norm(explorer.drawn("bicycle:path") - centre, axis=1), info["r"],
                                   atol=1e-12)
    with pytest.raises(kin.KinematicsError, match="alpha"):
        explorer.update(alpha=1.6)  # beyond a real steering angle
