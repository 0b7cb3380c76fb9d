"""The command line on the inputs of issue 18: robots without joints and long chains for ``check``, an ASCII-only
stdout, DH names with ``--``. Every case ends with status 0, 1 or 2 and no traceback. Numbers are checked against
the chapter's planar-arm equation (Eq. 3.221) and by loading what was written.
"""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import kinematics as kin
from kinematics.cli import main
from kinematics.crosscheck import YOURDFPY_MAX_DEPTH

ROOT = Path(__file__).resolve().parent.parent


def cli(capsys, *args):
    try:
        status = main([str(a) for a in args])
    except SystemExit as exit:
        status = exit.code
    out, err = capsys.readouterr()
    return status, out, err


def chain(n: int) -> str:
    """A chain of n fixed joints, 1 cm each along x, then one revolute joint about z."""
    links = "".join(f'<link name="l{i}"/>' for i in range(n + 2))
    joints = "".join(f'<joint name="j{i}" type="fixed"><parent link="l{i}"/><child link="l{i + 1}"/>'
                     '<origin xyz="0.01 0 0"/></joint>' for i in range(n))
    joints += (f'<joint name="hinge" type="revolute"><parent link="l{n}"/><child link="l{n + 1}"/>'
               '<origin xyz="0.01 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
               "</joint>")
    return f'<robot name="chain">{links}{joints}</robot>'


def test_check_on_a_robot_without_joints_compares_the_poses_and_passes(capsys, tmp_path):
    """It used to end in numpy's "zero-size array to reduction operation maximum" traceback."""
    path = tmp_path / "lonely.urdf"
    path.write_text('<robot name="lonely"><link name="a"/><link name="b"/><joint name="j" type="fixed">'
                    '<parent link="a"/><child link="b"/><origin xyz="0 0 1"/></joint></robot>')
    status, out, err = cli(capsys, "check", path, "--samples", 3)
    assert status == 0 and "Traceback" not in err, err
    assert "lonely: 0 degrees of freedom" in out and "FK vs yourdfpy" in out and "MISMATCH" not in out


def test_check_on_a_long_chain_skips_yourdfpy_with_the_reason_and_checks_the_rest(capsys, tmp_path):
    """500 fixed joints took yourdfpy 14.5 s a sample (its multi_dot ordering is cubic in the chain), 1,000 raised
    RecursionError; the other rows still compare Pinocchio's Jacobian with Eq. 3.217 and finite differences (which
    failed for one degree of freedom, where Pinocchio gives the Jacobian as a (6,) vector)."""
    path = tmp_path / "long.urdf"
    path.write_text(chain(500))
    status, out, err = cli(capsys, "check", path, "--samples", 4)
    assert status == 0, err
    assert "FK vs yourdfpy  " in out and "skipped: l501 is 501 joints deep" in out
    assert f"(limit {YOURDFPY_MAX_DEPTH})" in out
    assert out.count(" ok") == 3
    robot = kin.load(str(path))
    q = np.array([0.3])  # a revolute joint at the tip of a straight chain: J's linear part is ω × (p_end - p_joint)
    np.testing.assert_allclose(robot.jacobian(q), [[0.0], [0.0], [0.0], [0.0], [0.0], [1.0]], atol=1e-12)


def test_check_below_the_depth_limit_still_compares_with_yourdfpy(capsys, tmp_path):
    path = tmp_path / "short.urdf"
    path.write_text(chain(YOURDFPY_MAX_DEPTH - 1))
    status, out, _ = cli(capsys, "check", path, "--samples", 2)
    assert status == 0 and "skipped" not in out and out.count(" ok") == 4


@pytest.mark.parametrize("encoding", ["ascii", "latin-1"])
def test_help_and_tables_print_on_a_stdout_that_cannot_encode_the_symbols(encoding):
    """``PYTHONIOENCODING=ascii`` made --help (×) and jacobian (ω) end in UnicodeEncodeError."""
    env = {**os.environ, "PYTHONIOENCODING": encoding}
    help_run = subprocess.run([sys.executable, "-m", "kinematics.cli", "--help"], capture_output=True, env=env,
                              cwd=ROOT, timeout=120)
    assert help_run.returncode == 0, help_run.stderr.decode(errors="replace")[-1500:]
    assert "dof, rows vx vy vz wx wy wz" in help_run.stdout.decode(encoding)  # × is Latin-1, ω is not
    run = subprocess.run([sys.executable, "-m", "kinematics.cli", "jacobian", "robots/planar_2r.toml", "--q", "0.3",
                          "0.2"], capture_output=True, env=env, cwd=ROOT, timeout=120)
    assert run.returncode == 0 and b"Traceback" not in run.stderr, run.stderr.decode(errors="replace")[-1500:]
    rows = {line.split()[0]: [float(v) for v in line.split()[1:]] for line in run.stdout.decode(encoding).splitlines()
            if line.split() and line.split()[0] in ("vx", "vy", "wz")}
    s1, c1, s12, c12 = np.sin(0.3), np.cos(0.3), np.sin(0.5), np.cos(0.5)  # Eq. 3.221 with l1 = l2 = 0.5 m
    np.testing.assert_allclose(rows["vx"], [-0.5 * s1 - 0.5 * s12, -0.5 * s12], atol=1e-6)
    np.testing.assert_allclose(rows["vy"], [0.5 * c1 + 0.5 * c12, 0.5 * c12], atol=1e-6)
    assert rows["wz"] == [1.0, 1.0]


def test_a_dh_name_with_a_double_hyphen_writes_a_urdf_that_loads(capsys, tmp_path):
    """``--`` may not appear inside an XML comment; the header comment names the table."""
    description = tmp_path / "arm.toml"
    description.write_text('kind = "dh"\nname = "arm--v2"\nconvention = "standard"\n'
                           "[[links]]\na = 0.5\nalpha = 0.0\nd = 0.0\ntheta = 0.0\n")
    status, _, err = cli(capsys, "urdf", description, "-o", tmp_path / "arm.urdf")
    assert status == 0, err
    text = (tmp_path / "arm.urdf").read_text()
    comment = text[text.index("<!--") + 4:text.index("-->")]
    assert "--" not in comment
    robot = kin.load(str(tmp_path / "arm.urdf"))
    assert robot.name == "arm--v2"
    np.testing.assert_allclose(robot.fk([0.4])[:2, 3], [0.5 * np.cos(0.4), 0.5 * np.sin(0.4)], atol=1e-12)
