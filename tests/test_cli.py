"""The console script: every command, the contract's --json keys, exit status 0/1/2, one-line errors.

Numbers are checked against the chapter's planar-arm equations written out here (Eqs. 3.163,
3.221) and against yourdfpy's own forward kinematics; most commands run in-process through
``main`` (fast), the ones that serve or must not print a traceback run as real subprocesses.
"""

import io
import json
import os
import pty
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

import kinematics as kin
from kinematics.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLANAR_2R = "robots/planar_2r.toml"  # l1 = l2 = 0.5 m
PLANAR_3R = "robots/planar_3r.toml"  # l = 0.5, 0.5, 0.2 m
COMMANDS = ("demo", "info", "fk", "jacobian", "ik", "urdf", "view", "check")


@pytest.fixture(autouse=True)
def _at_repository_root(monkeypatch):
    monkeypatch.chdir(ROOT)


def cli(capsys, *args):
    """Run ``kinematics ARGS`` in-process: (exit status, stdout, stderr)."""
    try:
        status = main([str(a) for a in args])
    except SystemExit as exit:  # argparse's usage errors and --help
        status = exit.code
    out, err = capsys.readouterr()
    return status, out, err


def run_cli(*args, **kwargs):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    return subprocess.run([sys.executable, "-m", "kinematics.cli", *map(str, args)], capture_output=True, text=True,
                          timeout=300, cwd=ROOT, env=env, stdin=subprocess.DEVNULL, **kwargs)


def planar_2r_pose(q, l1=0.5, l2=0.5):
    """Eq. 3.163: H_2^0 of the planar 2R arm."""
    c1, s1, c12, s12 = np.cos(q[0]), np.sin(q[0]), np.cos(q[0] + q[1]), np.sin(q[0] + q[1])
    return np.array([[c12, -s12, 0, l1 * c1 + l2 * c12], [s12, c12, 0, l1 * s1 + l2 * s12], [0, 0, 1, 0], [0, 0, 0, 1]])


def planar_2r_jacobian(q, l1=0.5, l2=0.5):
    """Eq. 3.221: the 6×2 Jacobian of the planar 2R arm."""
    s1, c1, s12, c12 = np.sin(q[0]), np.cos(q[0]), np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12], [0, 0], [0, 0], [0, 0], [1, 1]])


# -- help -----------------------------------------------------------------------------------------
def test_help_lists_every_command_with_examples(capsys):
    status, out, _ = cli(capsys, "--help")
    assert status == 0 and "examples:" in out
    for command in COMMANDS:
        assert f"kinematics {command}" in out
    for command in COMMANDS:
        status, out, _ = cli(capsys, command, "--help")
        assert status == 0 and "examples:" in out and f"kinematics {command} " in out.split("examples:")[1]


# -- fk, jacobian ---------------------------------------------------------------------------------
def test_fk_json_has_exactly_the_contract_keys_and_the_chapter_pose(capsys):
    status, out, err = cli(capsys, "fk", PLANAR_2R, "--q", "-1e-05", "0.3", "--json")
    assert status == 0 and err == ""
    data = json.loads(out)
    assert set(data) == {"robot", "frame", "q", "transform", "position", "quaternion_wxyz", "angle_unit"}
    assert data["angle_unit"] == "rad"
    assert data["robot"] == PLANAR_2R and data["frame"] == "frame_2"
    assert data["q"] == [-1e-05, 0.3]  # scientific-notation negatives parse exactly
    H = planar_2r_pose([-1e-05, 0.3])
    np.testing.assert_allclose(data["transform"], H, atol=1e-12)
    np.testing.assert_allclose(data["position"], H[:3, 3], atol=1e-12)
    phi = -1e-05 + 0.3  # a turn by φ about z: q = [cos φ/2, 0, 0, sin φ/2]
    np.testing.assert_allclose(data["quaternion_wxyz"], [np.cos(phi / 2), 0, 0, np.sin(phi / 2)], atol=1e-12)


