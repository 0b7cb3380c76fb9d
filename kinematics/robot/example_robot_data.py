"""The robots of example-robot-data, found in the installed ``example-robot-data`` wheel.

The 6.x wheel installs URDFs and meshes under ``<site-packages>/cmeel.prefix/share/example-robot-data``
and ships no Python loader; this module maps the usual robot names to their URDF files.
Mesh paths in those files read ``package://example-robot-data/robots/...``, so the
``share`` folder is the package directory that resolves them.
"""

from __future__ import annotations

import sys
from functools import lru_cache
from pathlib import Path

from ..errors import KinematicsError

ROBOTS = {
    "a1": "a1_description/urdf/a1.urdf",
    "allegro_left_hand": "allegro_hand_description/urdf/allegro_left_hand.urdf",
    "allegro_right_hand": "allegro_hand_description/urdf/allegro_right_hand.urdf",
    "anymal": "anymal_b_simple_description/robots/anymal.urdf",
    "anymal_c": "anymal_c_simple_description/urdf/anymal.urdf",
    "anymal_kinova": "anymal_b_simple_description/robots/anymal-kinova.urdf",
    "asr_twodof": "asr_twodof_description/urdf/TwoDofs.urdf",
    "b1": "b1_description/urdf/b1.urdf",
    "b1_z1": "b1_description/urdf/b1-z1.urdf",
    "baxter": "baxter_description/urdf/baxter.urdf",
    "bolt": "bolt_description/robots/bolt.urdf",
    "centauro": "centauro_description/urdf/centauro.urdf",
    "double_pendulum": "double_pendulum_description/urdf/double_pendulum.urdf",
    "double_pendulum_continuous": "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
    "double_pendulum_simple": "double_pendulum_description/urdf/double_pendulum_simple.urdf",
    "finger_edu": "finger_edu_description/robots/finger_edu.urdf",
    "g1": "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "go1": "go1_description/urdf/go1.urdf",
    "go2": "go2_description/urdf/go2.urdf",
    "hector": "hector_description/robots/quadrotor_base.urdf",
    "human": "human_description/robots/human.urdf",
    "hyq": "hyq_description/robots/hyq_no_sensors.urdf",
    "icub": "icub_description/robots/icub.urdf",
    "icub_reduced": "icub_description/robots/icub_reduced.urdf",
    "iris": "iris_description/robots/iris_simple.urdf",
    "kinova": "kinova_description/robots/kinova.urdf",
    "laikago": "laikago_description/urdf/laikago.urdf",
    "panda": "panda_description/urdf/panda.urdf",
    "pr2": "pr2_description/urdf/pr2.urdf",
    "quadruped": "quadruped_description/urdf/quadruped.urdf",
    "romeo": "romeo_description/urdf/romeo.urdf",
    "simple_humanoid": "simple_humanoid_description/urdf/simple_humanoid.urdf",
    "so100": "so_arm_description/urdf/so100.urdf",
    "so101": "so_arm_description/urdf/so101.urdf",
    "solo8": "solo_description/robots/solo.urdf",
    "solo12": "solo_description/robots/solo12.urdf",
    "talos": "talos_data/robots/talos_reduced.urdf",
    "talos_arm": "talos_data/robots/talos_left_arm.urdf",
    "talos_full": "talos_data/robots/talos_full_v2.urdf",
    "tiago": "tiago_description/robots/tiago.urdf",
    "tiago_dual": "tiago_description/robots/tiago_dual.urdf",
    "tiago_no_hand": "tiago_description/robots/tiago_no_hand.urdf",
    "tiago_pro": "tiago_pro_description/robots/tiago_pro.urdf",
    "ur3": "ur_description/urdf/ur3_robot.urdf",
    "ur3_gripper": "ur_description/urdf/ur3_gripper.urdf",
    "ur3_limited": "ur_description/urdf/ur3_joint_limited_robot.urdf",
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "ur5_gripper": "ur_description/urdf/ur5_gripper.urdf",
    "ur5_limited": "ur_description/urdf/ur5_joint_limited_robot.urdf",
    "ur10": "ur_description/urdf/ur10_robot.urdf",
    "ur10_limited": "ur_description/urdf/ur10_joint_limited_robot.urdf",
    "xarm7": "xarm_description/urdf/xarm7.urdf",
    "z1": "z1_description/urdf/z1.urdf",
}
"""example-robot-data names → URDF paths relative to its ``robots`` folder."""
SRDFS = {
    "hyq": "hyq_description/srdf/hyq.srdf",
    "icub_reduced": "icub_description/srdf/icub.srdf",
    "solo12": "solo_description/srdf/solo.srdf",
    "talos": "talos_data/srdf/talos.srdf",
    "talos_arm": "talos_data/srdf/talos.srdf",
    "talos_full": "talos_data/srdf/talos.srdf",
    "ur5": "ur_description/srdf/ur5.srdf",
}
"""The SRDFs whose name differs from their URDF's (as example-robot-data's own loaders pair them); every other
robot's is ``NAME.srdf`` in the ``srdf`` folder beside its URDF's, when there is one."""


@lru_cache(maxsize=1)
def share_dir() -> Path:
    """The ``share`` folder holding ``example-robot-data/robots`` (the package directory for meshes)."""
    for entry in sys.path:
        candidate = Path(entry or ".") / "cmeel.prefix" / "share"
        if (candidate / "example-robot-data" / "robots").is_dir():
            return candidate
    raise KinematicsError(
        "example-robot-data is not installed: `pip install example-robot-data` (6.x) provides its URDFs"
    )


def srdf_path(name: str) -> Path | None:
    """Path of the SRDF that goes with example-robot-data robot ``name`` when its name differs from the URDF's."""
    return share_dir() / "example-robot-data" / "robots" / SRDFS[name] if name in SRDFS else None


def urdf_path(name: str) -> Path:
    """Path of the URDF of example-robot-data robot ``name``; unknown names list the valid ones."""
    if name not in ROBOTS:
        raise KinematicsError(
            f"robot name must be one of the example-robot-data robots {', '.join(sorted(ROBOTS))}; got {name!r:.80}"
        )
    return share_dir() / "example-robot-data" / "robots" / ROBOTS[name]
