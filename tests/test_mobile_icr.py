"""Instantaneous centre of rotation of n wheels (chapter §3.2.2, Eqs. 3.19–3.34, Fig. 3.7).

The chapter's printed numbers for the two tricycles hold one misprint (Eq. 3.29) and one sign that
differs from its table (Eq. 3.30, the same axle line; docs/misprints.md); the values asserted here are
those of its own equations, worked by hand below:

* Fig. 3.7a: A and b (Eqs. 3.25–3.26) are printed correctly, but t is printed as
  (1.3333, −0.5, −0.6667) (Eq. 3.29). Solving A t = b row by row: −t1 + t2 = −2 and
  −t1 − t2 = 0 give t1 = 1, t2 = −1; −t1 = −1 agrees; −t1 + t3 = −2 gives t3 = −1. So
  t = (1, −1, −1), with A t − b = 0 as printed, and the centre p_1 − t_1 y_1 = (0, 0).
  (The printed t does not solve the system: A t_printed − b = (0.1667, −0.8333, −0.3333, 0).)
* Fig. 3.7b: wheel 3's y-axis is (−1, 0), so row 3 of A is (y_x1, 0, −y_x3) = (−1, 0, +1);
  Eq. 3.30 prints (−1, 0, −1), the row of y3 = (+1, 0). With the equations' A the least-squares t is
  (4/3, −1, +1/3); Eq. 3.34 prints t3 = −0.3333, which is right for the printed (3.30). The printed
  residual (−1/3, −1/3, 0, 2/3) belongs to both.
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import kinematics as kin
from kinematics.mobile import icr_system, instantaneous_center

POSITIONS = [(-1.0, -1.0), (1.0, -1.0), (0.0, 1.0)]
Y_AXES_A = [(-1.0, -1.0), (-1.0, 1.0), (0.0, -1.0)]
Y_AXES_B = [(-1.0, -1.0), (-1.0, 1.0), (-1.0, 0.0)]


def test_tricycle_a_is_consistent_and_turns_about_the_origin():
    A, b = icr_system(POSITIONS, Y_AXES_A)
    np.testing.assert_array_equal(A, [[-1, 1, 0], [-1, -1, 0], [-1, 0, 0], [-1, 0, 1]])  # Eq. 3.25
    np.testing.assert_array_equal(b, [-2, 0, -1, -2])  # Eq. 3.26
    result = instantaneous_center(POSITIONS, Y_AXES_A)
    np.testing.assert_allclose(result.t, [1.0, -1.0, -1.0], atol=1e-14)  # solved by hand (Eq. 3.29 misprints it)
    np.testing.assert_allclose(result.t, np.linalg.inv(A.T @ A) @ A.T @ b, atol=1e-14)  # Eq. 3.24 literally
    np.testing.assert_allclose(result.residual, 0.0, atol=1e-14)
    assert result.consistent
    np.testing.assert_allclose(result.center, [0.0, 0.0], atol=1e-14)
    for p, y, t in zip(POSITIONS, Y_AXES_A, result.t, strict=True):  # centre = p_i − t_i y_i for every wheel
        np.testing.assert_allclose(np.subtract(p, t * np.asarray(y)), result.center, atol=1e-14)
    printed = np.array([1.3333, -0.5, -0.6667])
    assert np.abs(A @ printed - b).max() > 0.8  # the printed t is not a solution


def test_tricycle_b_is_inconsistent():
    A, b = icr_system(POSITIONS, Y_AXES_B)
    np.testing.assert_array_equal(A, [[-1, 1, 0], [-1, -1, 0], [-1, 0, 1], [-1, 0, 0]])  # Eq. 3.30 with row 3 corrected
    np.testing.assert_array_equal(b, [-2, 0, -1, -2])  # Eq. 3.31
    result = instantaneous_center(POSITIONS, Y_AXES_B)
    np.testing.assert_allclose(result.t, [4 / 3, -1.0, 1 / 3], atol=1e-14)
    np.testing.assert_allclose(result.t, np.linalg.inv(A.T @ A) @ A.T @ b, atol=1e-14)  # Eq. 3.33
    np.testing.assert_allclose(result.residual, [-1 / 3, -1 / 3, 0.0, 2 / 3], atol=1e-14)
    assert not result.consistent and result.center is None
    # the normal equations hold: the residual is orthogonal to the columns of A
    np.testing.assert_allclose(A.T @ result.residual, 0.0, atol=1e-14)
    # each pair of wheels has its own centre, and they differ (Fig. 3.7b)
    pair_centres = [instantaneous_center([POSITIONS[i], POSITIONS[j]], [Y_AXES_B[i], Y_AXES_B[j]]).center
                    for i, j in ((0, 1), (0, 2), (1, 2))]
    np.testing.assert_allclose(pair_centres, [[0, 0], [1, 1], [-1, 1]], atol=1e-14)


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 6))
def test_wheels_whose_axles_meet_in_a_point_are_consistent(seed, n):
    rng = np.random.default_rng(seed)
    centre = rng.uniform(-3, 3, 2)
    positions = rng.uniform(-1, 1, (n, 2))
    directions = centre - positions
    assume(np.linalg.norm(directions, axis=1).min() > 1e-2)  # a wheel on the centre has no axle direction to it
    y_axes = directions * rng.choice([-1.0, 1.0], (n, 1)) * rng.uniform(0.3, 2.0, (n, 1))
    result = instantaneous_center(positions, y_axes)
    assert result.consistent
    np.testing.assert_allclose(result.center, centre, atol=1e-8)
    # turn one axle away from the centre: three or more wheels now disagree (two lines still meet somewhere)
    c, s = np.cos(0.3), np.sin(0.3)
    y_axes[-1] = [[c, -s], [s, c]] @ y_axes[-1]
    assert instantaneous_center(positions, y_axes).consistent == (n == 2)


def test_parallel_axles():
    # a shared axle (differential drive, Fig. 3.6d): consistent, the centre somewhere on the axle line
    result = instantaneous_center([(0.0, 0.2), (0.0, -0.2)], [(0.0, 1.0), (0.0, 1.0)])
    assert result.consistent and abs(result.center[0]) < 1e-14
    # the four-wheeled cart (Fig. 3.6c): parallel distinct lines never meet
    cart = [(0.3, 0.2), (0.3, -0.2), (-0.3, 0.2), (-0.3, -0.2)]
    result = instantaneous_center(cart, [(0.0, 1.0)] * 4)
    assert not result.consistent and result.center is None and result.residual.shape == (6,)


def test_bad_input():
    with pytest.raises(kin.KinematicsError, match="at least 2"):
        instantaneous_center([(0.0, 0.0)], [(0.0, 1.0)])
    with pytest.raises(kin.KinematicsError, match="y_axes"):
        instantaneous_center([(0, 0), (1, 0)], [(0, 1)])
    with pytest.raises(kin.KinematicsError, match="non-zero"):
        instantaneous_center([(0, 0), (1, 0)], [(0, 1), (0, 0)])


def axle_crossing(p_i, y_i, p_j, y_j):
    """Where the axle lines p_i − s y_i and p_j − t y_j cross (Cramer's rule), an independent reference."""
    d, cross = np.subtract(p_i, p_j), y_i[0] * y_j[1] - y_i[1] * y_j[0]
    return np.asarray(p_i) - (d[0] * y_j[1] - d[1] * y_j[0]) / cross * np.asarray(y_i)


@pytest.mark.parametrize("scale", [1e-12, 1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e8])
def test_consistency_does_not_depend_on_the_scale_of_the_drawing(scale):
    """Fig. 3.7 drawn in any unit: the axle lines of (a) meet in one point and those of (b) do not."""
    P = np.array(POSITIONS) * scale
    for y_axes in (Y_AXES_A, Y_AXES_B):
        Y = np.array(y_axes, dtype=float)
        crossings = np.array([axle_crossing(P[i], Y[i], P[j], Y[j]) for i, j in ((0, 1), (0, 2), (1, 2))])
        meet = np.ptp(crossings, axis=0).max() <= 1e-12 * scale  # one common point, to rounding
        result = instantaneous_center(P, Y)
        assert result.consistent == meet, (scale, y_axes)
        if meet:
            np.testing.assert_allclose(result.center, crossings[0], atol=1e-12 * scale)
        else:
            assert result.center is None
            # Eq. 3.34's residual (−1/3, −1/3, 0, 2/3) in the drawing's unit
            np.testing.assert_allclose(result.residual, np.array([-1, -1, 0, 2]) / 3 * scale, atol=1e-14 * scale)


def test_short_and_long_axle_directions_are_directions():
    """y_axes need not be unit vectors (t scales with them): (1e-200, 0) is a direction, not zero."""
    rear, front, alpha = (0.0, 0.0), (1.2, 0.0), 0.3
    for size in (1e-200, 1e-100, 1.0, 1e100, 1e200):
        y = [(0.0, size), (-np.sin(alpha) * size, np.cos(alpha) * size)]
        result = instantaneous_center([rear, front], y)
        assert result.consistent
        np.testing.assert_allclose(result.center, axle_crossing(rear, (0.0, 1.0), front, np.array(y[1]) / size),
                                   rtol=1e-12)  # (0, b / tan α), Eqs. 3.44–3.45
