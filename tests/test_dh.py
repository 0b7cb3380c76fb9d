"""DH rows and tables against the chapter's equations (§3.7, Eqs. 3.159, 3.162, 3.163) and Craig's."""

import dataclasses

import numpy as np
import pytest

from kinematics import KinematicsError
from kinematics.dh import DHLink, DHTable, dh_transform

RNG_SEED = 37


def Rz(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def Rx(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def Tz(d):
    H = np.eye(4)
    H[2, 3] = d
    return H


def Tx(a):
    H = np.eye(4)
    H[0, 3] = a
    return H


def eq_3_162(a, alpha, d, theta):
    """Eq. 3.162, the product written out."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1.0]]
    )


def random_rows(rng, n):
    return rng.uniform(-1, 1, n), rng.uniform(-np.pi, np.pi, n), rng.uniform(-1, 1, n), rng.uniform(-np.pi, np.pi, n)


def test_standard_row_is_eq_3_162_and_its_four_factors():
    rng = np.random.default_rng(RNG_SEED)
    for a, alpha, d, theta in zip(*random_rows(rng, 200), strict=True):
        H = dh_transform(a, alpha, d, theta)
        np.testing.assert_allclose(H, eq_3_162(a, alpha, d, theta), rtol=0, atol=1e-15)
        np.testing.assert_allclose(H, Rz(theta) @ Tz(d) @ Tx(a) @ Rx(alpha), rtol=0, atol=1e-15)


def test_modified_row_is_craigs_four_factors():
    rng = np.random.default_rng(RNG_SEED + 1)
    for a, alpha, d, theta in zip(*random_rows(rng, 200), strict=True):
        H = dh_transform(a, alpha, d, theta, convention="modified")
        np.testing.assert_allclose(H, Rx(alpha) @ Tx(a) @ Rz(theta) @ Tz(d), rtol=0, atol=1e-15)


def test_dh_transform_batch_matches_single_rows():
    rng = np.random.default_rng(RNG_SEED + 2)
    rows = random_rows(rng, 50)
    for convention in ("standard", "modified"):
        batch = dh_transform(*rows, convention=convention)
        single = np.array([dh_transform(*row, convention=convention) for row in zip(*rows, strict=True)])
        assert batch.shape == (50, 4, 4)
        np.testing.assert_array_equal(batch, single)
    # scalars broadcast against arrays
    np.testing.assert_array_equal(dh_transform(0.3, 0.2, 0.1, rows[3])[7], dh_transform(0.3, 0.2, 0.1, rows[3][7]))


def test_planar_2r_product_is_eq_3_163():
    rng = np.random.default_rng(RNG_SEED + 3)
    a1, a2 = 0.7, 0.4
    arm = DHTable([DHLink(a1, 0, 0, 0), DHLink(a2, 0, 0, 0)])
    Q = rng.uniform(-2 * np.pi, 2 * np.pi, (300, 2))
    t1, t12 = Q[:, 0], Q[:, 0] + Q[:, 1]
    c1, s1, c12, s12 = np.cos(t1), np.sin(t1), np.cos(t12), np.sin(t12)
    expected = np.zeros((300, 4, 4))
    expected[:, 0] = np.stack([c12, -s12, 0 * c1, a1 * c1 + a2 * c12], axis=-1)
    expected[:, 1] = np.stack([s12, c12, 0 * c1, a1 * s1 + a2 * s12], axis=-1)
    expected[:, 2, 2] = expected[:, 3, 3] = 1.0
    np.testing.assert_allclose(arm.fk(Q), expected, rtol=0, atol=1e-15)


def mixed_table(convention, rng):
    links = [
        DHLink(0.1, np.pi / 2, 0.3, 0.2, offset=0.1, lower=-2, upper=2),
        DHLink(0.4, -0.3, 0.05, -0.4, joint="prismatic", offset=0.02, lower=0.0, upper=0.5),
        DHLink(0.2, 0.7, 0.1, 0.3, joint="fixed"),
        DHLink(0.0, -np.pi / 2, 0.2, 0.0, offset=-0.5),
    ]
    base = Rz(0.3) @ Tx(0.5) @ Rx(-0.2) @ Tz(0.1)
    tool = Rx(1.1) @ Tz(0.12) @ Tx(-0.03)
    return DHTable(links, convention=convention, base=base, tool=tool), base, tool


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_fk_is_base_times_rows_times_tool_with_offsets(convention):
    rng = np.random.default_rng(RNG_SEED + 4)
    table, base, tool = mixed_table(convention, rng)
    assert table.dof == 3 and table.joint_names == ("joint1", "joint2", "joint3")
    Q = rng.uniform(-1, 1, (40, 3))
    for q in Q:
        rows = [
            (0.1, np.pi / 2, 0.3, 0.2 + 0.1 + q[0]),  # revolute: θ = theta + offset + q
            (0.4, -0.3, 0.05 + 0.02 + q[1], -0.4),  # prismatic: d = d + offset + q
            (0.2, 0.7, 0.1, 0.3),  # fixed
            (0.0, -np.pi / 2, 0.2, -0.5 + q[2]),
        ]
        factors = [dh_transform(*row, convention=convention) for row in rows]
        expected = base @ factors[0] @ factors[1] @ factors[2] @ factors[3] @ tool
        np.testing.assert_allclose(table.fk(q), expected, rtol=0, atol=1e-14)
        frames = table.frames(q)
        assert len(frames) == 5
        np.testing.assert_array_equal(frames[0], base)
        np.testing.assert_allclose(frames[2], base @ factors[0] @ factors[1], rtol=0, atol=1e-14)
    # batches give the rows of the single evaluations
    np.testing.assert_allclose(table.fk(Q), np.array([table.fk(q) for q in Q]), rtol=0, atol=1e-15)
    batch_frames = table.frames(Q)
    assert [F.shape for F in batch_frames] == [(40, 4, 4)] * 5


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_a_revolute_joint_turns_the_distal_frames_about_its_axis(convention):
    """Joint k turns everything beyond it about z_{k-1} (standard) or z_k (modified), Eq. 3.162."""
    rng = np.random.default_rng(RNG_SEED + 5)
    table = DHTable([DHLink(*row) for row in zip(*random_rows(rng, 5), strict=True)], convention=convention)
    for _ in range(20):
        q, delta = rng.uniform(-np.pi, np.pi, 5), rng.uniform(-1, 1)
        k = int(rng.integers(5))
        moved = q.copy()
        moved[k] += delta
        F, G = table.frames(q), table.frames(moved)
        A = F[k] if convention == "standard" else F[k + 1]  # the frame whose z is joint k+1's axis
        turn = A @ Rz(delta) @ np.linalg.inv(A)
        for j in range(k + 1, 6):
            np.testing.assert_allclose(G[j], turn @ F[j], rtol=0, atol=1e-13)


def test_a_prismatic_joint_slides_the_distal_frames_along_its_axis():
    rng = np.random.default_rng(RNG_SEED + 6)
    links = [DHLink(0.0, -np.pi / 2, 0.412, 0.0), DHLink(0.0, np.pi / 2, 0.154, 0.0),
             DHLink(0.0, 0.0, 0.0, -np.pi / 2, joint="prismatic"), DHLink(0.0, -np.pi / 2, 0.0, 0.0)]
    table = DHTable(links)
    for _ in range(20):
        q, delta = rng.uniform(-1, 1, 4), rng.uniform(-0.3, 0.3)
        moved = q + np.array([0, 0, delta, 0])
        F, G = table.frames(q), table.frames(moved)
        for j in (3, 4):
            np.testing.assert_allclose(G[j][:3, :3], F[j][:3, :3], rtol=0, atol=1e-14)
            np.testing.assert_allclose(G[j][:3, 3] - F[j][:3, 3], delta * F[2][:3, 2], rtol=0, atol=1e-14)


def test_names_limits_and_end_effector():
    table = DHTable(
        [DHLink(0, 0, 0, 0, name="pan", lower=-1, upper=1), DHLink(0, 0, 0.1, 0, joint="fixed"),
         DHLink(0, 0, 0, 0, joint="prismatic", lower=0.0), DHLink(0, 0, 0, 0)],
        name="arm-2.v1",
    )
    assert table.joint_names == ("pan", "joint2", "joint3")
    np.testing.assert_array_equal(table.lower, [-1, 0, -np.inf])
    np.testing.assert_array_equal(table.upper, [1, np.inf, np.inf])
    assert table.ee_frame == "frame_4"
    assert DHTable([DHLink(0, 0, 0, 0)], tool=np.eye(4)).ee_frame == "tool"


def test_link_is_frozen_and_table_hands_out_copies():
    link = DHLink(1, 0, 0, 0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        link.a = 2.0
    assert isinstance(link.a, float)
    table = DHTable([link], base=Tz(0.5), tool=Tx(0.1))
    table.base[0, 3] = 99.0
    table.tool[0, 3] = 99.0
    np.testing.assert_allclose(table.fk([0.0])[:3, 3], [1.1, 0, 0.5])


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"a": np.nan, "alpha": 0, "d": 0, "theta": 0}, ["a", "finite", "nan"]),
        ({"a": "0.5", "alpha": 0, "d": 0, "theta": 0}, ["a", "real number", "str"]),
        ({"a": 0, "alpha": True, "d": 0, "theta": 0}, ["alpha", "real number", "bool"]),
        ({"a": 0, "alpha": 0, "d": np.inf, "theta": 0}, ["d", "finite", "inf"]),
        ({"a": 0, "alpha": 0, "d": 0, "theta": [1, 2]}, ["theta", "real number"]),
        ({"a": 0, "alpha": 0, "d": 0, "theta": 0, "joint": "spherical"},
         ["joint", "revolute, prismatic, fixed", "spherical"]),
        ({"a": 0, "alpha": 0, "d": 0, "theta": 0, "lower": 1, "upper": -1}, ["lower", "upper", "1.0", "-1.0"]),
        ({"a": 0, "alpha": 0, "d": 0, "theta": 0, "lower": np.nan}, ["lower", "finite"]),
        ({"a": 0, "alpha": 0, "d": 0, "theta": 0, "joint": "fixed", "lower": 0}, ["fixed", "lower"]),
        ({"a": 0, "alpha": 0, "d": 0, "theta": 0, "joint": "fixed", "offset": 0.1}, ["fixed", "offset", "0.1"]),
        ({"a": 0, "alpha": 0, "d": 0, "theta": 0, "name": "has space"}, ["name", "'has space'"]),
        ({"a": 0, "alpha": 0, "d": 0, "theta": 0, "name": ""}, ["name", "''"]),
    ],
)
def test_bad_links_are_rejected(kwargs, words):
    with pytest.raises(KinematicsError) as info:
        DHLink(**kwargs)
    for word in words:
        assert word in str(info.value)


@pytest.mark.parametrize(
    "args, kwargs, words",
    [
        (([],), {}, ["links", "at least one"]),
        ((5,), {}, ["links", "sequence", "int"]),
        (([DHLink(0, 0, 0, 0), (0, 0, 0, 0)],), {}, ["links[1]", "DHLink", "tuple"]),
        (([DHLink(0, 0, 0, 0)],), {"convention": "craig"}, ["convention", "standard, modified", "craig"]),
        (([DHLink(0, 0, 0, 0)],), {"name": "my robot"}, ["name", "'my robot'"]),
        (([DHLink(0, 0, 0, 0)],), {"base": np.eye(3)}, ["base", "4×4", "(3, 3)"]),
        (([DHLink(0, 0, 0, 0)],), {"tool": np.diag([2.0, 2.0, 2.0, 1.0])}, ["tool", "rotation"]),
        (([DHLink(0, 0, 0, 0)],), {"base": np.full((4, 4), np.nan)}, ["base", "finite"]),
        (([DHLink(0, 0, 0, 0, name="j"), DHLink(0, 0, 0, 0, name="j")],), {}, ["links[1]", "'j'", "twice"]),
        (([DHLink(0, 0, 0, 0, name="frame_1")],), {}, ["links[0]", "'frame_1'", "reserved"]),
        (([DHLink(0, 0, 0, 0), DHLink(0, 0, 0, 0, name="joint1")],), {}, ["'joint1'", "default"]),
    ],
)
def test_bad_tables_are_rejected(args, kwargs, words):
    with pytest.raises(KinematicsError) as info:
        DHTable(*args, **kwargs)
    for word in words:
        assert word in str(info.value)


def test_bad_q_names_q_and_dof():
    table = DHTable([DHLink(0, 0, 0, 0), DHLink(0, 0, 0, 0, joint="fixed"), DHLink(1, 0, 0, 0)])
    for q in ([0.0, 0.0, 0.0], 0.0, np.zeros((2, 3, 2))):
        with pytest.raises(KinematicsError, match=r"q .*dof = 2.*got shape"):
            table.fk(q)
    with pytest.raises(KinematicsError, match="q must be finite"):
        table.frames([0.0, np.nan])
    with pytest.raises(KinematicsError, match="q must be a numeric array"):
        table.fk(["a", "b"])


def test_bad_dh_transform_arguments():
    with pytest.raises(KinematicsError, match="convention must be one of standard, modified; got 'dh'"):
        dh_transform(0, 0, 0, 0, convention="dh")
    with pytest.raises(KinematicsError, match="theta must be finite"):
        dh_transform(0, 0, 0, np.nan)
    with pytest.raises(KinematicsError, match="matching batch sizes"):
        dh_transform(np.zeros(3), 0, 0, np.zeros(4))