def test_fk_of_another_frame_and_the_human_table(capsys):
    status, out, _ = cli(capsys, "fk", PLANAR_2R, "--q", "0.4", "-2.5E-1", "--frame", "frame_1", "--json")
    assert status == 0
    np.testing.assert_allclose(json.loads(out)["position"], [0.5 * np.cos(0.4), 0.5 * np.sin(0.4), 0], atol=1e-12)
    status, out, _ = cli(capsys, "fk", PLANAR_2R, "--q", "0.4", "-0.25")
    assert status == 0
    matrix = out.splitlines()[2:6]
    assert len({len(line) for line in matrix}) == 1  # the 4×4 block is aligned
    np.testing.assert_allclose([[float(v) for v in line.split()] for line in matrix], planar_2r_pose([0.4, -0.25]),
                               atol=1e-6)
    position = next(line for line in out.splitlines() if "position" in line)
    np.testing.assert_allclose([float(v) for v in position.split()[-3:]], planar_2r_pose([0.4, -0.25])[:3, 3],
                               atol=1e-6)


def test_fk_panda_hand_agrees_with_yourdfpy(capsys):
    import io

    import yourdfpy

    q = (np.random.default_rng(7).uniform(-1, 1, 9) * [1, 1, 1, 0, 1, 0, 1, 0, 0]
         + [0, 0, 0, -1.5, 0, 1.5, 0, 0.01, 0.01])
    _status, out, _ = cli(capsys, "fk", "panda", "--q", *q, "--json")
    robot = kin.load("panda")
    urdf = yourdfpy.URDF.load(io.BytesIO(robot.to_urdf().encode()), load_meshes=False,
                              build_collision_scene_graph=False)
    urdf.update_cfg(dict(zip(robot.joint_names, q, strict=True)))
    np.testing.assert_allclose(json.loads(out)["transform"], urdf.get_transform("panda_hand", urdf.base_link),
                               atol=1e-9)


def test_jacobian_json_world_and_local_against_the_chapter(capsys):
    q = [0.7, -1.2e-3]
    status, out, _ = cli(capsys, "jacobian", PLANAR_2R, "--q", *q, "--json")
    data = json.loads(out)
    assert status == 0 and set(data) == {"robot", "frame", "q", "reference", "jacobian", "angle_unit"}
    assert data["reference"] == "world" and data["frame"] == "frame_2" and data["q"] == q
    J = planar_2r_jacobian(q)
    np.testing.assert_allclose(data["jacobian"], J, atol=1e-12)
    status, out, _ = cli(capsys, "jacobian", PLANAR_2R, "--q", *q, "--reference", "local", "--json")
    R = planar_2r_pose(q)[:3, :3]  # local axes: both halves rotated into the frame, Rᵀ v and Rᵀ ω
    np.testing.assert_allclose(json.loads(out)["jacobian"], np.vstack([R.T @ J[:3], R.T @ J[3:]]), atol=1e-12)
    status, out, _ = cli(capsys, "jacobian", PLANAR_2R, "--q", *q)
    table = out.splitlines()[1:]
    assert [line.split()[0] for line in table[1:]] == ["vx", "vy", "vz", "ωx", "ωy", "ωz"]
    assert len({len(line) for line in table}) == 1  # aligned columns
    np.testing.assert_allclose([[float(v) for v in line.split()[1:]] for line in table[1:]], J, atol=1e-6)


# -- ik -------------------------------------------------------------------------------------------
def test_ik_position_only_json_solves_the_chapter_arm(capsys):
    status, out, _ = cli(capsys, "ik", PLANAR_2R, "--position", "0.6", "0.4", "0", "--json")
    data = json.loads(out)
    assert set(data) == {"robot", "frame", "success", "q", "iterations", "position_error", "orientation_error",
                         "angle_unit"}
    assert status == 0 and data["success"] is True and isinstance(data["iterations"], int)
    np.testing.assert_allclose(planar_2r_pose(data["q"])[:3, 3], [0.6, 0.4, 0], atol=1e-6)
    assert data["position_error"] <= 1e-6


def test_ik_with_rpy_and_with_quat_reach_the_orientation(capsys):
    phi = 0.6  # tip of the 3R arm at (0.7, 0.3) pointing at φ: a turn about z
    for orientation in (["--rpy", 0, 0, phi], ["--quat", np.cos(phi / 2), 0, 0, np.sin(phi / 2)]):
        status, out, _ = cli(capsys, "ik", PLANAR_3R, "--position", 0.7, 0.3, 0, *orientation,
                             "--q0", 0.1, 0.5, -0.2, "--json")
        data = json.loads(out)
        assert status == 0 and data["success"] is True
        t1, t2, t3 = data["q"]  # the planar 3R arm's FK written out: tip position and φ = θ1 + θ2 + θ3
        tip = [0.5 * np.cos(t1) + 0.5 * np.cos(t1 + t2) + 0.2 * np.cos(t1 + t2 + t3),
               0.5 * np.sin(t1) + 0.5 * np.sin(t1 + t2) + 0.2 * np.sin(t1 + t2 + t3)]
        np.testing.assert_allclose(tip, [0.7, 0.3], atol=1e-6)
        assert np.angle(np.exp(1j * (t1 + t2 + t3 - phi))) == pytest.approx(0, abs=1e-6)


