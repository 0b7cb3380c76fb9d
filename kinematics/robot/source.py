"""What a Robot is made from, kept so that it can be made again (pickling, ``multiprocessing``, dask):
its description text (:class:`Source`) and the edits applied since (:class:`AddedFrame`, :class:`Reduction`).

A Robot's Pinocchio model is always ``apply_edits(source.model(), edits)``: the text goes through the
same hardened parser on every rebuild, and a pickle holds text and numbers only, never Pinocchio objects.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..errors import KinematicsError
from .frames import frame_ids
from .mjcf import build_mjcf_model
from .model import build_model

KINDS = ("urdf", "mjcf")


@dataclass(frozen=True)
class Source:
    """A robot description: ``kind`` "urdf" (URDF text) or "mjcf" (MJCF text, its includes expanded);
    ``path`` the file it came from (relative meshes resolve beside it) or None; ``package_dirs`` the
    folders searched for ``package://`` meshes."""

    kind: str
    text: str
    path: Path | None = None
    package_dirs: tuple[Path, ...] = ()

    def model(self) -> pin.Model:
        """A new Pinocchio model of the description (the text checked again by the hardened parser)."""
        if self.kind == "urdf":
            return build_model(self.text)
        return build_mjcf_model(self.text)


@dataclass(frozen=True)
class AddedFrame:
    """A fixed frame ``name`` at pose ``H`` (4×4) in the axes of frame ``parent``."""

    name: str
    parent: str
    H: NDArray[np.float64]


@dataclass(frozen=True)
class Reduction:
    """Joints held at values: ``locked`` pairs (Pinocchio joint name, its Pinocchio configuration entries)."""

    locked: tuple[tuple[str, tuple[float, ...]], ...]


Edit = AddedFrame | Reduction


def apply_edits(model: pin.Model, edits: tuple[Edit, ...]) -> pin.Model:
    """``model`` with ``edits`` applied in order (a new model when there are any; ``model`` is not written)."""
    for edit in edits:
        if isinstance(edit, AddedFrame):
            model = _add_frame(model, edit)
        else:
            model = _reduce(model, edit)
    return model


def _add_frame(model: pin.Model, edit: AddedFrame) -> pin.Model:
    ids = frame_ids(model)
    if edit.name in ids or edit.name == "universe":
        raise KinematicsError(f"name {edit.name!r:.80} is already a frame of the robot; choose another")
    fid = ids.get(edit.parent)
    if fid is None:
        raise KinematicsError(f"parent must be one of the robot's frames {', '.join(ids)}; got {edit.parent!r:.80}")
    model = pin.Model(model)
    parent = model.frames[fid]
    placement = parent.placement * pin.SE3(edit.H)
    model.addFrame(pin.Frame(edit.name, parent.parentJoint, fid, placement, pin.FrameType.OP_FRAME), False)
    return model


def _reduce(model: pin.Model, edit: Reduction) -> pin.Model:
    q = pin.neutral(model)
    joints = []
    for name, values in edit.locked:
        j = model.getJointId(name)
        q[model.joints[j].idx_q:model.joints[j].idx_q + len(values)] = values
        joints.append(j)
    return pin.buildReducedModel(model, sorted(joints), q)
