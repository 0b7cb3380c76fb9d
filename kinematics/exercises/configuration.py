"""Exercises of notebook 03, configuration spaces (§3.6)."""

from __future__ import annotations

import re
from collections import Counter
from typing import Any

import numpy as np

from ._core import Wrong, as_array, exercise, same_angles, wrap

_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹", "0123456789")


def parse_space(text: str) -> Counter[str]:
    """The factors of a product of spaces written like "ℝ³ × SO(3) × 𝕊 × ℝ" or "R^3 x SO(3) x S x R".

    Parameters
    ----------
    text : str
        Factors ℝ, ℝⁿ, 𝕊, 𝕊², SO(3) (or R, R^n, S, S^2, SO(3)) joined by ×, x or *; SO(3) may also be written
        𝕊³, S^3 or ℝP³, and a power as a superscript, ``^n`` or ``**n``.

    Returns
    -------
    collections.Counter of str
        How many times each factor occurs, powers counted: "R" (lines), "S" (circles), "S2" (spheres) and
        "SO3" (orientations).

    Raises
    ------
    Wrong
        If a factor is empty or not one of those above.
    """
    text = text.translate(_SUPERSCRIPTS).replace("ℝ", "R").replace("𝕊", "S").replace("**", "^")
    text = re.sub(r"\s+", "", text)
    factors: Counter[str] = Counter()
    for part in re.split(r"[×x*]", text):
        if not part:
            raise Wrong(f"cannot read the space {text!r}: an empty factor (two × in a row?)")
        match = re.fullmatch(r"(SO\(3\)|RP\^?3|S\^?3|S\^?2|R|S)\^?(\d*)", part)
        if match is None:
            raise Wrong(f"cannot read the factor {part!r}: write ℝ, ℝⁿ, 𝕊, SO(3) (or R, R^n, S, SO(3)) joined by ×")
        name, power = match.group(1), int(match.group(2) or 1)
        if name in ("SO(3)", "RP^3", "RP3", "S^3", "S3"):
            factors["SO3"] += power
        elif name in ("S^2", "S2"):
            factors["S2"] += power
        else:
            factors[name] += power
    return factors


@exercise("03.1", "configuration space of a drone carrying a two-joint arm",
          "a pair (dimension, space) such as (5, 'ℝ² × 𝕊 × 𝕊 × 𝕊') — a quadrotor flying freely in space carries "
          "an arm whose first joint turns and whose second slides")
def drone_arm(answer: Any) -> str:
    """Check exercise 03.1, the configuration space of a drone carrying a two-joint arm.

    Parameters
    ----------
    answer : tuple of (int, str)
        ``(dimension, space)``, the space written as ``parse_space`` reads it, such as ``(5, 'ℝ² × 𝕊')``.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not such a pair, the space cannot be read or has the wrong factors, or the dimension is
        not the right whole number; the message says what is off.
    """
    if isinstance(answer, str):
        raise Wrong("the answer must be a pair (dimension, space), e.g. (5, 'ℝ² × 𝕊 × 𝕊 × 𝕊')")
    try:
        dimension, text = answer
    except (TypeError, ValueError):
        raise Wrong("the answer must be a pair (dimension, space), e.g. (5, 'ℝ² × 𝕊 × 𝕊 × 𝕊')") from None
    if not isinstance(text, str):
        raise Wrong(f"the space must be text such as 'ℝ³ × 𝕊'; got {type(text).__name__}")
    factors = parse_space(text)
    # by hand (Eqs. 3.154, 3.155, 3.156): the body's pose ℝ³ × SO(3), a revolute joint 𝕊, a prismatic joint ℝ
    expected = Counter({"R": 4, "SO3": 1, "S": 1})
    problems = []
    if factors["S2"]:
        problems.append("𝕊² is the sphere of directions, which no factor here is")
    if factors["S"] >= 3 and factors["SO3"] == 0:
        problems.append("three circles 𝕊 × 𝕊 × 𝕊 are three joints, not the orientation of one body (§3.6.1)")
    elif factors["SO3"] != 1:
        problems.append(f"the body's orientation is one SO(3) factor (the chapter's 𝕊³); you have {factors['SO3']}")
    if factors["R"] != expected["R"]:
        problems.append(f"count the lines: the body's position and the sliding joint give {expected['R']} "
                        f"factors ℝ; you have {factors['R']}")
    if factors["S"] != expected["S"] and not (factors["S"] >= 3 and factors["SO3"] == 0):
        problems.append(f"count the circles: one revolute joint gives one 𝕊; you have {factors['S']}")
    if problems:
        raise Wrong("; ".join(problems))
    if not isinstance(dimension, (int, np.integer)) or isinstance(dimension, bool):
        raise Wrong(f"the dimension must be a whole number; got {dimension!r}")
    if dimension != 8:
        raise Wrong(f"the space is right, but its dimension is not {dimension}: SO(3) counts 3")
    return "ℝ³ × SO(3) × 𝕊 × ℝ, 3 + 3 + 1 + 1 = 8 coordinates (Eq. 3.156)"