def test_degrees_for_every_angle_read_and_printed(capsys, tmp_path):
    """--degrees: --q of revolute and continuous joints and a planar base's θ, --rpy, and the joint values
    printed; prismatic joints and the planar x, y stay in metres, and the JSON says "angle_unit"."""
    q = [30.0, -45.0]
    status, out, _ = cli(capsys, "fk", PLANAR_2R, "--q", *q, "--degrees", "--json")
    data = json.loads(out)
    assert status == 0 and data["angle_unit"] == "deg" and data["q"] == q
    np.testing.assert_allclose(data["transform"], planar_2r_pose(np.radians(q)), atol=1e-12)
    status, out, _ = cli(capsys, "jacobian", PLANAR_2R, "--q", *q, "--degrees", "--json")
    data = json.loads(out)
    assert data["angle_unit"] == "deg" and data["q"] == q
    np.testing.assert_allclose(data["jacobian"], planar_2r_jacobian(np.radians(q)), atol=1e-12)  # per rad
    _, out, _ = cli(capsys, "fk", PLANAR_2R, "--q", *q, "--degrees")
    assert "q = [30, -45] (angles in deg)" in out

    from samples import MOBILE_ARM  # planar base (x, y, θ), continuous shoulder, prismatic slide

    urdf = tmp_path / "mobile_arm.urdf"
    urdf.write_text(MOBILE_ARM)
    robot = kin.Robot.from_urdf(urdf)
    typed = [0.5, -0.2, 90.0, -30.0, 0.25]  # x [m], y [m], θ [deg], shoulder [deg], slide [m]
    in_radians = [0.5, -0.2, np.pi / 2, -np.pi / 6, 0.25]
    _, out, _ = cli(capsys, "fk", urdf, "--q", *typed, "--degrees", "--json")
    data = json.loads(out)
    np.testing.assert_allclose(data["q"], typed, atol=1e-12)
    np.testing.assert_allclose(data["transform"], robot.fk(in_radians), atol=1e-12)

    phi = 35.0  # the 3R arm's tip pointing at 35° (--rpy in degrees); the solution printed in degrees
    status, out, _ = cli(capsys, "ik", PLANAR_3R, "--position", 0.7, 0.3, 0, "--rpy", 0, 0, phi,
                         "--q0", 5.7, 28.6, -11.5, "--degrees", "--json")
    data = json.loads(out)
    assert status == 0 and data["success"] is True and data["angle_unit"] == "deg"
    assert np.angle(np.exp(1j * np.radians(sum(data["q"]) - phi))) == pytest.approx(0, abs=1e-6)
    arm = kin.load(PLANAR_3R)
    np.testing.assert_allclose(arm.fk(np.radians(data["q"]))[:2, 3], [0.7, 0.3], atol=1e-6)
    assert data["orientation_error"] <= 1e-6  # errors stay in radians, as IKResult gives them
    status, out, _ = cli(capsys, "ik", PLANAR_3R, "--position", 0.7, 0.3, 0, "--rpy", 0, 0, phi, "--degrees")
    assert status == 0 and "q [deg or m]" in out

    status, out, _ = cli(capsys, "info", "robots/puma560.toml", "--degrees")
    assert status == 0 and "limits in deg or m" in out and "theta [deg]" in out
    puma = kin.load("robots/puma560.toml")
    row = next(line.split() for line in out.splitlines() if line.split()[:1] == [puma.joint_names[0]])
    np.testing.assert_allclose([float(row[1]), float(row[2])], np.degrees([puma.lower[0], puma.upper[0]]), atol=1e-4)
    link = next(line.split() for line in out.splitlines() if line.split()[:2] == ["1", "revolute"])
    assert float(link[3]) == pytest.approx(np.degrees(puma.dh.links[0].alpha), abs=1e-4)


