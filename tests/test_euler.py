"""Euler angles in all 12 orders, current and fixed frame (chapter §3.3.2).

Contract: ``frame="current"`` is ``R = R_a(α) R_b(β) R_c(γ)`` (intrinsic, scipy's uppercase
sequences), ``frame="fixed"`` is ``R = R_c(γ) R_b(β) R_a(α)`` (extrinsic, scipy's lowercase).
References: explicit products of ``rot_x/rot_y/rot_z`` (themselves pinned to Eqs. 3.55–3.57 in
test_rotations.py), Eq. 3.79 written out, scipy, and Pinocchio's roll-pitch-yaw.
"""

import warnings

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import kinematics as kin
from kinematics.spatial.euler import LOCK_TOL

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"]
FRAMES = ["current", "fixed"]
CASES = [(o, f) for o in ORDERS for f in FRAMES]
ELEMENTARY = {"X": kin.rot_x, "Y": kin.rot_y, "Z": kin.rot_z}


def explicit(angles, order, frame):
    """The contract's product of elementary rotations, for angles of shape (3,) or (N, 3)."""
    angles = np.asarray(angles, float)
    Ra, Rb, Rc = (ELEMENTARY[axis](angles[..., i]) for i, axis in enumerate(order))
    return Ra @ Rb @ Rc if frame == "current" else Rc @ Rb @ Ra


def proper(order):
    return order[0] == order[2]


def lock_angles(order):
    return (0.0, np.pi) if proper(order) else (np.pi / 2, -np.pi / 2)


def wrapped_difference(a, b):
    return np.abs(np.pi - np.mod(np.pi - (a - b), 2 * np.pi))


