"""Exercises of notebook 04, forward kinematics with DH tables (§3.7).

A student's table is built into a Robot (``Robot.from_dh``: DH table → URDF → Pinocchio) and its hand pose is
compared, over random joint values, with the published table multiplied out by hand (Eq. 3.162)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._core import Wrong, exercise, hand_dh

Row = tuple[float, float, float, float, str]
"""(a [m], α [rad], d [m], θ [rad], joint) of one standard DH row."""

PLANAR_2R: list[Row] = [(0.5, 0.0, 0.0, 0.0, "revolute"), (0.5, 0.0, 0.0, 0.0, "revolute")]
STANFORD: list[Row] = [  # R. P. Paul (1981), Stanford AIM-177; as robots/stanford_arm.toml
    (0.0, -np.pi / 2, 0.412, 0.0, "revolute"),
    (0.0, np.pi / 2, 0.154, 0.0, "revolute"),
    (0.0, 0.0, 0.0, -np.pi / 2, "prismatic"),
    (0.0, -np.pi / 2, 0.0, 0.0, "revolute"),
    (0.0, np.pi / 2, 0.0, 0.0, "revolute"),
    (0.0, 0.0, 0.263, 0.0, "revolute"),
]
SCARA: list[Row] = [  # Adept Cobra 600 geometry (Corke, Robotics Toolbox); as robots/scara.toml
    (0.325, 0.0, 0.387, 0.0, "revolute"),
    (0.275, np.pi, 0.0, 0.0, "revolute"),
    (0.0, 0.0, 0.0, 0.0, "prismatic"),
    (0.0, 0.0, 0.0, 0.0, "revolute"),
]
SAMPLES = 12
"""Random configurations at which the student's table is compared."""


def hand_fk(rows: list[Row], q: NDArray[np.float64]) -> list[NDArray[np.float64]]:
    """Frames {0} … {n} of a standard DH table, multiplied out by hand.

    The products of the link transforms of Eq. 3.162 (Eq. 3.159); a joint value adds to θ of a revolute row
    and to d of any other row.

    Parameters
    ----------
    rows : list of tuple
        The rows (a [m], α [rad], d [m], θ [rad], joint), ``joint`` "revolute" or "prismatic".
    q : ndarray, shape (n,)
        One joint value [rad or m] per row.

    Returns
    -------
    list of ndarray, shape (4, 4)
        The n + 1 homogeneous transforms of frames {0} (the identity) to {n} in frame {0}.

    Raises
    ------
    ValueError
        If ``q`` and ``rows`` differ in length.
    """
    frames, H = [np.eye(4)], np.eye(4)
    for (a, alpha, d, theta, joint), qi in zip(rows, q, strict=True):
        H = H @ (hand_dh(a, alpha, d, theta + qi) if joint == "revolute" else hand_dh(a, alpha, d + qi, theta))
        frames.append(H)
    return frames


def _table(answer: Any) -> Any:
    """The answer as a DHTable: a DHTable, a list of DHLink, or a list of rows (a, α, d, θ[, joint])."""
    from ..dh import DHLink, DHTable
    from ..errors import KinematicsError

    if isinstance(answer, DHTable):
        return answer
    try:
        links = []
        for row in answer:
            if isinstance(row, DHLink):
                links.append(row)
            elif isinstance(row, dict):
                links.append(DHLink(**row))
            else:
                links.append(DHLink(*row))
        return DHTable(links)
    except (TypeError, KinematicsError) as error:
        raise Wrong(f"the answer must be a DHTable, a list of DHLink or of rows (a, alpha, d, theta, joint): "
                    f"{error}") from None