TURN_WARNING = "more than a turn in radians; add --degrees if these are degrees\n"


def test_radians_beyond_a_turn_get_one_warning_and_the_same_output(capsys):
    """Degrees typed without --degrees: one line on stderr names the angles beyond 2π, and the command runs on
    them as radians (legal: a continuous joint turns further)."""
    status, out, err = cli(capsys, "fk", "planar_2r", "--q", 90, -45, "--json")
    assert status == 0 and err == "kinematics: warning: --q 90 and -45 are " + TURN_WARNING
    data = json.loads(out)
    assert data["q"] == [90, -45] and data["angle_unit"] == "rad"
    np.testing.assert_allclose(data["transform"], planar_2r_pose([90.0, -45.0]), atol=1e-12)
    status, out, err = cli(capsys, "fk", "planar_2r", "--q", 90, -45)
    assert status == 0 and "q = [90, -45]\n" in out and err.count("\n") == 1

    _, out, err = cli(capsys, "jacobian", "planar_2r", "--q", 7, 0, "--json")
    assert err == "kinematics: warning: --q 7 is " + TURN_WARNING
    np.testing.assert_allclose(json.loads(out)["jacobian"], planar_2r_jacobian([7.0, 0.0]), atol=1e-12)

    _, _, err = cli(capsys, "fk", "ur5", "--q", 0, -90, 90, 0, 90, 0)
    assert err == "kinematics: warning: --q -90, 90 and 90 are " + TURN_WARNING

    status, out, err = cli(capsys, "ik", PLANAR_3R, "--position", 0.7, 0.3, 0, "--rpy", 0, 0, 180, "--json")
    assert err == "kinematics: warning: --rpy 180 is " + TURN_WARNING
    data = json.loads(out)
    assert status == 0 and data["success"] is True
    assert np.angle(np.exp(1j * (sum(data["q"]) - 180.0))) == pytest.approx(0, abs=1e-6)  # 180 rad, not 180°
    _, _, err = cli(capsys, "ik", PLANAR_2R, "--position", 0.6, 0.4, 0, "--q0", 30, 0.5)
    assert err == "kinematics: warning: --q0 30 is " + TURN_WARNING


def test_no_turn_warning_with_degrees_within_a_turn_or_for_lengths(capsys):
    for args in (("fk", "planar_2r", "--q", 90, -45, "--degrees"),     # degrees, said so
                 ("fk", "planar_2r", "--q", 6.28, -6.28),               # within a turn
                 ("fk", "diff_drive_base", "--q", 10, -20, 1.0),        # x, y in metres; θ within a turn
                 ("ik", PLANAR_3R, "--position", 0.7, 0.3, 0, "--rpy", 0, 0, 35, "--degrees"),
                 ("ik", PLANAR_3R, "--position", 0.7, 0.3, 0, "--rpy", 0, 0, 0.6)):
        status, _, err = cli(capsys, *args)
        assert status == 0 and err == "", args
    _, _, err = cli(capsys, "fk", "diff_drive_base", "--q", 10, -20, 100)
    assert err == "kinematics: warning: --q 100 is " + TURN_WARNING  # θ only


def test_help_examples_name_robots_that_load_from_any_folder(capsys):
    """A newcomer runs the examples anywhere: each names a robot or a file of its own, not a path into the checkout."""
    names = set(kin.robot_names())
    for command in ("", *COMMANDS):
        _, out, _ = cli(capsys, *([command] if command else []), "--help")
        for line in out.split("examples:")[1].splitlines():
            words = line.split()
            if words[:1] == ["kinematics"] and words[1] not in ("demo", "list"):  # ROBOT (or DESCRIPTION) next
                assert words[2] in names or ("/" not in words[2] and "." in words[2]), line


def test_ik_out_of_reach_exits_1_with_the_result(capsys):
    status, out, _ = cli(capsys, "ik", PLANAR_2R, "--position", "2", "0", "0", "--json")
    data = json.loads(out)
    assert status == 1 and data["success"] is False and data["position_error"] >= 1.0 - 1e-6  # 2 m target, 1 m reach
    status, out, _ = cli(capsys, "ik", PLANAR_2R, "--position", "2", "0", "0")
    assert status == 1 and "success" in out and "no" in out


