"""The ``kinematics`` command line (commands and ``--json`` keys as in the project's contract).

Exit status: 0 success, 1 an IK or check that did not succeed, 2 bad input (one line on stderr).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
from collections.abc import Callable, Iterable
from typing import Any, NoReturn

import numpy as np
from numpy.typing import ArrayLike, NDArray
from tqdm import tqdm

from ..descriptions import load_description
from ..descriptions.shipped import shipped_names, shipped_path
from ..errors import KinematicsError
from ..robot import Robot, load
from ..robot.load import robot_sources
from ..spatial import euler_to_matrix, make_transform, matrix_to_quat, quat_to_matrix
from ..validation import check_unit_quaternion
from .demo import has_display, robot_demo, rotation_examples
from .encoding import tolerant_streams
from .tables import format_matrix, format_table, number
from .units import add_degrees_argument, angle_unit, angular, for_display, to_radians, typed_angles

EXAMPLES = """examples:
  kinematics demo                                   the main job: FK, Jacobian, IK and the browser preview on the Panda
  kinematics demo --rotations                       the chapter's worked rotation examples (3.4, 3.5)
  kinematics info ur5                               joints, limits and frames of a robot
  kinematics fk panda --q 0 -0.785 0 -2.356 0 1.571 0.785 0 0
  kinematics fk planar_2r --q -1e-05 0.3 --json
  kinematics jacobian puma560 --q 0 0.5 -0.5 0 0.3 0 --reference local
  kinematics ik planar_2r --position 0.6 0.4 0
  kinematics ik ur5 --position 0.4 0.2 0.3 --rpy 3.1416 0 0 --json
  kinematics ik ur5 --position 0.4 0.2 0.3 --rpy 180 0 0 --degrees   angles typed and printed in degrees
  kinematics urdf puma560 -o puma560.urdf
  kinematics view panda --port 7001                 serve the robot on http://127.0.0.1:7001/static/
  kinematics teach panda                            drive the robot from the browser (sliders, read-outs, IK)
  kinematics check scara                            Pinocchio vs the DH product and finite differences
  kinematics list --json                            every robot name ROBOT may be, with its source
  kinematics fk ur5 --q 0 -1.57 1.57 0 1.57 0 --relative-to base_link    a pose in another frame's axes
  kinematics info robot.urdf.xacro --xacro-arg prefix:=left_           a xacro file with an argument

