"""The Pinocchio model of MJCF text: checked and prepared (:mod:`kinematics.urdf.mjcf`), built by
``pin.buildModelFromMJCF`` and given the joint limits MuJoCo reads from the file.

Bodies become BODY frames and sites OP_FRAMEs; mesh files are never opened (kinematics needs none).
"""

from __future__ import annotations

import math
import os
import tempfile

import numpy as np
import pinocchio as pin

from ..errors import URDFError
from ..urdf.mjcf import parse_mjcf
from .model import captured_stderr

NO_LIMIT = float(np.finfo(np.float64).max)
"""Pinocchio's value for "no limit" (read back as ±inf by :mod:`kinematics.robot.coordinates`)."""


def build_mjcf_model(text: str) -> pin.Model:
    """Pinocchio model of MJCF ``text``; URDFError for anything that does not give a valid model."""
    mjcf = parse_mjcf(text)
    with tempfile.TemporaryDirectory(prefix="kinematics-mjcf-") as folder:
        path = os.path.join(folder, "model.xml")
        with open(path, "w", encoding="utf-8") as file:
            file.write(mjcf.text)
        with captured_stderr() as captured:
            try:
                model = pin.buildModelFromMJCF(path)
            except Exception as error:  # Pinocchio's parser errors arrive as several Python types
                detail = " ".join(captured.read().split()) or str(error)
                raise URDFError(f"Pinocchio could not build a model from the MJCF: {detail[:1000]}") from None
    model.name = mjcf.name
    lower, upper = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    for j in range(1, model.njoints):
        name = model.names[j]
        if name not in mjcf.limits or model.joints[j].nq != 1:
            continue
        lo, hi = mjcf.limits[name]
        i = model.joints[j].idx_q
        lower[i] = lo if math.isfinite(lo) else -NO_LIMIT
        upper[i] = hi if math.isfinite(hi) else NO_LIMIT
    model.lowerPositionLimit, model.upperPositionLimit = lower, upper
    return model
