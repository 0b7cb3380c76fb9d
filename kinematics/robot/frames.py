"""A model's named frames, and the frame a robot's methods use when none is named: its end effector."""

from __future__ import annotations

import pinocchio as pin

EE_WORDS = ("tcp", "tool", "end_effector", "eef", "ee", "flange", "hand", "gripper")
"""Link-name words that mark an end effector, most specific first."""

GRIPPER_DEPTH = 2
"""A branch whose sub-chains have at most this many joints is a gripper, not a new limb."""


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
    """The tip of the longest serial chain.

    Follow the deepest joint path from the root. If it ends in a gripper-like branch
    (several short sub-chains, e.g. the Panda's fingers), the tip is the link the branch
    hangs from; otherwise it is the deepest link fixed to the last joint.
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

    j = parents[deepest]
    while j > 0 and len(children[j]) < 2:
        j = parents[j]
    if j > 0 and all(subtree_depth(c) <= GRIPPER_DEPTH for c in children[j]):
        joint_frame = model.getFrameId(model.names[children[j][0]], pin.FrameType.JOINT)
        return model.frames[model.frames[joint_frame].parentFrame].name
    attached = [f for f in bodies if model.frames[f].parentJoint == deepest]

    def fixed_depth(f: int) -> int:
        n = 0
        while model.frames[f].type != pin.FrameType.JOINT:
            f, n = model.frames[f].parentFrame, n + 1
        return n

    def preference(f: int) -> tuple[int, int, int]:
        name = model.frames[f].name.lower()
        rank = next((len(EE_WORDS) - i for i, word in enumerate(EE_WORDS) if word in name), 0)
        return rank, fixed_depth(f), f

    return model.frames[max(attached, key=preference)].name