# -- bad input ------------------------------------------------------------------------------------
@pytest.mark.parametrize("args", [
    ("fk", PLANAR_2R, "--q", "1"),                                  # wrong number of coordinates
    ("fk", PLANAR_2R, "--q", "1", "x"),                             # not a number
    ("fk", PLANAR_2R, "--q", "1", "nan"),                           # not finite
    ("fk", PLANAR_2R, "--q", "1", "-inf"),
    ("fk", PLANAR_2R),                                              # --q missing
    ("fk", "no_such_robot", "--q", "1"),
    ("fk", PLANAR_2R, "--q", "1", "2", "--frame", "no_frame"),
    ("fk", PLANAR_2R, "--q", "1", "2", "--frame", ""),                # an empty name is not the end effector
    ("jacobian", PLANAR_2R, "--q", "1", "2", "--frame", ""),
    ("ik", PLANAR_2R, "--position", "0.5", "0.5", "0", "--frame", ""),
    ("jacobian", PLANAR_2R),                                        # --q missing
    ("jacobian", PLANAR_2R, "--q", "1", "2", "--reference", "global"),
    ("ik", PLANAR_2R, "--position", "1", "2"),
    ("ik", PLANAR_2R, "--position", "1", "0", "0", "--rpy", "0", "0", "0", "--quat", "1", "0", "0", "0"),
    ("ik", PLANAR_2R, "--position", "1", "0", "0", "--quat", "2", "0", "0", "0"),  # not a unit quaternion
    ("ik", PLANAR_2R, "--position", "1", "0", "0", "--q0", "1"),
    ("view", PLANAR_2R, "--port", "70000"),
    ("check", PLANAR_2R, "--samples", "0"),
    ("check", PLANAR_2R, "--seed", "-1"),
    ("urdf", "robots/no_such.toml"),
    ("frobnicate",),
    (),
])
def test_bad_input_is_one_line_on_stderr_and_exit_2(capsys, args):
    status, out, err = cli(capsys, *args)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("kinematics") and "error" in err and "Traceback" not in err


def test_fk_and_jacobian_of_a_robot_without_degrees_of_freedom_need_no_q(capsys):
    """example-robot-data's hector (a quadrotor's fixed body) has dof 0: kinematics list offers it."""
    robot = kin.load("hector")
    assert robot.dof == 0
    for args in (("fk", "hector", "--json"), ("fk", "hector", "--q", "--json")):
        status, out, _ = cli(capsys, *args)
        assert status == 0
        record = json.loads(out)
        assert record["q"] == [] and np.allclose(record["transform"], robot.fk([]), atol=0)
    status, out, _ = cli(capsys, "jacobian", "hector", "--json")
    assert status == 0 and np.array(json.loads(out)["jacobian"]).reshape(6, 0).shape == (6, 0)


def test_bad_input_in_a_real_process_has_no_traceback():
    for args in (("check", "no_such_robot"), ("fk", PLANAR_2R, "--q", "-1e-05")):
        result = run_cli(*args)
        assert result.returncode == 2 and result.stdout == ""
        assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr


# -- info, urdf -----------------------------------------------------------------------------------
def test_info_lists_joints_limits_frames_and_the_dh_table(capsys):
    status, out, _ = cli(capsys, "info", "ur5")
    robot = kin.load("ur5")
    assert status == 0 and f"dof       {robot.dof}" in out and robot.ee_frame in out
    rows = {line.split()[0]: line.split()[1:] for line in out.splitlines()
            if line.strip().startswith("shoulder_pan_joint")}
    limits = [float(v) for v in rows["shoulder_pan_joint"]]
    assert limits == pytest.approx([-2 * np.pi, 2 * np.pi], abs=1e-4)  # ur5_robot.urdf
    status, out, _ = cli(capsys, "info", PLANAR_2R)
    assert "DH table" in out and "inf" in out
    dh_rows = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    assert [row[:3] for row in dh_rows] == [["1", "revolute", "0.5000"], ["2", "revolute", "0.5000"]]


def test_urdf_prints_or_writes_the_same_loadable_text(capsys, tmp_path):
    status, out, _ = cli(capsys, "urdf", "robots/puma560.toml")
    assert status == 0 and out.startswith("<")
    status, _, _ = cli(capsys, "urdf", "robots/puma560.toml", "-o", tmp_path / "p.urdf")
    assert status == 0 and (tmp_path / "p.urdf").read_text() == out
    assert kin.load(str(tmp_path / "p.urdf")).dof == 6


