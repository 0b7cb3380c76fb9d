"""Wheeled models of chapter §3.2.1: freedoms G (Eq. 3.5), constraints W (Eq. 3.6), holonomy by Lie brackets."""

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import kinematics as kin
from kinematics.mobile import (
    Bicycle,
    DifferentialDrive,
    Omnidirectional,
    Unicycle,
    UnsteeredCart,
    lie_algebra_rank,
    lie_bracket,
    simulate,
)

MODELS = [Unicycle(), UnsteeredCart(), Omnidirectional(), DifferentialDrive(0.4), Bicycle(1.2)]
IDS = [type(m).__name__ for m in MODELS]
angles = st.floats(-10.0, 10.0, allow_nan=False)


def eq_3_7(theta):  # unicycle, also the differential drive and the bicycle: g_1, g_2 as columns
    return np.array([[np.cos(theta), 0.0], [np.sin(theta), 0.0], [0.0, 1.0]])


def eq_3_9(theta):
    return np.array([[-np.sin(theta), np.cos(theta), 0.0]])


def eq_3_11(theta):
    return np.array([[np.cos(theta)], [np.sin(theta)], [0.0]])


def eq_3_12(theta):
    return np.array([[-np.sin(theta), np.cos(theta), 0.0], [0.0, 0.0, 1.0]])


def omni_G(theta):  # body-frame (v_x, v_y, ω) turned into the world
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@settings(max_examples=200, deadline=None)
@given(x=st.floats(-5, 5), y=st.floats(-5, 5), theta=angles)
def test_G_and_W_are_the_chapters_equations(x, y, theta):
    q = [x, y, theta]
    for model in (Unicycle(), DifferentialDrive(0.3), Bicycle(2.0)):
        np.testing.assert_allclose(model.G(q), eq_3_7(theta), atol=1e-15)
        np.testing.assert_allclose(model.W(q), eq_3_9(theta), atol=1e-15)
    np.testing.assert_allclose(UnsteeredCart().G(q), eq_3_11(theta), atol=1e-15)
    np.testing.assert_allclose(UnsteeredCart().W(q), eq_3_12(theta), atol=1e-15)
    np.testing.assert_allclose(Omnidirectional().G(q), omni_G(theta), atol=1e-15)
    assert Omnidirectional().W(q).shape == (0, 3)


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_constraints_annihilate_the_freedoms(model):
    rng = np.random.default_rng(10)
    Q = rng.uniform(-4, 4, (300, 3))
    G, W = model.G(Q), model.W(Q)  # batched
    assert G.shape == (300, 3, model.m) and W.shape == (300, 3 - model.m, 3)
    np.testing.assert_allclose(W @ G, 0.0, atol=1e-15)  # w_i(q) · g_j(q) = 0: every freedom obeys every constraint
    for k in range(0, 300, 15):
        np.testing.assert_allclose(G[k], model.G(Q[k]), atol=0)
        np.testing.assert_allclose(W[k], model.W(Q[k]), atol=0)
        # freedoms and constraints together cover every direction: rank G + rank W = 3
        assert np.linalg.matrix_rank(G[k]) + (np.linalg.matrix_rank(W[k]) if model.m < 3 else 0) == 3


def test_unicycle_qdot_is_eq_3_8_and_obeys_eq_3_10():
    model = Unicycle()
    rng = np.random.default_rng(11)
    for _ in range(100):
        q, (u1, u2) = rng.uniform(-4, 4, 3), rng.uniform(-2, 2, 2)
        theta = q[2]
        qdot = model.qdot(q, [u1, u2])
        np.testing.assert_allclose(qdot, [u1 * np.cos(theta), u1 * np.sin(theta), u2], atol=1e-15)
        xdot, ydot, _ = qdot
        assert abs(ydot * np.cos(theta) - xdot * np.sin(theta)) < 1e-15  # Eq. 3.10