def quietly(R, order, frame, **kw):
    """matrix_to_euler and whether it warned GimbalLockWarning."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        E = kin.matrix_to_euler(R, order, frame, **kw)
    locks = [w for w in caught if issubclass(w.category, kin.GimbalLockWarning)]
    assert len(caught) == len(locks), [str(w.message) for w in caught]
    return E, bool(locks)


def no_warning(R, order, frame, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return kin.matrix_to_euler(R, order, frame, **kw)


def random_rotations(n, seed):
    return Rotation.random(n, random_state=np.random.default_rng(seed)).as_matrix()


def check_ranges(E, order):
    assert np.all(-np.pi < E) and np.all(np.pi >= E)
    beta = E[..., 1]
    if proper(order):
        assert np.all(beta >= 0.0) and np.all(beta <= np.pi)
    else:
        assert np.all(beta >= -np.pi / 2) and np.all(beta <= np.pi / 2)


# --- angles -> matrix ---------------------------------------------------------------------------


@pytest.mark.parametrize("order, frame", CASES)
def test_euler_to_matrix_is_the_product_of_elementary_rotations(order, frame):
    A = np.random.default_rng(1).uniform(-2 * np.pi, 2 * np.pi, (300, 3))
    R = kin.euler_to_matrix(A, order, frame)
    assert R.shape == (300, 3, 3)
    np.testing.assert_allclose(R, explicit(A, order, frame), atol=1e-14)
    for a in A[:5]:
        np.testing.assert_allclose(kin.euler_to_matrix(a, order, frame), explicit(a, order, frame), atol=1e-14)


@pytest.mark.parametrize("order", ORDERS)
def test_fixed_frame_is_current_frame_with_order_and_angles_reversed(order):
    A = np.random.default_rng(2).uniform(-np.pi, np.pi, (100, 3))
    np.testing.assert_allclose(
        kin.euler_to_matrix(A, order, "fixed"), kin.euler_to_matrix(A[:, ::-1], order[::-1], "current"), atol=1e-14
    )


def test_default_is_zyx_current():
    a = [0.3, -0.4, 1.2]
    np.testing.assert_allclose(kin.euler_to_matrix(a), explicit(a, "ZYX", "current"), atol=1e-15)
    R = explicit(a, "ZYX", "current")
    np.testing.assert_allclose(kin.matrix_to_euler(R), a, atol=1e-14)


def eq_3_79(alpha, beta, gamma):
    ca, sa, cb, sb, cg, sg = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta), np.cos(gamma), np.sin(gamma)
    return np.array(
        [
            [ca * cb, ca * sb * sg - sa * cg, ca * sb * cg + sa * sg],
            [sa * cb, sa * sb * sg + ca * cg, sa * sb * cg - ca * sg],
            [-sb, cb * sg, cb * cg],
        ]
    )


def test_zyx_current_matches_eq_3_79():
    for a in np.random.default_rng(3).uniform(-np.pi, np.pi, (200, 3)):
        np.testing.assert_allclose(kin.euler_to_matrix(a, "ZYX", "current"), eq_3_79(*a), atol=1e-15)


@pytest.mark.parametrize("order, frame", CASES)
def test_euler_to_matrix_matches_scipy(order, frame):
    A = np.random.default_rng(4).uniform(-np.pi, np.pi, (2000, 3))
    seq = order if frame == "current" else order.lower()
    np.testing.assert_allclose(kin.euler_to_matrix(A, order, frame), Rotation.from_euler(seq, A).as_matrix(),
                               atol=1e-14)


def test_euler_to_matrix_matches_pinocchio_rpy():
    # Pinocchio: R = Rz(yaw) Ry(pitch) Rx(roll) = ZYX current (yaw, pitch, roll) = XYZ fixed (roll, pitch, yaw)
    for r, p, y in np.random.default_rng(5).uniform(-np.pi, np.pi, (1000, 3)):
        R_pin = pin.rpy.rpyToMatrix(r, p, y)
        np.testing.assert_allclose(kin.euler_to_matrix([y, p, r], "ZYX", "current"), R_pin, atol=1e-14)
        np.testing.assert_allclose(kin.euler_to_matrix([r, p, y], "XYZ", "fixed"), R_pin, atol=1e-14)


# --- matrix -> angles ---------------------------------------------------------------------------


@pytest.mark.parametrize("order, frame", CASES)
def test_matrix_to_euler_matches_scipy_away_from_lock(order, frame):
    R = random_rotations(3000, 6)
    seq = order if frame == "current" else order.lower()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scipy's own gimbal-lock warning
        expected = Rotation.from_matrix(R).as_euler(seq)
    beta = expected[:, 1]
    away = (np.abs(np.sin(beta)) if proper(order) else np.abs(np.cos(beta))) > 1e-3
    assert away.sum() > 2900
    E = no_warning(R[away], order, frame)
    assert E.shape == (away.sum(), 3)
    assert wrapped_difference(E, expected[away]).max() < 1e-9


def test_matrix_to_euler_matches_pinocchio_rpy():
    for R in random_rotations(1000, 7):
        rpy = pin.rpy.matrixToRpy(R)
        assert wrapped_difference(kin.matrix_to_euler(R, "ZYX", "current"), rpy[::-1]).max() < 1e-10
        assert wrapped_difference(kin.matrix_to_euler(R, "XYZ", "fixed"), rpy).max() < 1e-10


@pytest.mark.parametrize("order, frame", CASES)
def test_round_trip_reproduces_random_rotations(order, frame):
    R = random_rotations(3000, 8)
    E, locked = quietly(R, order, frame)
    assert not locked
    check_ranges(E, order)
    np.testing.assert_allclose(kin.euler_to_matrix(E, order, frame), R, atol=1e-12)


@pytest.mark.parametrize("order, frame", CASES)
def test_round_trip_recovers_angles_inside_the_returned_ranges(order, frame):
    rng = np.random.default_rng(9)
    A = rng.uniform(-np.pi, np.pi, (500, 3))
    A[:, 1] = rng.uniform(0.05, np.pi - 0.05, 500) if proper(order) else rng.uniform(-1.5, 1.5, 500)
    E = no_warning(kin.euler_to_matrix(A, order, frame), order, frame)
    assert wrapped_difference(E, A).max() < 1e-12


@pytest.mark.parametrize("order, frame", CASES)
def test_round_trip_near_lock_reproduces_the_matrix_without_warning(order, frame):
    rng = np.random.default_rng(10)
    for lock in lock_angles(order):
        for offset in (1e-3, 1e-6, 1e-9, -1e-9, 3e-10, -3e-10):
            A = rng.uniform(-np.pi, np.pi, (50, 3))
            A[:, 1] = lock + offset
            R = kin.euler_to_matrix(A, order, frame)
            E = no_warning(R, order, frame)  # the default lock_tol is 1e-10
            check_ranges(E, order)
            np.testing.assert_allclose(kin.euler_to_matrix(E, order, frame), R, atol=1e-12)


@pytest.mark.parametrize("order, frame", CASES)
def test_exact_gimbal_lock_warns_zeroes_the_third_angle_and_reproduces_the_matrix(order, frame):
    rng = np.random.default_rng(11)
    for lock in lock_angles(order):
        for alpha, gamma in rng.uniform(-np.pi, np.pi, (20, 2)):
            R = kin.euler_to_matrix([alpha, lock, gamma], order, frame)
            with pytest.warns(kin.GimbalLockWarning):
                E = kin.matrix_to_euler(R, order, frame)
            assert E[2] == 0.0
            check_ranges(E, order)
            assert abs(E[1] - lock) < 1e-12
            np.testing.assert_allclose(kin.euler_to_matrix(E, order, frame), R, atol=1e-12)


@pytest.mark.parametrize("order, frame", CASES)
def test_integer_rotations_at_lock(order, frame):
    # the 24 rotations of a cube are exact; every order meets some of them at its lock
    cube = Rotation.create_group("O").as_matrix().round()
    E, _ = quietly(cube, order, frame)
    check_ranges(E, order)
    np.testing.assert_allclose(kin.euler_to_matrix(E, order, frame), cube, atol=1e-15)
    beta = E[:, 1]
    at_lock = np.isclose(np.abs(np.sin(beta)) if proper(order) else np.abs(np.cos(beta)), 0.0, atol=1e-15)
    assert at_lock.any()
    for R, e in zip(cube[at_lock], E[at_lock], strict=True):
        with pytest.warns(kin.GimbalLockWarning):
            single = kin.matrix_to_euler(R, order, frame)
        np.testing.assert_allclose(single, e, atol=0)
        assert e[2] == 0.0


@pytest.mark.parametrize("order, frame", CASES)
def test_inside_the_lock_band_the_matrix_is_reproduced_to_the_band(order, frame):
    # |cos β| (or |sin β|) at most lock_tol: declared locked, γ = 0; the leftover error is O(lock_tol)
    rng = np.random.default_rng(12)
    A = rng.uniform(-np.pi, np.pi, (50, 3))
    A[:, 1] = lock_angles(order)[0] + 3e-11
    R = kin.euler_to_matrix(A, order, frame)
    with pytest.warns(kin.GimbalLockWarning):
        E = kin.matrix_to_euler(R, order, frame)
    assert np.all(E[:, 2] == 0.0)
    np.testing.assert_allclose(kin.euler_to_matrix(E, order, frame), R, atol=3 * LOCK_TOL)


def test_lock_tol_keyword():
    R = kin.euler_to_matrix([0.4, np.pi / 2 - 1e-9, -0.7], "ZYX", "current")
    no_warning(R, "ZYX", "current")
    with pytest.warns(kin.GimbalLockWarning):
        E = kin.matrix_to_euler(R, "ZYX", "current", lock_tol=1e-6)
    assert E[2] == 0.0
    np.testing.assert_allclose(kin.euler_to_matrix(E, "ZYX", "current"), R, atol=3e-9)
    for bad in (0.0, -1e-3, np.nan, "big"):
        with pytest.raises(kin.KinematicsError):
            kin.matrix_to_euler(R, "ZYX", "current", lock_tol=bad)


def test_eq_3_82_only_alpha_minus_gamma_matters_at_beta_pi_over_2():
    rng = np.random.default_rng(13)
    for alpha, gamma, shift in rng.uniform(-np.pi, np.pi, (100, 3)):
        d = alpha - gamma
        eq_3_82 = [[0.0, -np.sin(d), np.cos(d)], [0.0, np.cos(d), np.sin(d)], [-1.0, 0.0, 0.0]]
        R = kin.euler_to_matrix([alpha, np.pi / 2, gamma], "ZYX", "current")
        np.testing.assert_allclose(R, eq_3_82, atol=1e-15)
        np.testing.assert_allclose(kin.euler_to_matrix([alpha + shift, np.pi / 2, gamma + shift]), R, atol=1e-14)
        # the first column and last row never change (Eq. 3.82)
        np.testing.assert_allclose(R[:, 0], [0, 0, -1], atol=1e-15)
        np.testing.assert_allclose(R[2], [-1, 0, 0], atol=1e-15)


def test_second_tait_bryan_singularity_at_three_half_pi():
    # the chapter's β = 3π/2 is the same matrix as β = −π/2
    R = kin.euler_to_matrix([0.3, 1.5 * np.pi, 1.1], "XZY", "fixed")
    with pytest.warns(kin.GimbalLockWarning):
        E = kin.matrix_to_euler(R, "XZY", "fixed")
    assert E[1] == pytest.approx(-np.pi / 2, abs=1e-7)
    np.testing.assert_allclose(kin.euler_to_matrix(E, "XZY", "fixed"), R, atol=1e-12)


# --- batches and errors -------------------------------------------------------------------------


@pytest.mark.parametrize("order, frame", CASES)
def test_batch_results_equal_single_results(order, frame):
    rng = np.random.default_rng(14)
    A = rng.uniform(-np.pi, np.pi, (6, 3))
    A[2, 1] = lock_angles(order)[0]  # one locked matrix in the batch
    R = kin.euler_to_matrix(A, order, frame)
    assert R.shape == (6, 3, 3)
    E, locked = quietly(R, order, frame)
    assert locked and E.shape == (6, 3)
    singles = np.array([quietly(Ri, order, frame)[0] for Ri in R])
    np.testing.assert_allclose(E, singles, atol=0)
    np.testing.assert_allclose(kin.euler_to_matrix(E, order, frame), R, atol=1e-12)
    assert kin.euler_to_matrix(np.empty((0, 3)), order, frame).shape == (0, 3, 3)


@pytest.mark.parametrize("bad", ["xyz", "XXY", "XY", "XYZX", "ABC", "", None, 3])
def test_bad_order_raises_listing_the_valid_orders(bad):
    for call in (lambda: kin.euler_to_matrix([0, 0, 0], bad), lambda: kin.matrix_to_euler(np.eye(3), bad)):
        with pytest.raises(kin.KinematicsError) as info:
            call()
        message = str(info.value)
        assert "order" in message and all(o in message for o in ORDERS)


@pytest.mark.parametrize("bad", ["body", "Current", "intrinsic", "", None])
def test_bad_frame_raises_listing_the_valid_frames(bad):
    for call in (
        lambda: kin.euler_to_matrix([0, 0, 0], "ZYX", bad),
        lambda: kin.matrix_to_euler(np.eye(3), "ZYX", bad),
    ):
        with pytest.raises(kin.KinematicsError) as info:
            call()
        message = str(info.value)
        assert "frame" in message and "current" in message and "fixed" in message


@pytest.mark.parametrize("bad", [[0.0, 0.0], [0.0, np.nan, 0.0], [[0.0, 0.0, 0.0, 0.0]], "abc"])
def test_bad_angles_raise(bad):
    with pytest.raises(kin.KinematicsError):
        kin.euler_to_matrix(bad)


@pytest.mark.parametrize("bad", [np.diag([1.0, 1.0, -1.0]), 1.01 * np.eye(3), np.eye(4), np.full((3, 3), np.nan)])
def test_matrix_to_euler_rejects_non_rotations(bad):
    with pytest.raises(kin.KinematicsError):
        kin.matrix_to_euler(bad)


# --- property test ------------------------------------------------------------------------------

angle = st.floats(-np.pi, np.pi, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(
    order=st.sampled_from(ORDERS),
    frame=st.sampled_from(FRAMES),
    alpha=angle,
    beta=angle,
    gamma=angle,
)
def test_property_round_trip(order, frame, alpha, beta, gamma):
    R = kin.euler_to_matrix([alpha, beta, gamma], order, frame)
    E, locked = quietly(R, order, frame)
    check_ranges(E, order)
    if locked:
        assert E[2] == 0.0
    tol = 3 * LOCK_TOL if locked else 1e-12
    np.testing.assert_allclose(kin.euler_to_matrix(E, order, frame), R, atol=tol)


@pytest.mark.parametrize("frame", ["current", "fixed"])
def test_degrees_are_taken_and_given_as_scipy_does(frame):
    rng = np.random.default_rng(3)
    for order in ORDERS:
        deg = rng.uniform(-80.0, 80.0, size=(5, 3)) + np.array([0.0, 0.0 if order[0] != order[2] else 90.0, 0.0])
        R = kin.euler_to_matrix(deg, order, frame, degrees=True)
        np.testing.assert_allclose(R, kin.euler_to_matrix(np.radians(deg), order, frame), atol=1e-15)
        seq = order if frame == "current" else order.lower()  # scipy: upper case intrinsic, lower extrinsic
        np.testing.assert_allclose(R, Rotation.from_euler(seq, deg, degrees=True).as_matrix(), atol=1e-12)
        np.testing.assert_allclose(kin.matrix_to_euler(R, order, frame, degrees=True), deg, atol=1e-9)
    for bad in (1, "yes", None):
        with pytest.raises(kin.KinematicsError, match="degrees must be True or False"):
            kin.euler_to_matrix([0.1, 0.2, 0.3], degrees=bad)
        with pytest.raises(kin.KinematicsError, match="degrees must be True or False"):
            kin.matrix_to_euler(np.eye(3), degrees=bad)
