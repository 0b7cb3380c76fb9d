"""Exact steps under constant controls, the straight-line limit, headings in (−π, π], and simulate."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

import kinematics as kin
from kinematics.mobile import Bicycle, DifferentialDrive, Omnidirectional, Unicycle, UnsteeredCart, simulate, wrap_angle

MODELS = [Unicycle(), UnsteeredCart(), Omnidirectional(), DifferentialDrive(0.4), Bicycle(1.2)]
IDS = [type(m).__name__ for m in MODELS]


def integrate_numerically(model, q0, u, dt):
    """A fine adaptive Runge–Kutta solution of q̇ = G(q) u, the reference for the exact step."""
    solution = solve_ivp(lambda t, q: model.qdot(q, u), (0.0, dt), q0, method="DOP853", rtol=1e-12, atol=1e-12)
    return solution.y[:, -1]


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_step_equals_a_fine_numerical_integration(model):
    rng = np.random.default_rng(20)
    for _ in range(15):
        q0, u, dt = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, model.m), rng.uniform(0.1, 3.0)
        reference = integrate_numerically(model, q0, u, dt)
        got = model.step(q0, u, dt)
        np.testing.assert_allclose(got[:2], reference[:2], atol=1e-9)
        assert abs(wrap_angle(got[2] - reference[2])) < 1e-9


def test_arc_of_a_unicycle_is_a_circle_about_the_centre_v_over_omega():
    v, omega, q0 = 1.5, 0.75, np.array([0.2, -0.1, 0.4])
    centre = q0[:2] + (v / omega) * np.array([-np.sin(q0[2]), np.cos(q0[2])])  # on the wheel's y-axis (Fig. 3.6a)
    for dt in np.linspace(0.1, 12, 25):
        q = Unicycle().step(q0, [v, omega], dt)
        assert np.linalg.norm(q[:2] - centre) == pytest.approx(v / omega, abs=1e-12)
        assert q[2] == pytest.approx(wrap_angle(q0[2] + omega * dt), abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(v=st.floats(-3, 3), theta=st.floats(-4, 4), dt=st.floats(0.0, 5.0))
def test_straight_line_limit_is_continuous(v, theta, dt):
    q0 = np.array([0.5, -0.7, theta])
    straight = Unicycle().step(q0, [v, 0.0], dt)
    np.testing.assert_allclose(straight[:2], q0[:2] + v * dt * np.array([np.cos(theta), np.sin(theta)]), atol=1e-12)
    for omega in (1e-12, -1e-12, 1e-300):
        np.testing.assert_allclose(Unicycle().step(q0, [v, omega], dt)[:2], straight[:2], atol=1e-11)


def test_turning_on_the_spot_and_headings_wrap():
    q = DifferentialDrive(0.5).step([1.0, 2.0, 3.0], [0.0, 1.0], 1.0)  # v = 0: pure rotation
    np.testing.assert_allclose(q, [1.0, 2.0, 4.0 - 2 * np.pi], atol=1e-15)
    assert Unicycle().step([0, 0, np.pi], [0, 0], 1.0)[2] == np.pi  # π stays π, not −π
    assert Unicycle().step([0, 0, 0], [0, -np.pi], 1.0)[2] == np.pi  # −π becomes π
    np.testing.assert_allclose(wrap_angle([3 * np.pi, -3 * np.pi, 0.5, -7.0]), [np.pi, np.pi, 0.5, -7.0 + 2 * np.pi])


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_steps_compose(model):
    rng = np.random.default_rng(21)
    q0, u = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, model.m)
    whole = model.step(q0, u, 1.7)
    halves = model.step(model.step(q0, u, 0.9), u, 0.8)
    np.testing.assert_allclose(whole, halves, atol=1e-13)
    # backwards
    np.testing.assert_allclose(model.step(whole, u, -1.7), np.append(q0[:2], wrap_angle(q0[2])), atol=1e-13)


def test_simulate_chains_exact_steps_and_accepts_per_step_durations():
    model = DifferentialDrive(0.4)
    rng = np.random.default_rng(22)
    controls, q0 = rng.uniform(-1, 1, (30, 2)), np.array([0.1, 0.2, 3.0])
    path = simulate(model, q0, controls, 0.2)
    assert path.shape == (31, 3)
    np.testing.assert_array_equal(path[0], q0)
    for k, u in enumerate(controls):
        np.testing.assert_allclose(path[k + 1], model.step(path[k], u, 0.2), atol=0)
    assert np.all((path[:, 2] > -np.pi) & (path[:, 2] <= np.pi))
    durations = rng.uniform(0.1, 0.5, 30)
    path = simulate(model, q0, controls, durations)
    np.testing.assert_allclose(path[-1], model.step(path[-2], controls[-1], durations[-1]), atol=0)
    # a constant control split into many steps lands where one long step does
    np.testing.assert_allclose(simulate(model, q0, [[0.5, 0.3]] * 50, 0.1)[-1], model.step(q0, [0.5, 0.3], 5.0),
                               atol=1e-12)
    with pytest.raises(kin.KinematicsError, match="controls"):
        simulate(model, q0, [[1.0]], 0.1)
    with pytest.raises(kin.KinematicsError, match="dt"):
        simulate(model, q0, controls, np.ones(3))


def test_step_batches_over_poses_and_controls():
    model = Omnidirectional()
    rng = np.random.default_rng(23)
    Q, U = rng.uniform(-1, 1, (6, 3)), rng.uniform(-1, 1, (6, 3))
    np.testing.assert_allclose(model.step(Q, U, 0.7), [model.step(q, u, 0.7) for q, u in zip(Q, U, strict=True)],
                               atol=1e-15)


def test_large_but_representable_motions_are_the_closed_form_arc():
    """From 1e-12 to 1e8: the arc x + (v/ω)(sin(θ + ωt) − sin θ), y − (v/ω)(cos(θ + ωt) − cos θ)."""
    q0 = np.array([0.3, -0.2, 0.7])
    for v, omega, dt in ((1e8, 0.5, 3.0), (1e-12, 0.5, 3.0), (1.0, 1e-12, 1e8), (3e7, 2e-8, 1e8), (1e8, 1e-3, 1e2)):
        got = Unicycle().step(q0, [v, omega], dt)
        x = q0[0] + v / omega * (np.sin(q0[2] + omega * dt) - np.sin(q0[2]))
        y = q0[1] - v / omega * (np.cos(q0[2] + omega * dt) - np.cos(q0[2]))
        np.testing.assert_allclose(got[:2], [x, y], rtol=1e-6, atol=1e-9 * max(1.0, v / omega))
        assert abs(wrap_angle(got[2] - (q0[2] + omega * dt))) < 1e-9


@pytest.mark.parametrize("u, dt", [([1e200, 1e200], 1e200), ([1.0, 1e300], 1e10), ([1e308, 0.0], 10.0)])
def test_a_pose_beyond_the_float_range_is_refused(u, dt):
    """|v| dt or |ω| dt past 1.8e308: no float holds the answer, so no inf, NaN or bare ValueError comes back."""
    for q in ([0.0, 0.0, 0.0], [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]):
        with pytest.raises(kin.KinematicsError, match="dt"):
            Unicycle().step(q, u, dt)


def test_simulate_and_integrate_refuse_what_they_cannot_use():
    for model in (None, "unicycle", Unicycle):
        with pytest.raises(kin.KinematicsError, match="model must be a wheeled model"):
            simulate(model, [0.0, 0.0, 0.0], [[1.0, 0.0]], 0.1)
    with pytest.raises(kin.KinematicsError, match=r"q \(5,\) and xi \(4,\)"):
        kin.mobile.integrate_body_velocity(np.zeros((5, 3)), np.ones((4, 3)), 0.1)