def test_cart_qdot_is_eq_3_11_and_obeys_eqs_3_13_3_14():
    model = UnsteeredCart()
    q, v = np.array([0.3, -0.2, 0.9]), 1.7
    xdot, ydot, thetadot = model.qdot(q, [v])
    np.testing.assert_allclose([xdot, ydot], [v * np.cos(0.9), v * np.sin(0.9)], atol=1e-15)
    assert thetadot == 0.0 and abs(ydot * np.cos(0.9) - xdot * np.sin(0.9)) < 1e-15


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_constraint_check_accepts_G_u_and_rejects_slip(model):
    rng = np.random.default_rng(12)
    for _ in range(50):
        q, u = rng.uniform(-4, 4, 3), rng.uniform(-2, 2, model.m)
        assert model.satisfies_constraints(q, model.qdot(q, u))
        theta = q[2]
        sideways = np.array([-np.sin(theta), np.cos(theta), 0.0])  # along the body y-axis
        slipping = model.qdot(q, u) + 0.01 * sideways
        assert model.satisfies_constraints(q, slipping) == isinstance(model, Omnidirectional)
    if isinstance(model, UnsteeredCart):
        assert not model.satisfies_constraints(q, [0.0, 0.0, 0.1])  # the cart cannot turn


def test_qdot_batches_and_validates():
    model = Unicycle()
    Q, U = np.random.default_rng(13).uniform(-1, 1, (5, 3)), np.random.default_rng(14).uniform(-1, 1, (5, 2))
    np.testing.assert_allclose(model.qdot(Q, U), [model.qdot(q, u) for q, u in zip(Q, U, strict=True)], atol=1e-15)
    with pytest.raises(kin.KinematicsError, match="u"):
        model.qdot([0, 0, 0], [1.0])
    with pytest.raises(kin.KinematicsError, match="q"):
        model.G([0, 0, np.nan])
    with pytest.raises(kin.KinematicsError, match="b"):
        DifferentialDrive(0.0)


def symbolic_bracket(f, g, q):
    """[f, g] = Dg f − Df g with sympy, an independent reference for the numeric brackets."""
    return g.jacobian(q) * f - f.jacobian(q) * g


def test_lie_brackets_match_sympy():
    _x, _y, th = q = sp.symbols("x y theta")
    Q = sp.Matrix(q)
    g1, g2 = sp.Matrix([sp.cos(th), sp.sin(th), 0]), sp.Matrix([0, 0, 1])
    b12 = symbolic_bracket(g1, g2, Q)
    assert sp.simplify(b12 - sp.Matrix([sp.sin(th), -sp.cos(th), 0])) == sp.zeros(3, 1)  # by hand: −∂g1/∂θ
    b1_12 = symbolic_bracket(g1, b12, Q)  # a second-level bracket
    f1, f2 = (lambda v: Unicycle().G(v)[:, 0]), (lambda v: Unicycle().G(v)[:, 1])
    numeric_b12, numeric_b1_12 = lie_bracket(f1, f2), lie_bracket(f1, lie_bracket(f1, f2))
    rng = np.random.default_rng(15)
    for value in rng.uniform(-3, 3, (20, 3)):
        subs = dict(zip(q, value, strict=True))
        np.testing.assert_allclose(numeric_b12(value), np.array(b12.subs(subs), dtype=float).ravel(), atol=1e-8)
        np.testing.assert_allclose(numeric_b1_12(value), np.array(b1_12.subs(subs), dtype=float).ravel(), atol=1e-6)
    # a field with position dependence: [x ∂/∂y, ∂/∂x] = −∂/∂y
    fa, fb = (lambda v: np.array([0.0, v[0], 0.0])), (lambda v: np.array([1.0, 0.0, 0.0]))
    np.testing.assert_allclose(lie_bracket(fa, fb)([0.4, 0.1, 0.2]), [0.0, -1.0, 0.0], atol=1e-9)


@pytest.mark.parametrize("model, instantaneous, reachable", [
    (Unicycle(), 2, 3), (UnsteeredCart(), 1, 1), (Omnidirectional(), 3, 3),
    (DifferentialDrive(0.4), 2, 3), (Bicycle(1.2), 2, 3),
], ids=IDS)
def test_degrees_of_freedom_and_holonomy(model, instantaneous, reachable):
    assert model.instantaneous_dof == instantaneous
    assert model.reachable_dof == reachable
    assert model.is_holonomic() == (instantaneous == reachable)