ROBOT is an example-robot-data name (panda, ur5, ...), a shipped robot's name (puma560, scara, ...; `kinematics list`
prints the names), or a .urdf, .xacro, MJCF or TOML description file (a path, e.g. my_arm.toml or robots/puma560.toml
in a checkout of the source).
exit status: 0 success, 1 an IK or check that did not succeed, 2 bad input
"""
CHECK_CHUNK = 20
"""Configurations per progress-bar step of ``check``."""


class _TerseParser(argparse.ArgumentParser):
    """An argparse parser that reports a usage error as one line on stderr and exits with status 2."""

    def error(self, message: str) -> NoReturn:
        """Exit with status 2 after one line on stderr: the message and a pointer to ``--help``.

        The message's white space is collapsed; unlike argparse's own method, it prints no usage.

        Parameters
        ----------
        message : str
            What is wrong with the command line.

        Raises
        ------
        SystemExit
            Always, with status 2.
        """
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see `{self.prog} --help`)\n")


def finite_number(text: str) -> float:
    """An argparse type: a finite float (``-1e-05`` included).

    Parameters
    ----------
    text : str
        The value as typed.

    Returns
    -------
    float
        The number.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` is not a number, or is infinite or NaN.
    """
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text.strip()!r}")
    return value


def positive_int(text: str) -> int:
    """An argparse type: an integer >= 1.

    Parameters
    ----------
    text : str
        The value as typed.

    Returns
    -------
    int
        The integer.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` is not an integer >= 1.
    """
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text.strip()!r}")
    return value


MAX_SAMPLES = 1_000_000
"""Most configurations `check` compares (about an hour on a small robot)."""


def sample_count(text: str) -> int:
    """An argparse type: a number of samples, from 1 to ``MAX_SAMPLES``.

    Parameters
    ----------
    text : str
        The value as typed.

    Returns
    -------
    int
        The number of samples.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` is not an integer from 1 to ``MAX_SAMPLES``.
    """
    value = positive_int(text)
    if value > MAX_SAMPLES:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_SAMPLES} samples, got {value}")
    return value


def seed_number(text: str) -> int:
    """An argparse type: a random seed, an integer >= 0.

    Parameters
    ----------
    text : str
        The value as typed.

    Returns
    -------
    int
        The seed.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` is not an integer >= 0.
    """
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer seed, got {text.strip()!r}")
    return value


def port_number(text: str) -> int:
    """An argparse type: a TCP port number, 1 to 65535.

    Parameters
    ----------
    text : str
        The value as typed.

    Returns
    -------
    int
        The port.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` is not an integer from 1 to 65535.
    """
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 0 < value < 65536:
        raise argparse.ArgumentTypeError(f"expected a port number in 1..65535, got {text.strip()!r}")
    return value


def shield_negative_numbers(argv: list[str]) -> list[str]:
    """Prefix a space to negative numbers such as ``-1e-05`` (and ``-inf``), which argparse would take for options.

    argparse reads a token that does not start with ``-`` as a value, and ``float`` ignores the
    space; non-finite values then get finite_number's message.

    Parameters
    ----------
    argv : list of str
        The command-line arguments.

    Returns
    -------
    list of str
        The same arguments, each single-dash token that ``float`` reads prefixed with a space.
    """
    out = []
    for token in argv:
        if token.startswith("-") and not token.startswith("--"):
            try:
                float(token)
                token = " " + token
            except ValueError:
                pass
        out.append(token)
    return out


# -- output -----------------------------------------------------------------------------------
def _json(payload: dict[str, Any]) -> None:
    def clean(value: Any) -> Any:
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if isinstance(value, (list, tuple)):
            return [clean(v) for v in value]
        if isinstance(value, (float, np.floating)):
            return float(value) if math.isfinite(value) else None
        if isinstance(value, np.bool_):
            return bool(value)
        if isinstance(value, np.integer):
            return int(value)
        return value

    print(json.dumps({key: clean(value) for key, value in payload.items()}, allow_nan=False))


def _vector(v: Iterable[float]) -> str:
    return "[" + ", ".join(f"{float(x):.6g}" for x in v) + "]"


def _unit_note(robot: Robot, degrees: bool) -> str:
    """`` (angles in deg)`` after joint values printed in degrees (when the robot has angles)."""
    return " (angles in deg)" if degrees and angular(robot).any() else ""


def _load(source: str, args: argparse.Namespace | None = None) -> Robot:
    pairs = getattr(args, "xacro_arg", None)
    return load(source) if pairs is None else load(source, xacro_args=dict(pairs))


def xacro_pair(text: str) -> tuple[str, str]:
    """An argparse type: ``NAME:=VALUE`` (a xacro argument).

    Parameters
    ----------
    text : str
        The argument as typed.

    Returns
    -------
    tuple of (str, str)
        The name, stripped of white space, and the value as typed.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` has no ``:=`` or the name is not an identifier.
    """
    name, sep, value = text.partition(":=")
    if not sep or not name.strip().isidentifier():
        raise argparse.ArgumentTypeError(f"expected NAME:=VALUE, got {text.strip()!r}")
    return name.strip(), value


def _q(robot: Robot, q: ArrayLike, name: str = "--q", degrees: bool | None = None) -> NDArray[np.float64]:
    """Joint values as typed, checked for their count, in radians (converted from degrees if ``degrees``).

    ``degrees`` None: the command has no ``--degrees``, so the values are radians and get no warning.
    """
    q = np.asarray(q, dtype=float)
    if q.shape != (robot.dof,):
        raise KinematicsError(
            f"{name} must give {robot.dof} numbers for {robot.name} ({', '.join(robot.joint_names)}); got {q.size}")
    return q if degrees is None else to_radians(robot, q, degrees, name)


# -- commands ---------------------------------------------------------------------------------
def demo(args: argparse.Namespace) -> int:
    """Run the main job on a bundled robot (``robot_demo``), or print the chapter's rotation examples.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``rotations`` (print the examples instead) and ``port`` (the viewer's HTTP
        port or None).

    Returns
    -------
    int
        The exit status: 0, or 1 if the demo's IK did not succeed.

    Raises
    ------
    KinematicsError
        If the Panda cannot be loaded or the viewer cannot serve on ``port``.
    """
    return rotation_examples() if args.rotations else robot_demo(port=args.port)


def info(args: argparse.Namespace) -> int:
    """Print a robot's name, degrees of freedom, joints with their limits, frames and (for DH robots) DH table.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``robot``, ``xacro_arg`` and ``degrees``.

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    KinematicsError
        If the robot cannot be loaded.
    """
    robot = _load(args.robot, args)
    print(f"robot     {robot.name}")
    print(f"dof       {robot.dof}")
    print(f"ee frame  {robot.ee_frame}")
    shown = (for_display(robot, robot.lower, args.degrees), for_display(robot, robot.upper, args.degrees))
    limits = zip(robot.joint_names, *shown, strict=True)
    rows = [[name, number(lo), number(hi)] for name, lo, hi in limits]
    print(f"joints (limits in {angle_unit(args.degrees)} or m)")
    print(format_table(rows, ["joint", "lower", "upper"]))
    print(f"frames ({len(robot.frame_names)}): {' '.join(robot.frame_names)}")
    if robot.dh is not None:
        table = robot.dh
        print(f"DH table ({table.convention} convention; a, d [m], alpha, theta [{angle_unit(args.degrees)}])")
        fields = ("a", "alpha", "d", "theta", "offset")
        rows = [[str(k + 1), link.joint, *(_dh_cell(link, f, args.degrees) for f in fields)]
                for k, link in enumerate(table.links)]
        print(format_table(rows, ["link", "joint", "a", "alpha", "d", "theta", "offset"]))
    return 0


def _dh_cell(link: Any, field: str, degrees: bool) -> str:
    """A DH parameter as ``info`` prints it: alpha, theta and a revolute joint's offset are angles."""
    value = getattr(link, field)
    angle = field in ("alpha", "theta") or (field == "offset" and link.joint == "revolute")
    return number(np.degrees(value) if degrees and angle else value)


