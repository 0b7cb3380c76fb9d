"""Steering kinematics (chapter §3.2.2): differential drive (Eqs. 3.35–3.43) and the bicycle
(Eqs. 3.44–3.47, Fig. 3.9)."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import kinematics as kin
from kinematics.mobile import Bicycle, DifferentialDrive, instantaneous_center

speeds = st.floats(-3.0, 3.0, allow_nan=False)
tracks = st.floats(0.05, 2.0)


@settings(max_examples=200, deadline=None)
@given(v_l=speeds, v_r=speeds, b=tracks)
def test_differential_drive_forward_is_eqs_3_35_and_3_40_and_inverse_undoes_it(v_l, v_r, b):
    robot = DifferentialDrive(b)
    v, omega = robot.forward(v_l, v_r)
    assert v == pytest.approx((v_r + v_l) / 2, abs=1e-15) and omega == pytest.approx((v_r - v_l) / b, abs=1e-12)
    back = robot.inverse(v, omega)
    np.testing.assert_allclose(back, [v_l, v_r], atol=1e-12)
    # Eqs. 3.36–3.37: each wheel turns about the same centre, at radius r ∓ b/2
    if abs(omega) > 1e-6:
        r = v / omega
        assert omega * (r - b / 2) == pytest.approx(v_l, abs=1e-9)
        assert omega * (r + b / 2) == pytest.approx(v_r, abs=1e-9)


@settings(max_examples=200, deadline=None)
@given(v=speeds, omega=speeds, b=tracks)
def test_differential_drive_inverse_is_eqs_3_42_3_43(v, omega, b):
    v_l, v_r = DifferentialDrive(b).inverse(v, omega)
    assert v_l == pytest.approx(v - b * omega / 2, abs=1e-15) and v_r == pytest.approx(v + b * omega / 2, abs=1e-15)
    np.testing.assert_allclose(DifferentialDrive(b).forward(v_l, v_r), [v, omega], atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(v_l=speeds, v_r=speeds, b=tracks)
def test_curvature_is_eq_3_41_and_omega_over_v(v_l, v_r, b):
    robot = DifferentialDrive(b)
    assume(abs(v_r + v_l) > 1e-6)  # v = 0: see test_curvature_limits
    kappa = robot.curvature(v_l, v_r)
    assert kappa == pytest.approx(2 * (v_r - v_l) / (b * (v_r + v_l)), rel=1e-12, abs=1e-12)
    v, omega = robot.forward(v_l, v_r)
    assert kappa == pytest.approx(omega / v, rel=1e-12, abs=1e-12)  # Eq. 3.18


def test_curvature_limits():
    robot = DifferentialDrive(0.5)
    assert robot.curvature(1.0, 1.0) == 0.0  # straight
    assert robot.curvature(-1.0, 1.0) == np.inf and robot.curvature(1.0, -1.0) == -np.inf  # on the spot
    assert np.isnan(robot.curvature(0.0, 0.0))  # at rest: no path
    np.testing.assert_allclose(robot.curvature([0.5, 1.0], [1.0, 1.0]), [2 * 0.5 / (0.5 * 1.5), 0.0])


def test_differential_drive_centre_lies_on_the_axle_at_radius_v_over_omega():
    """The wheels' ground velocities (rigid body, ω × p) agree with Eqs. 3.42–3.43, and the centre is at (0, v/ω)."""
    b, v, omega = 0.4, 0.8, 1.3
    v_l, v_r = DifferentialDrive(b).inverse(v, omega)
    for y, wheel_speed in ((b / 2, v_l), (-b / 2, v_r)):
        velocity = np.array([v, 0.0]) + omega * np.array([-y, 0.0])  # v_B + ω ẑ × (0, y)
        np.testing.assert_allclose(velocity, [wheel_speed, 0.0], atol=1e-15)
    # the instantaneous centre is where the body's velocity field vanishes: v_B + ω ẑ × c = 0
    centre = np.array([0.0, v / omega])
    np.testing.assert_allclose(np.array([v, 0.0]) + omega * np.array([-centre[1], centre[0]]), 0.0, atol=1e-15)


@settings(max_examples=200, deadline=None)
@given(v=st.floats(-3, 3).filter(lambda x: abs(x) > 1e-3), alpha=st.floats(-1.5, 1.5), b=tracks)
def test_bicycle_omega_is_eq_3_46_and_its_centre_is_the_wheels_icr(v, alpha, b):
    bike = Bicycle(b)
    omega = bike.omega(v, alpha)
    assert omega == pytest.approx(v * np.tan(alpha) / b, rel=1e-12, abs=1e-12)
    if abs(alpha) < 1e-3:
        return
    # Eqs. 3.44–3.45: the rear axle line and the steered front axle meet at (0, r), r = b / tan α = v / ω
    rear, front = (0.0, 0.0), (b, 0.0)
    y_front = (-np.sin(alpha), np.cos(alpha))
    result = instantaneous_center([rear, front], [(0.0, 1.0), y_front])
    assert result.consistent
    np.testing.assert_allclose(result.center, [0.0, v / omega], rtol=1e-9, atol=1e-9)
    h = np.hypot(*result.center - np.array(front))  # Eq. 3.44: b = h sin α; Eq. 3.45: r = h cos α
    assert b == pytest.approx(h * abs(np.sin(alpha)), rel=1e-9)
    assert abs(result.center[1]) == pytest.approx(h * np.cos(alpha), rel=1e-9)