def test_rank_condition_needs_second_level_brackets_for_a_car_with_its_steering_angle():
    """The kinematic car on (x, y, θ, φ): g1 = (cos θ, sin θ, tan φ / L, 0), g2 = ∂/∂φ. [g1, g2] gives a third
    direction and only [g1, [g1, g2]] the fourth, so all of R^2 × S × (−π/2, π/2) is reachable."""
    L = 1.5

    def g1(v):
        return np.array([np.cos(v[2]), np.sin(v[2]), np.tan(v[3]) / L, 0.0])

    def g2(v):
        return np.array([0.0, 0.0, 0.0, 1.0])

    q = np.array([0.3, -0.2, 0.7, 0.25])
    b12 = lie_bracket(g1, g2)(q)
    np.testing.assert_allclose(b12, [0.0, 0.0, -1.0 / (L * np.cos(q[3]) ** 2), 0.0], atol=1e-8)  # −∂g1/∂φ
    assert np.linalg.matrix_rank(np.array([g1(q), g2(q), b12]), tol=1e-6) == 3
    assert lie_algebra_rank([g1, g2], q) == 4
    # constant fields are involutive: two of them reach a plane only
    assert lie_algebra_rank([lambda v: np.array([1.0, 0, 0, 0]), g2], q) == 2


def test_cart_integrated_constraints_eqs_3_16_3_17_cut_its_reachable_dof():
    cart = UnsteeredCart()
    rng = np.random.default_rng(16)
    q0 = np.array([0.4, -0.3, 0.8])
    path = simulate(cart, q0, rng.uniform(-1, 1, (40, 1)), 0.25)
    f = cart.integrated_constraints(path, q0)
    np.testing.assert_allclose(f, 0.0, atol=1e-13)  # every pose reached obeys f(q) = 0 (Eq. 3.15)
    # written out: (y − y0) cos θ0 − (x − x0) sin θ0 and θ − θ0
    written_out = (path[:, 1] - q0[1]) * np.cos(q0[2]) - (path[:, 0] - q0[0]) * np.sin(q0[2])
    np.testing.assert_allclose(written_out, 0.0, atol=1e-13)
    # two independent holonomic constraints leave 3 − 2 = 1 reachable DOF, the Lie-rank count
    h = 1e-6
    gradient = np.array([(cart.integrated_constraints(q0 + h * e, q0) - cart.integrated_constraints(q0 - h * e, q0))
                         / (2 * h) for e in np.eye(3)]).T
    assert np.linalg.matrix_rank(gradient, tol=1e-6) == 2
    assert 3 - np.linalg.matrix_rank(gradient, tol=1e-6) == cart.reachable_dof == 1
    np.testing.assert_allclose(gradient @ cart.G(q0), 0.0, atol=1e-9)  # the freedoms are tangent to f = 0
    # the unicycle has no such function: switching controls leaves the cart's line
    wiggle = simulate(Unicycle(), q0, [[1, 0], [0, 1], [-1, 0], [0, -1]], 0.3)
    assert abs(cart.integrated_constraints(wiggle[-1], q0)[0]) > 1e-3