def fk(args: argparse.Namespace) -> int:
    """Print the pose of a frame (default: the end effector) at q, as text or as JSON.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``robot``, ``xacro_arg``, ``q``, ``frame``, ``relative_to``, ``json`` and ``degrees``.

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    KinematicsError
        If the robot cannot be loaded, ``q`` has not one value per degree of freedom, or ``frame`` or
        ``relative_to`` is unknown.
    """
    robot = _load(args.robot, args)
    q = _q(robot, args.q, degrees=args.degrees)
    frame = robot.ee_frame if args.frame is None else args.frame
    H = robot.fk(q, frame, relative_to=args.relative_to)
    quaternion = matrix_to_quat(H[:3, :3])
    shown = np.asarray(args.q, dtype=float)  # q as typed (degrees back from radians would not round-trip exactly)
    if args.json:
        extra = {} if args.relative_to is None else {"relative_to": args.relative_to}
        _json({"robot": args.robot, "frame": frame, "q": shown, "transform": H, "position": H[:3, 3],
               "quaternion_wxyz": quaternion, "angle_unit": angle_unit(args.degrees), **extra})
        return 0
    where = "the world" if args.relative_to is None else f"the axes of {args.relative_to}"
    print(f"{robot.name}: pose of {frame} in {where} at q = {_vector(shown)}{_unit_note(robot, args.degrees)}")
    print("  H =")
    print(format_matrix(H, digits=6))
    print(format_table([
        ["position [m]", *(number(v, 6) for v in H[:3, 3])],
        ["quaternion [w x y z]", *(number(v, 6) for v in quaternion)],
    ]))
    return 0


def jacobian(args: argparse.Namespace) -> int:
    """Print the geometric Jacobian (6 × dof, rows vx vy vz ωx ωy ωz) of a frame at q, as text or as JSON.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``robot``, ``xacro_arg``, ``q``, ``frame``, ``reference``, ``json`` and ``degrees``.

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    KinematicsError
        If the robot cannot be loaded, ``q`` has not one value per degree of freedom, or ``frame`` is unknown.
    """
    robot = _load(args.robot, args)
    q = _q(robot, args.q, degrees=args.degrees)
    frame = robot.ee_frame if args.frame is None else args.frame
    J = robot.jacobian(q, frame, reference=args.reference)
    shown = np.asarray(args.q, dtype=float)  # q as typed
    if args.json:
        _json({"robot": args.robot, "frame": frame, "q": shown, "reference": args.reference, "jacobian": J,
               "angle_unit": angle_unit(args.degrees)})
        return 0
    axes = "world axes" if args.reference == "world" else f"the axes of {frame}"
    note = _unit_note(robot, args.degrees) + (", columns per rad" if args.degrees and angular(robot).any() else "")
    print(f"{robot.name}: Jacobian of {frame} ({axes}) at q = {_vector(shown)}{note}")
    print(format_matrix(J, ["vx", "vy", "vz", "ωx", "ωy", "ωz"], robot.joint_names, digits=6))
    return 0


