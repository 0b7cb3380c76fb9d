"""A model's named frames, and the frame a robot's methods use when none is named: its end effector."""

from __future__ import annotations

from xml.sax.saxutils import escape

import pinocchio as pin

from ..urdf.write import joint, origin
from ..urdf.write import link as link_element

EE_WORDS = ("tcp", "tool", "end_effector", "eef", "ee", "flange", "hand", "gripper")
"""Link-name words that mark an end effector, most specific first."""

GRIPPER_DEPTH = 2
"""A branch whose sub-chains have at most this many joints is a gripper, not a new limb."""

JAW_WORDS = ("gripper", "jaw", "finger")
"""Words in a joint's or link's name that mark a gripper's moving part."""

HAND_WORDS = ("hand", "finger", "thumb", "index", "middle", "ring", "little", "pinky", "knuckle")
"""Words in joint names that mark the fingers of a hand (a branch of sub-chains longer than a gripper's)."""


def frame_ids(model: pin.Model) -> dict[str, int]:
    """Frame name → Pinocchio frame id; a link (BODY) wins over a joint of the same name."""
    ids: dict[str, int] = {}
    for fid, frame in enumerate(model.frames):
        if fid == 0 and frame.name == "universe":
            continue
        if frame.name not in ids or frame.type == pin.FrameType.BODY:
            ids[frame.name] = fid
    return ids


def default_ee_frame(model: pin.Model) -> str:
    """The tip of the longest serial chain: the link found by :func:`_tip_link`, or a site on it.

    An MJCF model's sites are its only OP_FRAMEs (URDF makes none): a site moved by the same joint as that
    link is the end effector (MuJoCo Menagerie marks the flange with ``attachment_site``), the one whose name
    holds a word of SITE_WORDS first, else the first.
    """
    tip = _tip_link(model)
    joint = model.frames[frame_ids(model)[tip]].parentJoint
    sites = [f for f, frame in enumerate(model.frames)
             if frame.type == pin.FrameType.OP_FRAME and frame.parentJoint == joint]
    if not sites:
        return tip

    return model.frames[max(sites, key=lambda f: (_word_rank(model.frames[f].name, SITE_WORDS), -f))].name


def _word_rank(name: str, words: tuple[str, ...]) -> int:
    """How specific the first of ``words`` (most specific first) that ``name`` holds is: 0 for none."""
    name = name.lower()
    return next((len(words) - i for i, word in enumerate(words) if word in name), 0)


SITE_WORDS = ("attachment", "tcp", "tool", "pinch", "grip", "end_effector", "eef", "ee", "tip")
"""Site-name words that mark an end effector, most specific first."""