def test_mobile_is_reachable_from_the_package_and_imports_nothing_heavy():
    code = (
        "import sys, kinematics\n"
        "m = kinematics.mobile\n"
        "missing = [n for n in m.__all__ if not hasattr(m, n)]\n"
        "heavy = sorted(k for k in sys.modules if k.split('.')[0] in ('pinocchio', 'matplotlib', 'sympy'))\n"
        "print(missing, heavy)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["[]", "[]"]


@pytest.mark.parametrize("speed", [1e-12, 1e-9, 1e-6, 1.0, 1e4, 1e8])
def test_slip_is_slip_at_every_speed(speed):
    """Eq. 3.10 forbids any velocity along the body y-axis, however slow; G u obeys it at any speed."""
    rng = np.random.default_rng(17)
    for model in (Unicycle(), UnsteeredCart(), DifferentialDrive(0.4), Bicycle(1.2)):
        for _ in range(10):
            q = rng.uniform(-4, 4, 3)
            theta = q[2]
            sideways = speed * np.array([-np.sin(theta), np.cos(theta), 0.0])  # w_1(q) of Eq. 3.9, as a velocity
            assert abs(sideways[1] * np.cos(theta) - sideways[0] * np.sin(theta)) == pytest.approx(speed)
            assert not model.satisfies_constraints(q, sideways)
            u = speed * rng.uniform(-1, 1, model.m)
            assert model.satisfies_constraints(q, model.qdot(q, u))
    assert Unicycle().satisfies_constraints([0.0, 0.0, 0.3], [0.0, 0.0, 0.0])  # standing still breaks nothing


@pytest.mark.parametrize("scale", [1e-8, 1e-4, 1.0, 1e4, 1e8])
def test_lie_rank_does_not_depend_on_the_units_of_the_controls(scale):
    """The unicycle's fields in any unit of speed: sympy's det[g1, g2, [g1, g2]] = scale⁴ ≠ 0, so rank 3
    (nonholonomic); the circle-keeping fields (−y, x, 0), (0, 0, 1) have a zero bracket: rank 2 (holonomic,
    x² + y² = const)."""
    x, y, th = q = sp.symbols("x y theta")
    Q, s = sp.Matrix(q), sp.Symbol("s", positive=True)
    g1, g2 = s * sp.Matrix([sp.cos(th), sp.sin(th), 0]), s * sp.Matrix([0, 0, 1])
    assert sp.simplify(sp.Matrix.hstack(g1, g2, symbolic_bracket(g1, g2, Q)).det()) in (s**4, -(s**4))
    h1, h2 = sp.Matrix([-y, x, 0]), sp.Matrix([0, 0, 1])
    assert symbolic_bracket(h1, h2, Q) == sp.zeros(3, 1)
    point = np.array([0.4, -0.7, 1.1])
    unicycle = [lambda v: scale * np.array([np.cos(v[2]), np.sin(v[2]), 0.0]), lambda v: np.array([0.0, 0.0, scale])]
    circle = [lambda v: scale * np.array([-v[1], v[0], 0.0]), lambda v: np.array([0.0, 0.0, scale])]
    assert lie_algebra_rank(unicycle, point) == 3
    assert lie_algebra_rank(circle, point) == 2
    # one field slow and one fast: the span is the same
    mixed = [unicycle[0], lambda v: np.array([0.0, 0.0, 1.0 / scale])]
    assert lie_algebra_rank(mixed, point) == 3


def test_lie_brackets_refuse_bad_arguments():
    f1, f2 = (lambda v: Unicycle().G(v)[:, 0]), (lambda v: Unicycle().G(v)[:, 1])
    with pytest.raises(kin.KinematicsError, match="f must be a vector field"):
        lie_bracket("g1", f2)
    with pytest.raises(kin.KinematicsError, match="g must be a vector field"):
        lie_bracket(f1, None)
    for step in (0.0, -1e-4, np.nan, "1e-4", True):
        with pytest.raises(kin.KinematicsError, match="step"):
            lie_bracket(f1, f2, step)
        with pytest.raises(kin.KinematicsError, match="step"):
            lie_algebra_rank([f1, f2], [0.0, 0.0, 0.1], step=step)
    for tol in (0.0, -1.0, np.inf, "small"):
        with pytest.raises(kin.KinematicsError, match="tol"):
            lie_algebra_rank([f1, f2], [0.0, 0.0, 0.1], tol=tol)
    # a field that is NaN next to q (its bracket is then NaN) is refused, not counted as some rank
    edge = [lambda v: np.array([1.0, 0.0, 0.0]), lambda v: np.array([0.0, 1.0 if v[0] <= 1.0 else np.nan, 0.0])]
    with pytest.raises(kin.KinematicsError, match="bracket's value must be finite"):
        lie_algebra_rank(edge, [1.0, 0.0, 0.0])


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_batches_of_different_sizes_are_refused(model):
    rng = np.random.default_rng(18)
    Q, U = rng.uniform(-1, 1, (5, 3)), rng.uniform(-1, 1, (4, model.m))
    for call in (lambda: model.qdot(Q, U), lambda: model.step(Q, U, 0.1)):
        with pytest.raises(kin.KinematicsError, match=r"batch sizes.*q \(5,\) and u \(4,\)"):
            call()
    # one pose with many controls, and many poses with one control, broadcast
    np.testing.assert_allclose(model.qdot(Q[0], U), [model.qdot(Q[0], u) for u in U], atol=1e-15)
    np.testing.assert_allclose(model.step(Q, U[0], 0.3), [model.step(q, U[0], 0.3) for q in Q], atol=1e-15)
    if isinstance(model, UnsteeredCart):
        with pytest.raises(kin.KinematicsError, match=r"q \(5,\) and q0 \(4,\)"):
            model.integrated_constraints(Q, Q[:4])