Q0_032, Q1_032 = np.array([3.0, -2.9]), np.array([-3.0, 2.9])


@exercise("03.2", "the short way round the torus",
          "an array (Δθ1, Δθ2) [rad]: the smallest joint motion from q0 = (3.0, −2.9) to q1 = (−3.0, 2.9) of a 2R arm")
def torus_difference(answer: Any) -> str:
    """Check exercise 03.2, the shortest joint motion between two configurations of a 2R arm.

    Parameters
    ----------
    answer : array_like, shape (2,)
        (Δθ1, Δθ2) [rad] from q0 = (3.0, −2.9) to q1 = (−3.0, 2.9).

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not two finite numbers, is q1 − q0 unwrapped, turns more than half a turn, or does not
        take q0 to q1 (modulo 2π) the short way.
    """
    dq = as_array(answer, (2,), "Δq")
    solution = wrap(Q1_032 - Q0_032)  # each angle brought into (−π, π]
    if np.allclose(dq, Q1_032 - Q0_032, atol=1e-6):
        raise Wrong("that is q1 − q0 of the numbers; on the circle an angle and the angle ± 2π are the same")
    if not np.all(np.abs(dq) <= np.pi + 1e-9):
        raise Wrong("a shortest turn is never more than half a turn (|Δθ| ≤ π)")
    if not same_angles(dq, solution, 1e-6):
        raise Wrong("q0 + Δq does not land on q1 (modulo 2π) for every joint")
    if not np.allclose(dq, solution, atol=1e-6):
        raise Wrong("q0 + Δq lands on q1, but one of your turns is not the shorter way")
    return f"Δq = ({solution[0]:.4f}, {solution[1]:.4f}) rad — as space.difference computes it"


DIRECTION_033 = np.array([0.5, 0.5, -np.sqrt(0.5)])


def pointing(pan: float, tilt: float) -> np.ndarray:
    """The tilt link's x axis of the pan-tilt, Rz(pan) Ry(tilt) e_x, written out.

    Parameters
    ----------
    pan : float
        The pan angle [rad], about z.
    tilt : float
        The tilt angle [rad], about the panned y axis.

    Returns
    -------
    ndarray, shape (3,)
        The unit vector the link points along, in the base frame.
    """
    return np.array([np.cos(pan) * np.cos(tilt), np.sin(pan) * np.cos(tilt), -np.sin(tilt)])


@exercise("03.3", "every pan-tilt configuration pointing one way",
          "an (n, 2) array of (pan, tilt) [rad] in (−π, π]: every configuration of the pan-tilt that points its link "
          "along d = (0.5, 0.5, −√2/2)")