def _tip_link(model: pin.Model) -> str:
    """The link at the tip of the longest serial chain.

    Follow the deepest joint path from the root. If it ends in a gripper-like branch
    (several short sub-chains, e.g. the Panda's fingers), the tip is the link the branch
    hangs from. If its last joint is a moving jaw (its name or its link's holds gripper, jaw or
    finger: so101's ``gripper`` moving ``moving_jaw_so101_v1_link``, z1's ``jointGripper`` moving
    ``gripperMover``), the tip is the gripper's fixed frame on the link the jaw hangs from, when
    there is one: a frame named with tcp first, then a gripper frame, base or stator
    (``gripper_frame_link``, ``gripperStator``), then any gripper frame. If it ends in a hand (a branch
    whose sub-chains' joints all have finger words: tiago's ``hand_index_flex_1_joint`` …), the last
    joint is the one the fingers hang from. The tip is then the deepest link fixed to the last joint,
    a name with an end-effector word (tcp, tool, …) preferred.
    """
    parents = list(model.parents)
    depth = [0] * model.njoints
    children: dict[int, list[int]] = {j: [] for j in range(model.njoints)}
    for j in range(1, model.njoints):
        depth[j] = depth[parents[j]] + 1
        children[parents[j]].append(j)
    bodies = [f for f in range(len(model.frames)) if model.frames[f].type == pin.FrameType.BODY]
    if model.njoints == 1:
        return model.frames[bodies[-1]].name
    deepest = max(range(1, model.njoints), key=lambda j: (depth[j], j))

    def subtree_depth(j: int) -> int:
        return 1 + max((subtree_depth(c) for c in children[j]), default=0)

    def subtree(j: int) -> list[int]:
        return [j, *(k for c in children[j] for k in subtree(c))]

    j = parents[deepest]
    while j > 0 and len(children[j]) < 2:
        j = parents[j]
    if j > 0 and all(subtree_depth(c) <= GRIPPER_DEPTH for c in children[j]):
        joint_frame = model.getFrameId(model.names[children[j][0]], pin.FrameType.JOINT)
        return model.frames[model.frames[joint_frame].parentFrame].name
    hand = j > 0 and all(any(word in model.names[k].lower() for word in HAND_WORDS)
                         for c in children[j] for k in subtree(c))
    jaw = None if hand else _gripper_fixed_frame(model, deepest, bodies)
    if jaw is not None:
        return model.frames[jaw].name
    last = j if hand else deepest  # a hand's fingers branch off its palm: the tip is on the link they hang from
    attached = [f for f in bodies if model.frames[f].parentJoint == last]

    def fixed_depth(f: int) -> int:
        n = 0
        while model.frames[f].type != pin.FrameType.JOINT:
            f, n = model.frames[f].parentFrame, n + 1
        return n

    def preference(f: int) -> tuple[int, int, int]:
        return _word_rank(model.frames[f].name, EE_WORDS), fixed_depth(f), f

    return model.frames[max(attached, key=preference)].name


def _gripper_fixed_frame(model: pin.Model, jaw: int, bodies: list[int]) -> int | None:
    """The gripper's fixed frame if joint ``jaw`` (the last of the longest chain) moves a gripper jaw, else None."""
    moved = [model.frames[f].name for f in bodies if model.frames[f].parentJoint == jaw]
    if not any(word in name.lower() for name in (model.names[jaw], *moved) for word in JAW_WORDS):
        return None
    parent = model.parents[jaw]

    def rank(f: int) -> int:
        name = model.frames[f].name.lower()
        if "tcp" in name:
            return 3
        if "gripper" in name:
            return 2 if any(word in name for word in ("frame", "base", "stator")) else 1
        return 0

    candidates = [f for f in bodies if model.frames[f].parentJoint == parent and rank(f) > 0] if parent > 0 else []
    return max(candidates, key=lambda f: (rank(f), f)) if candidates else None


def added_frames_urdf(model: pin.Model, names: list[str], taken: set[str]) -> list[str]:
    """URDF lines for frames added to ``model``: per frame a link of its name and a fixed joint to the link it is on.

    Parameters
    ----------
    model : pinocchio.Model
        The model with the frames.
    names : list of str
        The added frames, in the order they were added.
    taken : set of str
        Joint names of the URDF already; each new joint is ``<frame>_joint`` (made unique).

    Returns
    -------
    list of str
        ``<link>`` and ``<joint>`` elements, one per line.
    """
    ids = frame_ids(model)
    lines: list[str] = []
    for name in names:
        frame = model.frames[ids[name]]
        link = next(f for f in model.frames  # the URDF link that Pinocchio's joint carries (a BODY frame)
                    if f.type == pin.FrameType.BODY and f.parentJoint == frame.parentJoint)
        H = (link.placement.inverse() * frame.placement).homogeneous  # the frame in the link's axes
        joint_name = f"{name}_joint"
        while joint_name in taken:
            joint_name += "_"
        taken.add(joint_name)
        lines += [*link_element(_attribute(name), []),
                  *joint(_attribute(joint_name), "fixed", _attribute(link.name), _attribute(name), origin(H))]
    return lines


def _attribute(text: str) -> str:
    """``text`` escaped for a double-quoted XML attribute."""
    return escape(text, {'"': "&quot;"})