def ik(args: argparse.Namespace) -> int:
    """Print the joint coordinates that put a frame at a position (and orientation), as text or as JSON.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``robot``, ``xacro_arg``, ``position``, ``rpy`` or ``quat``, ``frame``,
        ``q0``, ``seed``, ``method``, ``all``, ``json`` and ``degrees``.

    Returns
    -------
    int
        The exit status: 0 if solved (with ``all``: if a branch reaches the target), else 1.

    Raises
    ------
    KinematicsError
        If the robot cannot be loaded, ``q0`` has not one value per degree of freedom, ``quat`` is not a unit
        quaternion, ``frame`` is unknown, ``all`` or the analytic method is given a position only, or the
        arm has no analytic solution.
    """
    robot = _load(args.robot, args)
    frame = robot.ee_frame if args.frame is None else args.frame
    q0 = None if args.q0 is None else _q(robot, args.q0, "--q0", args.degrees)
    if args.rpy is not None:  # roll, pitch, yaw about the fixed x, y, z axes: R = Rz(yaw) Ry(pitch) Rx(roll)
        rpy = typed_angles(args.rpy, True, args.degrees, "--rpy")
        target = make_transform(euler_to_matrix(rpy, "XYZ", "fixed"), args.position)
    elif args.quat is not None:
        target = make_transform(quat_to_matrix(check_unit_quaternion(args.quat, "--quat")), args.position)
    else:
        target = np.asarray(args.position)
    if (args.all or args.method == "analytic") and target.ndim == 1:
        raise KinematicsError("--all and --method analytic need a full pose: give --rpy or --quat")
    if args.all:
        return _all_branches(robot, frame, target, args)
    result = robot.ik(target, frame=frame, q0=q0, rng=args.seed, method=args.method)
    shown = for_display(robot, result.q, args.degrees)
    if args.json:
        _json({"robot": args.robot, "frame": frame, "success": bool(result.success), "q": shown,
               "iterations": int(result.iterations), "position_error": result.position_error,
               "orientation_error": result.orientation_error, "angle_unit": angle_unit(args.degrees)})
    else:
        kind = "position only" if target.ndim == 1 else "position and orientation"
        print(f"{robot.name}: IK of {frame} to {_vector(args.position)} m ({kind})")
        print(format_table([
            ["success", "yes" if result.success else "no"],
            ["iterations", str(result.iterations)],
            ["position error [m]", f"{result.position_error:.3e}"],
            ["orientation error [rad]", f"{result.orientation_error:.3e}"],
        ]))
        solution = zip(robot.joint_names, shown, strict=True)
        unit = " [deg or m]" if args.degrees else ""
        print(format_table([[name, number(v, 6)] for name, v in solution], ["joint", "q" + unit]))
        if not result.success:
            print(f"  {result.message}")
    return 0 if result.success else 1


def _all_branches(robot: Robot, frame: str, target: NDArray[np.float64], args: argparse.Namespace) -> int:
    """``ik --all``: print every analytic branch (``robot.ik_solutions``); exit status 0 if there is one."""
    rows = [for_display(robot, q, args.degrees) for q in robot.ik_solutions(target, frame=frame)]
    if args.json:
        _json({"robot": args.robot, "frame": frame, "solutions": rows, "angle_unit": angle_unit(args.degrees)})
    else:
        print(f"{robot.name}: every analytic IK branch of {frame} to {_vector(args.position)} m: {len(rows)}")
        unit = " [deg or m]" if args.degrees else ""
        print(format_table([[name, *(number(q[i], 6) for q in rows)] for i, name in enumerate(robot.joint_names)],
                           ["joint" + unit, *(f"branch {k + 1}" for k in range(len(rows)))]))
    return 0 if rows else 1


def robots(args: argparse.Namespace) -> int:
    """Print every name ROBOT may be, with where it comes from (shipped with the package or example-robot-data).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``json``.

    Returns
    -------
    int
        The exit status, 0.
    """
    sources = robot_sources()
    if args.json:
        _json({"robots": [{"name": name, "source": source} for name, source in sources.items()]})
        return 0
    print(format_table([[name, source] for name, source in sources.items()], ["robot", "source"]))
    return 0


