"""``kinematics demo``: the toolkit's main job on a bundled robot, and the chapter's rotation examples.

:func:`robot_demo` loads the Franka Panda of example-robot-data, prints its link poses (forward
kinematics) and its Jacobian at a ready pose, solves an inverse kinematics problem for a hand
target moved by ``TARGET_OFFSET`` (10 cm along the world x-axis and 10 cm down: 14 cm away, same
orientation), and serves the browser preview (the motion to the IK solution, the hand's path and
sampled workspace points). :func:`rotation_examples` prints the chapter's Examples 3.4
and 3.5 worked by the library.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable

import numpy as np

from ..robot import load
from ..spatial import euler_to_matrix, invert_transform, make_transform, matrix_to_axis_angle, matrix_to_quat
from .tables import format_matrix, format_table, number

ROBOT = "panda"
READY = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4, 0.02, 0.02])
"""[rad, m] The Panda's usual ready pose (fingers half open)."""
TARGET_OFFSET = np.array([0.1, 0.0, -0.1])
"""[m] World displacement of the hand target from the ready pose; the orientation stays."""
WORKSPACE_SAMPLES = 2000
FRAMES_SHOWN = 20


def robot_demo(port: int | None = None, interactive: bool | None = None) -> int:
    """Run the demo on the Panda: print FK, the Jacobian and an IK solution, then show them in the browser.

    The viewer serves until Enter when ``interactive``, else it stops at once.

    Parameters
    ----------
    port : int, optional
        The viewer's HTTP port; None is the first free one from 7000.
    interactive : bool, optional
        Wait for Enter before stopping the viewer; None is whether stdin is a terminal.

    Returns
    -------
    int
        The exit status: 0 if the IK was solved, else 1.

    Raises
    ------
    KinematicsError
        If the Panda cannot be loaded (example-robot-data) or the viewer cannot serve on ``port``.
    """
    from ..viewer import Viewer  # meshcat

    robot = load(ROBOT)
    q = READY
    print(f"Robot: {robot.name} from example-robot-data, {robot.dof} degrees of freedom, end effector {robot.ee_frame}")
    print(f"q = {_vector(q)}\n")

    print("Forward kinematics: link poses in the world (position [m], quaternion [w x y z])")
    poses = robot.fk_frames(q)
    links = [name for name in robot.frame_names if name.startswith("panda_link") or name == robot.ee_frame]
    rows = [[name, *map(number, poses[name][:3, 3]), *map(number, matrix_to_quat(poses[name][:3, :3]))]
            for name in links]
    print(format_table(rows, ["frame", "x", "y", "z", "w", "qx", "qy", "qz"]) + "\n")

    J = robot.jacobian(q)
    print(f"Jacobian of {robot.ee_frame} (world axes; rows vx vy vz [m/s], ωx ωy ωz [rad/s] per unit joint rate)")
    print(format_matrix(J, ["vx", "vy", "vz", "ωx", "ωy", "ωz"], [f"q{k + 1}" for k in range(robot.dof)]) + "\n")

    H_target = robot.fk(q)
    H_target[:3, 3] += TARGET_OFFSET
    result = robot.ik(H_target, q0=q, rng=0)
    print(f"Inverse kinematics: hand to {_vector(H_target[:3, 3])} m, same orientation, from q")
    print(f"  {'solved' if result.success else 'NOT solved'} in {result.iterations} iterations:"
          f" position error {result.position_error:.2e} m, orientation error {result.orientation_error:.2e} rad")
    print(f"  q = {_vector(result.q)}\n")

    with Viewer(robot, q, open_browser=has_display(), port=port) as viewer:
        viewer.animate(np.linspace(q, result.q, 50), dt=0.04, repetitions=3)
        Q = robot.random_q_batch(WORKSPACE_SAMPLES, 0)
        viewer.show_points(robot.fk_batch(Q)[:, :3, 3], size=0.008)
        print("Browser preview: the hand moving to the IK solution, its path, and sampled workspace points.")
        if interactive if interactive is not None else sys.stdin.isatty():
            try:
                input("Press Enter (or Ctrl-C) to stop the viewer. ")
            except (EOFError, KeyboardInterrupt):
                print()
        else:
            print("stdin is not a terminal: the viewer stops now (keep one open with `kinematics view panda`).")
    return 0 if result.success else 1


def _vector(v: Iterable[float]) -> str:
    return "[" + ", ".join(number(x) for x in v) + "]"


def has_display() -> bool:
    """Whether a graphical session is likely: ``DISPLAY`` or ``WAYLAND_DISPLAY`` is set.

    Returns
    -------
    bool
        True if either environment variable is set and not empty.
    """
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def rotation_examples() -> int:
    """Print the chapter's Examples 3.4 (treasure chest) and 3.5 (document viewer) worked by the library.

    Returns
    -------
    int
        The exit status, 0.
    """
    angles = np.full(3, np.pi / 2)
    print("Example 3.4 — treasure chest, XYZ Euler angles (π/2, π/2, π/2)")
    for frame, eq in (("fixed", "3.115"), ("current", "3.124")):
        R = euler_to_matrix(angles, "XYZ", frame)
        axis, angle = matrix_to_axis_angle(R)
        print(f"  {frame} frame (Eq. {eq}): R =\n{format_matrix(R)}")
        print(f"    quaternion [w x y z] = {np.round(matrix_to_quat(R), 4)},"
              f" axis {np.round(axis, 4)} angle {np.degrees(angle):.1f}°")
    H_2_1 = make_transform([[0, -1, 0], [-1, 0, 0], [0, 0, -1]], [0.5, 0.5, 1.0])
    H_3_1 = make_transform([[0, 1, 0], [-1, 0, 0], [0, 0, 1]], [0.5, 0.5, 0.0])
    H_3_2 = invert_transform(H_2_1) @ H_3_1
    print("Example 3.5 — document viewer: H_3^2 = (H_2^1)^-1 H_3^1 (Eq. 3.149)")
    print(format_matrix(H_3_2))
    print(f"  the object is {H_3_2[2, 3]:.2f} m along the camera's optical axis z")
    return 0