@settings(max_examples=200, deadline=None)
@given(v=speeds, omega=speeds, b=tracks)
def test_bicycle_steering_angle_is_a_real_steering_angle_and_round_trips_also_in_reverse(v, omega, b):
    bike = Bicycle(b)
    alpha = bike.steering_angle(v, omega)
    assert -np.pi / 2 <= alpha <= np.pi / 2  # a steered wheel turns less than a quarter turn either way
    if abs(v) > 1e-3:
        # Eq. 3.47's atan2(bω, v), brought into (−π/2, π/2] by a half turn (tan has period π): the same line
        assert abs(np.tan(alpha) - b * omega / v) <= 1e-9 * max(1.0, abs(b * omega / v))
        assert abs(np.sin(kin.mobile.wrap_angle(alpha - np.arctan2(b * omega, v)))) < 1e-12
        assert bike.omega(v, alpha) == pytest.approx(omega, rel=1e-9, abs=1e-9)


def test_bicycle_reversing_and_turning_on_the_spot():
    bike = Bicycle(2.0)
    # reversing while turning left (ω > 0): the wheel turns right, α = atan(bω / v) = atan(−1) = −π/4
    alpha = bike.steering_angle(-1.0, 0.5)
    assert alpha == pytest.approx(-np.pi / 4) and bike.omega(-1.0, alpha) == pytest.approx(0.5)
    # Eq. 3.47 as printed, atan2(bω, v) = 3π/4: the same front-wheel line (tan has period π), but not a steering angle
    assert np.arctan2(2.0 * 0.5, -1.0) == pytest.approx(alpha + np.pi)
    assert bike.steering_angle(0.0, 1.0) == pytest.approx(np.pi / 2)  # front wheel across, rear wheel as pivot
    assert bike.steering_angle(0.0, -1.0) == pytest.approx(-np.pi / 2)
    assert bike.steering_angle(2.0, 0.0) == 0.0 and bike.steering_angle(-2.0, 0.0) == 0.0
    assert bike.steering_angle(0.0, 0.0) == 0.0


def test_steering_response_of_fig_3_9_matches_finite_differences():
    bike, drive, h = Bicycle(1.5), DifferentialDrive(0.5), 1e-6
    alpha = np.linspace(-1.3, 1.3, 27)
    numeric = (bike.omega(2.0, alpha + h) - bike.omega(2.0, alpha - h)) / (2 * h)
    np.testing.assert_allclose(bike.steering_response(2.0, alpha), numeric, rtol=1e-7)
    # Ackermann: least sensitive straight ahead, super-linear growth toward the limits (Fig. 3.9b)
    response = bike.steering_response(2.0, alpha)
    assert np.argmin(response) == len(alpha) // 2 and np.all(np.diff(response[len(alpha) // 2:], 2) > 0)
    # differential drive: dω/dv_r = 1/b everywhere (Fig. 3.9d)
    v_r = np.linspace(-2, 2, 9)
    numeric = (drive.forward(0.3, v_r + h)[1] - drive.forward(0.3, v_r - h)[1]) / (2 * h)
    np.testing.assert_allclose(drive.steering_response(0.3, v_r), numeric, rtol=1e-8)
    np.testing.assert_allclose(numeric, 1 / 0.5, rtol=1e-8)


def test_bad_input():
    with pytest.raises(kin.KinematicsError, match="wheelbase"):
        Bicycle(-1.0)
    with pytest.raises(kin.KinematicsError, match="v_l"):
        DifferentialDrive(1.0).forward(np.nan, 1.0)
    with pytest.raises(kin.KinematicsError, match="alpha"):
        Bicycle(1.0).omega(1.0, "left")


def test_batches_of_different_sizes_are_refused_and_equal_ones_broadcast():
    drive, bike = DifferentialDrive(0.4), Bicycle(1.2)
    calls = {("v_l", "v_r"): (drive.forward, drive.curvature, drive.steering_response),
             ("v", "omega"): (drive.inverse, bike.steering_angle), ("v", "alpha"): (bike.omega, bike.steering_response)}
    a, b = np.linspace(-1.0, 1.0, 3), np.linspace(0.2, 0.9, 2)
    for (name_a, name_b), functions in calls.items():
        for function in functions:
            with pytest.raises(kin.KinematicsError, match=rf"{name_a} \(3,\) and {name_b} \(2,\)"):
                function(a, b)
            # one number against an array broadcasts, item by item as for two numbers
            batch = np.asarray(function(a, 0.5))
            single = np.asarray([function(x, 0.5) for x in a])
            np.testing.assert_allclose(batch, single.T if batch.ndim == 2 else single, atol=0)