# -- check ----------------------------------------------------------------------------------------
def test_check_passes_on_a_urdf_robot_and_a_dh_description(capsys):
    for robot in ("ur5", "robots/puma560.toml"):
        status, out, err = cli(capsys, "check", robot, "--samples", "30")
        assert status == 0, out
        assert "MISMATCH" not in out and "finite differences" in out
        assert err == ""  # stderr is not a terminal here: no progress bar
    assert "DH product" in out  # the description's own table is one of the references
    assert all(" 30 " in line for line in out.splitlines()[2:])  # 30 samples over two progress chunks


def test_check_in_chunks_compares_the_same_samples_as_one_call(capsys):
    from kinematics.crosscheck import check_robot

    robot = kin.load("robots/puma560.toml")
    whole = check_robot(robot, samples=45, rng=np.random.default_rng(5))
    _status, out, _ = cli(capsys, "check", "robots/puma560.toml", "--samples", "45", "--seed", "5")
    for row in whole:
        line = next(line for line in out.splitlines() if line.startswith(row.name))
        assert float(line[len(row.name):].split()[1]) == pytest.approx(row.deviation, rel=1e-3, abs=1e-300)


def test_check_exits_1_on_a_mismatch(monkeypatch, capsys):
    from kinematics.dh import DHLink, DHTable

    robot = kin.Robot.from_dh(DHTable([DHLink(0.5, 0, 0, 0), DHLink(0.5, 0, 0, 0)]))
    robot.dh = DHTable([DHLink(0.5, 0, 0, 0), DHLink(0.4, 0, 0, 0)])  # a table that disagrees with the model
    monkeypatch.setattr("kinematics.cli.commands.load", lambda source: robot)
    assert main(["check", "tampered", "--samples", "5"]) == 1
    assert "MISMATCH" in capsys.readouterr().out


def test_check_shows_a_progress_bar_on_a_terminal(monkeypatch, capsys):
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main(["check", PLANAR_2R, "--samples", "60"]) == 0
    assert "MISMATCH" not in capsys.readouterr().out
    assert "check" in terminal.getvalue() and "60/60" in terminal.getvalue()


# -- view, demo (real processes: they serve) ------------------------------------------------------
def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def servers_of(pid: int) -> list[int]:
    """Live viewer servers started by process ``pid`` (their command line names it as --parent)."""
    found = []
    for entry in filter(str.isdigit, os.listdir("/proc")):
        try:
            cmdline = Path(f"/proc/{entry}/cmdline").read_bytes()
            state = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if b"kinematics.viewer.server" in cmdline and f"--parent\0{pid}\0".encode() in cmdline and state != "Z":
            found.append(int(entry))
    return found