def pan_tilt(answer: Any) -> str:
    """Check exercise 03.3, every configuration of the pan-tilt that points its link along one direction.

    Parameters
    ----------
    answer : array_like, shape (n, 2)
        Configurations (pan, tilt) [rad] pointing the link along d = (0.5, 0.5, −√2/2).

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not an (n, 2) array of finite numbers, one configuration points elsewhere, two are the
        same point of the torus, or one of the two configurations is missing.
    """
    Q = as_array(answer, (None, 2), "the configurations")
    # by hand: −sin t = −√2/2 → t = π/4 or 3π/4; then (cos p, sin p) cos t = (0.5, 0.5)
    solutions = np.array([[np.pi / 4, np.pi / 4], [-3 * np.pi / 4, 3 * np.pi / 4]])
    for pan, tilt in Q:
        miss = float(np.linalg.norm(pointing(pan, tilt) - DIRECTION_033))
        if miss > 1e-6:
            raise Wrong(f"(pan, tilt) = ({pan:.4f}, {tilt:.4f}) points {miss:.3g} away from d")
    distinct = [q for i, q in enumerate(Q) if not any(same_angles(q, Q[j]) for j in range(i))]
    if len(distinct) < len(Q):
        raise Wrong("two of your configurations are the same point of the torus (they differ by whole turns)")
    found = sum(any(same_angles(q, s) for q in Q) for s in solutions)
    if found < len(solutions):
        raise Wrong(f"all yours point along d, but you have {found} of the {len(solutions)} configurations that do: "
                    "the torus covers the sphere of directions twice")
    return "two configurations, (π/4, π/4) and (−3π/4, 3π/4): the torus maps 2-to-1 onto the sphere"


@exercise("03.4", "the belt trick: following a loop of rotations with quaternions",
          "a pair (q_2π, q_4π): the unit quaternions [w, x, y, z] reached at the end of the loops Rz(2πt) and Rz(4πt), "
          "t from 0 to 1, when q starts at [1, 0, 0, 0] and changes continuously")
def belt_trick(answer: Any) -> str:
    """Check exercise 03.4, the quaternions reached by following the loops Rz(2πt) and Rz(4πt) continuously.

    Parameters
    ----------
    answer : array_like, shape (2, 4)
        ``(q_2π, q_4π)``: unit quaternions [w, x, y, z] at t = 1, starting from [1, 0, 0, 0] at t = 0.

    Returns
    -------
    str
        The message of a right answer: what it shows.

    Raises
    ------
    Wrong
        If the answer is not two unit quaternions, or either is not where the continuous lift of the loop ends.
    """
    Q = as_array(answer, (2, 4), "(q_2π, q_4π)")
    if not np.allclose(np.linalg.norm(Q, axis=1), 1.0, atol=1e-6):
        raise Wrong("both must be unit quaternions")
    # by hand: the continuous lift of Rz(φ) is (cos φ/2, 0, 0, sin φ/2); φ = 2π → −1, φ = 4π → +1
    if np.allclose(Q[0], [1, 0, 0, 0], atol=1e-6):
        raise Wrong("q_2π = [1, 0, 0, 0] is the canonical quaternion (w ≥ 0) of the identity; follow the loop: "
                    "q(t) = (cos πt, 0, 0, sin πt) changes continuously — where is it at t = 1?")
    if not np.allclose(Q[0], [-1, 0, 0, 0], atol=1e-6):
        raise Wrong("q_2π is wrong: it must be a quaternion of the identity rotation, ±[1, 0, 0, 0]")
    if not np.allclose(Q[1], [1, 0, 0, 0], atol=1e-6):
        raise Wrong("q_2π is right; q_4π is not — after two turns, where does (cos 2πt, 0, 0, sin 2πt) end?")
    return ("q_2π = −1 and q_4π = +1: one turn is a loop in SO(3) whose lift does not close (it cannot shrink to a "
            "point); two turns lift to a closed loop on 𝕊³ and can be undone — SO(3) = 𝕊³/±1 = ℝP³")
