"""URDF texts and checks shared by several test files."""

import numpy as np

MOBILE_ARM = """<robot name="mobile_arm">
  <link name="world"/><link name="base"/><link name="upper"/><link name="slider"/><link name="tip"/>
  <joint name="base" type="planar"><parent link="world"/><child link="base"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/>
    <origin xyz="0.2 0 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="slide" type="prismatic"><parent link="upper"/><child link="slider"/>
    <origin xyz="0 0 0.5" rpy="0.3 0.2 0.1"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.4" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="slider"/><child link="tip"/><origin xyz="0.1 0 0"/></joint>
</robot>"""
"""A planar base, a continuous shoulder and a prismatic slide: every kind of user coordinate but floating."""


def nearest_turns(robot, Q, centre):
    """Whether every angle of ``Q`` is, of its values a whole turn apart within the limits, the nearest ``centre``."""
    Q = np.asarray(Q, dtype=float)
    C = np.broadcast_to(centre, Q.shape)
    for turn in (-2.0 * np.pi, 2.0 * np.pi):
        other = Q + turn
        inside = (other >= robot.lower) & (other <= robot.upper)
        if np.any(inside & (np.abs(other - C) < np.abs(Q - C) - 1e-12)):
            return False
    return True