def test_view_serves_on_the_port_given_and_stops_on_sigterm(capsys):
    port = free_port()
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    command = [sys.executable, "-m", "kinematics.cli", "view", PLANAR_2R, "--q", "-1e-05", "0.3", "--port", str(port)]
    view = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=ROOT, env=env)
    try:
        assert view.stdout.readline().strip() == f"kinematics viewer: http://127.0.0.1:{port}/static/"
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/static/", timeout=10) as page:
            assert "MeshCat.Viewer" in page.read().decode()
        assert len(servers_of(view.pid)) == 1
        status, _out, err = cli(capsys, "view", PLANAR_2R, "--port", port)  # the port is taken now
        assert status == 2 and err.count("\n") == 1 and f"port {port}" in err
    finally:
        view.send_signal(signal.SIGTERM)
        status = view.wait(30)
    assert status == 0 and view.stderr.read() == ""
    deadline = time.monotonic() + 5
    while servers_of(view.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert servers_of(view.pid) == []


def test_demo_prints_fk_jacobian_ik_and_the_url_then_stops_without_a_terminal():
    import io

    import yourdfpy

    from kinematics.cli.demo import READY

    start = time.monotonic()
    result = run_cli("demo")
    elapsed = time.monotonic() - start
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "Forward kinematics" in out and "Jacobian" in out and "Inverse kinematics" in out and "solved" in out
    assert "kinematics viewer: http://127.0.0.1:" in out and "viewer stops now" in out
    assert elapsed < 60
    robot = kin.load("panda")  # the printed hand position, against yourdfpy's FK at the ready pose
    urdf = yourdfpy.URDF.load(io.BytesIO(robot.to_urdf().encode()), load_meshes=False,
                              build_collision_scene_graph=False)
    urdf.update_cfg(dict(zip(robot.joint_names, READY, strict=True)))
    row = next(line.split() for line in out.splitlines() if line.split()[:1] == [robot.ee_frame])
    np.testing.assert_allclose([float(v) for v in row[1:4]], urdf.get_transform(robot.ee_frame, urdf.base_link)[:3, 3],
                               atol=1e-4)
    url = next(line for line in out.splitlines() if line.startswith("kinematics viewer:")).split(": ", 1)[1]
    with pytest.raises(OSError):  # the server is gone
        urllib.request.urlopen(url, timeout=5)


def test_demo_rotations_prints_the_worked_examples(capsys):
    status, out, _ = cli(capsys, "demo", "--rotations")
    assert status == 0
    assert "Example 3.4" in out and "Example 3.5" in out
    assert "1.00 m" in out  # the document viewer's object sits 1 m along the camera axis (Eq. 3.152)
    # Eq. 3.124, current frame: R = [[0, 0, 1], [0, -1, 0], [1, 0, 0]], printed after "current frame"
    block = out.split("current frame")[1].splitlines()[1:4]
    np.testing.assert_allclose([[float(v) for v in line.split()] for line in block], [[0, 0, 1], [0, -1, 0], [1, 0, 0]],
                               atol=1e-3)


def test_demo_on_a_terminal_serves_until_enter():
    leader, follower = pty.openpty()
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    demo = subprocess.Popen([sys.executable, "-m", "kinematics.cli", "demo"], stdin=follower, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT, env=env)
    os.close(follower)
    try:
        url = next(line for line in demo.stdout if line.startswith("kinematics viewer:")).split(": ", 1)[1].strip()
        with urllib.request.urlopen(url, timeout=10) as page:  # still serving: it waits for Enter
            assert "MeshCat.Viewer" in page.read().decode()
        os.write(leader, b"\n")
        assert demo.wait(60) == 0
    finally:
        demo.kill()
        demo.wait()
        os.close(leader)
    assert servers_of(demo.pid) == []
    with pytest.raises(OSError):
        urllib.request.urlopen(url, timeout=5)


def test_check_bounds_the_sample_count_and_ik_names_a_bad_quaternion(capsys):
    status, _, err = cli(capsys, "check", "ur5", "--samples", "99999999999999999999")
    assert status == 2 and "--samples" in err
    status, _, err = cli(capsys, "ik", "ur5", "--position", 0.3, 0.2, 0.4, "--quat", 1, 0, 0, 0.5)
    assert status == 2 and err.count("\n") == 1 and "--quat" in err and "norm" in err


def test_ik_all_prints_every_analytic_branch_and_method_analytic_one(capsys):
    robot = kin.load("ur5")
    q = robot.random_q(4)
    T = robot.fk(q)
    roll, pitch, yaw = kin.matrix_to_euler(T[:3, :3], "XYZ", "fixed")
    pose = ("--position", *T[:3, 3], "--rpy", roll, pitch, yaw)
    status, out, _ = cli(capsys, "ik", "ur5", *pose, "--all", "--json")
    rows = np.array(json.loads(out)["solutions"])
    assert status == 0
    np.testing.assert_allclose(rows, robot.ik_solutions(T), atol=1e-9)  # the branches of the pose typed
    assert np.min(np.abs(kin.wrap_angle(rows - q)).max(axis=1)) < 1e-6  # q's own branch among them (mod 2π)
    status, out, _ = cli(capsys, "ik", "ur5", *pose, "--all")
    assert status == 0 and f": {len(rows)}" in out.splitlines()[0] and f"branch {len(rows)}" in out
    status, out, _ = cli(capsys, "ik", "ur5", *pose, "--method", "analytic", "--q0", *q, "--json")
    np.testing.assert_allclose(json.loads(out)["q"], q, atol=1e-9)  # the branch nearest q0 is q's
    far = ("--position", 4.0, 0.0, 0.3, "--rpy", 0, 0, 0)
    status, out, _ = cli(capsys, "ik", "ur5", *far, "--all", "--json")
    assert status == 1 and json.loads(out)["solutions"] == []
    status, _, err = cli(capsys, "ik", "ur5", "--position", 0.4, 0.2, 0.3, "--all")
    assert status == 2 and "need a full pose" in err