def check_table(answer: Any, reference: list[Row], name: str) -> str:
    """Compare a student's DH table, built into a Robot through Pinocchio, with a reference table.

    The joint kinds are compared one by one, then the hand pose of ``Robot.from_dh`` with that of
    ``hand_fk(reference, q)`` at ``SAMPLES`` random configurations (seeded: the same every time). On a miss the
    message says up to which frame the origins agree, and so which row to look at.

    Parameters
    ----------
    answer : DHTable, or list of DHLink, dict or tuple
        A standard-convention ``DHTable``, or its links: ``DHLink`` objects, their keyword dicts, or rows
        (a [m], alpha [rad], d [m], theta [rad][, joint]).
    reference : list of tuple
        The published rows (a [m], α [rad], d [m], θ [rad], joint).
    name : str
        The robot's name, for the messages.

    Returns
    -------
    str
        The message of a right answer.

    Raises
    ------
    Wrong
        If the answer cannot be read as a DH table, is not in the standard convention, moves a different number
        or kind of joints, or misses the reference hand pose by more than 1e-6 m or 1e-6 rad.
    """
    from ..robot import Robot

    table = _table(answer)
    if table.convention != "standard":
        raise Wrong("use the standard convention of the chapter (Eq. 3.162)")
    kinds = [link.joint for link in table.links if link.movable]
    wanted = [row[4] for row in reference]
    if len(kinds) != len(wanted):
        raise Wrong(f"the {name} has {len(wanted)} joints; your table moves {len(kinds)}")
    for i, (kind, want) in enumerate(zip(kinds, wanted, strict=True), start=1):
        if kind != want:
            raise Wrong(f"joint {i} of the {name} is {want}; yours is {kind}")
    robot = Robot.from_dh(table)
    rng = np.random.default_rng(0)
    for _ in range(SAMPLES):
        q = np.array([rng.uniform(-np.pi, np.pi) if kind == "revolute" else rng.uniform(0.0, 0.5) for kind in wanted])
        H = robot.fk(q, table.ee_frame)
        frames = hand_fk(reference, q)
        miss_p = float(np.linalg.norm(H[:3, 3] - frames[-1][:3, 3]))
        miss_r = float(np.arccos(np.clip((np.trace(H[:3, :3].T @ frames[-1][:3, :3]) - 1) / 2, -1, 1)))
        if miss_p > 1e-6 or miss_r > 1e-6:
            agree = 0  # frames {0} … {agree} have the reference's origins
            for i in range(1, len(frames)):
                if not np.allclose(robot.fk(q, f"frame_{i}")[:3, 3], frames[i][:3, 3], atol=1e-6):
                    break
                agree = i
            hint = (f"the frame origins agree up to {{{agree}}}, so look at row {agree + 1}" if agree < len(reference)
                    else "every frame origin agrees, so look at the axes (α and the constant θ)")
            raise Wrong(f"at q = {np.round(q, 3).tolist()} the hand is {miss_p * 1000:.1f} mm and {miss_r:.3f} rad "
                        f"from the {name}'s; {hint}")
    return f"the hand pose agrees with the {name}'s at {SAMPLES} random configurations (through Pinocchio)"


@exercise("04.1", "the DH table of the planar 2R arm",
          "a DHTable (or a list of rows (a, alpha, d, theta, joint)) of the planar 2R arm with l1 = l2 = 0.5 m")
def planar_2r(answer: Any) -> str:
    """Check exercise 04.1, the DH table of the planar 2R arm with l1 = l2 = 0.5 m.

    Parameters
    ----------
    answer : DHTable, or list of DHLink, dict or tuple
        A standard-convention ``DHTable``, or its links: ``DHLink`` objects, their keyword dicts, or rows
        (a [m], alpha [rad], d [m], theta [rad][, joint]).

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not such a table, is not in the standard convention, has the wrong number or kinds of
        joints, or puts the hand elsewhere; ``check_table`` says where to look.
    """
    return check_table(answer, PLANAR_2R, "planar 2R arm")


@exercise("04.2", "the DH table of the Stanford arm",
          "a DHTable (or a list of six rows (a, alpha, d, theta, joint), m and rad) of the Stanford arm, RRPRRR "
          "with a spherical wrist: the standard DH table of the joint axes and the tool frame that the exercise "
          "gives at q = 0")
def stanford(answer: Any) -> str:
    """Check exercise 04.2, the DH table of the Stanford arm (RRPRRR with a spherical wrist).

    Parameters
    ----------
    answer : DHTable, or list of DHLink, dict or tuple
        A standard-convention ``DHTable``, or its links: ``DHLink`` objects, their keyword dicts, or rows
        (a [m], alpha [rad], d [m], theta [rad][, joint]).

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not such a table, is not in the standard convention, has the wrong number or kinds of
        joints, or puts the hand elsewhere; ``check_table`` says where to look.
    """
    return check_table(answer, STANFORD, "Stanford arm")


@exercise("04.3", "the DH table of a SCARA",
          "a DHTable (or list of rows) of the SCARA with the Adept Cobra 600 geometry: d1 = 0.387, a1 = 0.325, "
          "a2 = 0.275 m, the quill (joint 3, prismatic) moving down as q3 grows, joint 4 turning the tool")
def scara(answer: Any) -> str:
    """Check exercise 04.3, the DH table of a SCARA with the Adept Cobra 600 geometry.

    Parameters
    ----------
    answer : DHTable, or list of DHLink, dict or tuple
        A standard-convention ``DHTable``, or its links: ``DHLink`` objects, their keyword dicts, or rows
        (a [m], alpha [rad], d [m], theta [rad][, joint]).

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not such a table, is not in the standard convention, has the wrong number or kinds of
        joints, or puts the hand elsewhere; ``check_table`` says where to look.
    """
    return check_table(answer, SCARA, "SCARA")
