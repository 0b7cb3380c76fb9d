"""``wrap_angle``: the one rule for angles in (−π, π], checked against exact rational arithmetic."""

import math
from fractions import Fraction

import numpy as np
import pytest

import kinematics as kin

TWO_PI = Fraction(2 * math.pi)  # the double nearest 2π, exactly


def exact_wrap(x: float) -> float:
    """x − n·(2π as a double) in (−π, π], computed in exact rational arithmetic, then rounded once."""
    r = Fraction(x) % TWO_PI  # in [0, 2π)
    if r > TWO_PI / 2:
        r -= TWO_PI
    return float(r)


EDGES = [np.pi, -np.pi, np.nextafter(np.pi, 4), np.nextafter(np.pi, 0), np.nextafter(-np.pi, -4),
         np.nextafter(-np.pi, 0), 3 * np.pi, -3 * np.pi, 2 * np.pi, -2 * np.pi, 0.0, -0.0, 1e-300, 7.0, -7.0, 1e6, -1e6]


def test_pi_stays_pi_and_just_past_it_comes_round_to_minus_pi():
    assert kin.wrap_angle(np.pi) == np.pi
    assert kin.wrap_angle(-np.pi) == np.pi
    just_past = kin.wrap_angle(np.nextafter(np.pi, 4))
    assert -np.pi < just_past < -np.pi + 1e-15
    assert just_past == exact_wrap(np.nextafter(np.pi, 4))
    assert kin.mobile.wrap_angle(np.nextafter(np.pi, 4)) == just_past  # the same function


@pytest.mark.parametrize("x", EDGES)
def test_edges_match_exact_arithmetic(x):
    assert kin.wrap_angle(x) == exact_wrap(x)
    assert kin.wrap_angle(np.array([x]))[0] == exact_wrap(x)


def test_random_angles_match_exact_arithmetic_and_keep_the_shape():
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(-50, 50, 400), np.pi * rng.integers(-9, 10, 100) + rng.normal(0, 1e-15, 100)])
    wrapped = kin.wrap_angle(x.reshape(10, 50))
    assert wrapped.shape == (10, 50)
    np.testing.assert_array_equal(wrapped.ravel(), [exact_wrap(v) for v in x])
    assert np.all((wrapped > -np.pi) & (wrapped <= np.pi))
    assert isinstance(kin.wrap_angle(1.0), float)


@pytest.mark.parametrize("bad", [np.nan, np.inf, "a", [1.0, np.nan], None])
def test_bad_angles_are_named(bad):
    with pytest.raises(kin.KinematicsError, match="theta"):
        kin.wrap_angle(bad)