def urdf(args: argparse.Namespace) -> int:
    """Print the URDF of a TOML description (a shipped robot's name or a file), or write it to ``-o FILE``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``description`` (a shipped robot's name or a file) and ``output`` (a file or None).

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    KinematicsError
        If the description is invalid or the output file cannot be written.
    """
    description = args.description
    text = load_description(shipped_path(description) if description in shipped_names() else description).to_urdf()
    if args.output is None:
        sys.stdout.write(text)
        return 0
    try:
        with open(args.output, "w", encoding="utf-8") as file:
            file.write(text)
    except OSError as error:
        raise KinematicsError(f"cannot write {args.output}: {error.strerror or error}") from None
    return 0


def view(args: argparse.Namespace) -> int:
    """Serve the robot at q in the browser until Enter (on a terminal), Ctrl-C or SIGTERM.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``robot``, ``xacro_arg``, ``q``, ``port`` and ``degrees``.

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    KinematicsError
        If the robot cannot be loaded, ``q`` has not one value per degree of freedom, or the viewer cannot
        serve on ``port``.
    """
    from ..viewer import Viewer  # meshcat: only for the commands that serve a page

    robot = _load(args.robot, args)
    q = None if args.q is None else _q(robot, args.q, degrees=args.degrees)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))  # unwinds through the viewer's `with`
    with Viewer(robot, q, port=args.port, open_browser=has_display()):
        try:
            if sys.stdin.isatty():
                input("Press Enter (or Ctrl-C) to stop. ")
            else:
                print("Serving until interrupted (Ctrl-C or SIGTERM).", flush=True)
                while True:
                    signal.pause()
        except (EOFError, KeyboardInterrupt):
            pass
    return 0


def teach(args: argparse.Namespace) -> int:
    """Serve the teach page of the robot until Ctrl-C or SIGTERM.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``robot``, ``q`` and ``port``.

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    KinematicsError
        If the robot cannot be loaded, ``q`` has not one value per degree of freedom, or the page cannot be
        served on ``port``.
    """
    from ..viewer.teach_page import TeachServer  # tornado and meshcat: only for the commands that serve a page

    robot = _load(args.robot, args)
    q = None if args.q is None else _q(robot, args.q)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))  # unwinds through the server's `with`
    with TeachServer(robot, q, port=args.port, open_browser=has_display()) as page:
        print("Serving until interrupted (Ctrl-C or SIGTERM).", flush=True)
        try:
            page.wait()
        except KeyboardInterrupt:  # Ctrl-C: the `with` closes the server
            return 0
    return 0


def check(args: argparse.Namespace) -> int:
    """Compare Pinocchio's FK and Jacobian with independent references at random configurations.

    A progress bar goes to stderr when it is a terminal.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``robot``, ``xacro_arg``, ``samples``, ``seed`` and ``frame``.

    Returns
    -------
    int
        The exit status: 0 if every comparison is within its tolerance, else 1.

    Raises
    ------
    KinematicsError
        If the robot cannot be loaded or ``frame`` is unknown.
    """
    from ..crosscheck import CheckRow, check_robot, format_rows  # yourdfpy and trimesh: only for `check`

    robot = _load(args.robot, args)
    rng = np.random.default_rng(args.seed)  # one generator through every chunk: the same samples as one call
    rows: dict[str, CheckRow] = {}
    with tqdm(total=args.samples, desc="check", unit="q", file=sys.stderr, disable=not sys.stderr.isatty()) as bar:
        for start in range(0, args.samples, CHECK_CHUNK):
            n = min(CHECK_CHUNK, args.samples - start)
            for row in check_robot(robot, samples=n, rng=rng, frame=args.frame):
                old = rows.get(row.name)
                rows[row.name] = row if old is None or row.skipped else CheckRow(
                    row.name, old.samples + n, max(old.deviation, row.deviation), row.tolerance)
            bar.update(n)
    results = list(rows.values())
    print(f"{robot.name}: {robot.dof} degrees of freedom, frame {robot.ee_frame if args.frame is None else args.frame}")
    print(format_rows(results))
    return 0 if all(row.ok for row in results) else 1


