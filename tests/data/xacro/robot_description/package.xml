<?xml version="1.0"?>
<package format="3">
  <name>robot_description</name>
  <version>0.1.0</version>
  <description>A robot built from arm_description (test data).</description>
  <maintainer email="nobody@example.com">kinematics tests</maintainer>
  <license>BSD-3-Clause</license>
</package>
