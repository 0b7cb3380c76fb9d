<?xml version="1.0"?>
<robot name="xacro_arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="prefix" default=""/>
  <xacro:arg name="with_tool" default="true"/>
  <xacro:property name="prefix" value="$(arg prefix)"/>
  <xacro:property name="tool_length" value="${0.05 + 0.05}"/>
  <xacro:property name="base_yaw" value="${pi / 4}"/>

  <xacro:include filename="$(find arm_description)/urdf/arm.xacro"/>
  <xacro:include filename="materials.xacro"/>

  <link name="world"/>
  <link name="${prefix}base"/>
  <joint name="${prefix}base_joint" type="fixed">
    <parent link="world"/>
    <child link="${prefix}base"/>
    <origin xyz="0 0 0.05" rpy="0 0 ${base_yaw}"/>
  </joint>

  <xacro:arm prefix="${prefix}" parent="${prefix}base"/>

  <xacro:if value="$(arg with_tool)">
    <link name="${prefix}tool"/>
    <joint name="${prefix}tool_joint" type="fixed">
      <parent link="${prefix}link3"/>
      <child link="${prefix}tool"/>
      <origin xyz="${tool_length} 0 0"/>
    </joint>
  </xacro:if>
  <xacro:unless value="$(arg with_tool)">
    <link name="${prefix}flange"/>
    <joint name="${prefix}flange_joint" type="fixed">
      <parent link="${prefix}link3"/>
      <child link="${prefix}flange"/>
      <origin xyz="0.01 0 0"/>
    </joint>
  </xacro:unless>
</robot>