# -- parser -----------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    """The parser of the ``kinematics`` command, with one subcommand per command.

    Each subcommand's parse sets ``run``, the function that executes it, and ``command``, its name.

    Returns
    -------
    argparse.ArgumentParser
        The parser (a usage error is one line on stderr and exit status 2); ``docs/cli.md`` documents the
        commands from it.
    """
    parser = _TerseParser(prog="kinematics", description="Robot kinematics from the command line.", epilog=EXAMPLES,
                    formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(
        name: str, run: Callable[[argparse.Namespace], int], help: str, examples: str
    ) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help, description=help, epilog="examples:\n" + examples,
                                  formatter_class=argparse.RawDescriptionHelpFormatter)
        sub.set_defaults(run=run)
        return sub

    def robot_argument(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("robot", metavar="ROBOT",
                         help="a robot name (`kinematics list`), or a URDF, xacro, MJCF or TOML description file")
        sub.add_argument("--xacro-arg", action="append", type=xacro_pair, metavar="NAME:=VALUE",
                         help="an argument of a .xacro ROBOT (repeatable)")

    def frame_argument(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("--frame", metavar="F", help="frame name (default: the end effector)")

    sub = command("demo", demo, "the main job: FK, Jacobian, IK and the browser preview on the Panda",
                  "  kinematics demo\n  kinematics demo --rotations\n")
    sub.add_argument("--rotations", action="store_true", help="print the chapter's Examples 3.4 and 3.5 instead")
    sub.add_argument("--port", type=port_number, metavar="P",
                     help="viewer HTTP port (default: the first free one from 7000)")

    sub = command("info", info, "joints, limits, frames (and the DH table) of a robot",
                  "  kinematics info panda\n  kinematics info puma560 --degrees\n")
    robot_argument(sub)
    add_degrees_argument(sub)

    sub = command("fk", fk, "forward kinematics: the pose of a frame at q",
                  "  kinematics fk planar_2r --q 0.5 -0.25\n"
                  "  kinematics fk ur5 --q 0 -1.57 1.57 0 1.57 0 --frame wrist_1_link --json\n")
    robot_argument(sub)
    sub.add_argument("--q", nargs="*", type=finite_number, default=[], metavar="Q",
                     help="joint coordinates [rad or m], one per degree of freedom (none for a robot without any)")
    frame_argument(sub)
    sub.add_argument("--relative-to", metavar="F",
                     help="give the pose in the axes of frame F (default: the world)")
    sub.add_argument("--json", action="store_true", help="print one JSON object")
    add_degrees_argument(sub)

    sub = command("jacobian", jacobian, "the geometric Jacobian (6 × dof, rows vx vy vz ωx ωy ωz) of a frame at q",
                  "  kinematics jacobian planar_2r --q 0.5 -0.25\n"
                  "  kinematics jacobian panda --q 0 0 0 -1.5 0 1.5 0 0 0 --reference local --json\n")
    robot_argument(sub)
    sub.add_argument("--q", nargs="*", type=finite_number, default=[], metavar="Q",
                     help="joint coordinates [rad or m], one per degree of freedom (none for a robot without any)")
    frame_argument(sub)
    sub.add_argument("--reference", choices=("world", "local"), default="world",
                     help="world: origin velocity and ω in world axes (default); local: both in the frame's axes")
    sub.add_argument("--json", action="store_true", help="print one JSON object")
    add_degrees_argument(sub)

    sub = command("ik", ik,
                  "inverse kinematics: q that puts a frame at a position (and orientation); exit 1 if not solved",
                  "  kinematics ik planar_2r --position 0.6 0.4 0\n"
                  "  kinematics ik ur5 --position 0.4 0.2 0.3 --rpy 3.1416 0 0\n"
                  "  kinematics ik panda --position 0.4 0 0.5 --quat 0 1 0 0 --json\n"
                  "  kinematics ik ur5 --position 0.4 0.2 0.3 --rpy 3.1416 0 0 --all   # every analytic branch\n")
    robot_argument(sub)
    sub.add_argument("--position", nargs=3, type=finite_number, required=True, metavar=("X", "Y", "Z"),
                     help="target position [m] in the world")
    orientation = sub.add_mutually_exclusive_group()
    orientation.add_argument("--rpy", nargs=3, type=finite_number, metavar=("R", "P", "Y"),
                             help="target roll, pitch, yaw [rad, or deg with --degrees] about the fixed x, y, z axes "
                                  "(R = Rz Ry Rx)")
    orientation.add_argument("--quat", nargs=4, type=finite_number, metavar=("W", "X", "Y", "Z"),
                             help="target orientation, unit quaternion [w x y z]")
    frame_argument(sub)
    sub.add_argument("--q0", nargs="+", type=finite_number, metavar="Q",
                     help="initial guess (default: the nearest of a table of samples)")
    sub.add_argument("--seed", type=seed_number, default=0, help="random seed for restarts (default 0)")
    sub.add_argument("--method", choices=("dls", "pinv", "transpose", "analytic"), default="dls",
                     help="damped least squares (default), pseudo-inverse, Jacobian transpose, or the analytic "
                          "branch nearest --q0 (arms EAIK decomposes; needs an orientation)")
    sub.add_argument("--all", action="store_true",
                     help="print every analytic branch instead of one solution (robot.ik_solutions; needs an "
                          "orientation)")
    sub.add_argument("--json", action="store_true", help="print one JSON object")
    add_degrees_argument(sub)

    sub = command("urdf", urdf, "the URDF of a TOML description: a shipped robot or a description file",
                  "  kinematics urdf puma560\n  kinematics urdf my_arm.toml -o my_arm.urdf\n")
    sub.add_argument("description", metavar="DESCRIPTION",
                     help="a shipped robot's name (puma560, youbot_like, ...) or a TOML description file")
    sub.add_argument("-o", "--output", metavar="FILE", help="write the URDF to FILE instead of printing it")

    sub = command("view", view, "show a robot at q in the browser (meshcat, bound to 127.0.0.1)",
                  "  kinematics view panda\n  kinematics view puma560 --q 0 0.5 -0.5 0 0.3 0 --port 7001\n")
    robot_argument(sub)
    sub.add_argument("--q", nargs="+", type=finite_number, metavar="Q",
                     help="joint coordinates (default: the neutral configuration)")
    sub.add_argument("--port", type=port_number, metavar="P", help="HTTP port (default: the first free one from 7000)")
    add_degrees_argument(sub)

    sub = command("list", robots, "every robot name ROBOT may be: shipped robots and example-robot-data",
                  "  kinematics list\n  kinematics list --json\n")
    sub.add_argument("--json", action="store_true", help='print {"robots": [{"name", "source"}]}')

    sub = command("teach", teach, "drive a robot from the browser: joint sliders, live pose and Jacobian, IK target",
                  "  kinematics teach panda\n"
                  "  kinematics teach puma560 --q 0 0.5 -0.5 0 0.3 0 --port 7001\n")
    robot_argument(sub)
    sub.add_argument("--q", nargs="+", type=finite_number, metavar="Q",
                     help="first joint coordinates (default: the neutral configuration, moved into the limits)")
    sub.add_argument("--port", type=port_number, metavar="P", help="HTTP port (default: the first free one from 7000)")

    sub = command("check", check, "Pinocchio vs closed forms and finite differences; exit 1 on mismatch",
                  "  kinematics check panda\n  kinematics check scara --samples 1000\n")
    robot_argument(sub)
    sub.add_argument("--samples", type=sample_count, default=200,
                     help=f"random configurations to compare (default 200, at most {MAX_SAMPLES})")
    sub.add_argument("--seed", type=seed_number, default=0, help="random seed (default 0)")
    frame_argument(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``kinematics`` console script: parse the arguments and run the command.

    An error of the input (``KinematicsError``, ``OSError``) is printed as one line on stderr.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name; None is ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 success; 1 an IK or check that did not succeed, or a closed output pipe; 2 bad
        input; 130 Ctrl-C.

    Raises
    ------
    SystemExit
        From argparse: status 0 after ``--help``, 2 on a usage error.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    tolerant_streams()  # an ASCII terminal shows "w" for "ω" instead of a UnicodeEncodeError
    args = build_parser().parse_args(shield_negative_numbers(argv))
    try:
        return args.run(args)
    except BrokenPipeError:  # the reader went away (`kinematics info panda | head`): stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except (KinematicsError, OSError) as error:
        message = " ".join(str(error).split())
        print(f"kinematics {args.command}: error: {message}", file=sys.stderr)
        return 2
    except (RecursionError, MemoryError) as error:  # a last guard: input beyond what the checks foresaw
        what = "nests too deeply" if isinstance(error, RecursionError) else "needs more memory than there is"
        print(f"kinematics {args.command}: error: the input {what} ({type(error).__name__})", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(file=sys.stderr)
        return 130
