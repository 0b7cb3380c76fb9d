<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="limits" value="${xacro.load_yaml('$(find arm_description)/config/limits.yaml')}"/>

  <!-- one link and the revolute joint that carries it; every other link is pitched by a quarter turn -->
  <xacro:macro name="link_joint" params="prefix index parent length:=0.3 axis:='0 0 1'">
    <link name="${prefix}link${index}">
      <visual>
        <geometry><mesh filename="package://arm_description/meshes/link.stl" scale="${length} 0.05 0.05"/></geometry>
        <material name="grey"/>
      </visual>
    </link>
    <joint name="${prefix}joint${index}" type="revolute">
      <parent link="${parent}"/>
      <child link="${prefix}link${index}"/>
      <origin xyz="0 0 ${length}" rpy="0 ${pi / 2 * (index % 2)} 0"/>
      <axis xyz="${axis}"/>
      <limit lower="${limits['joint' + str(index)]['lower']}" upper="${limits['joint%d' % index]['upper']}"
             effort="10" velocity="${limits['velocity']}"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="arm" params="prefix parent">
    <xacro:link_joint prefix="${prefix}" index="1" parent="${parent}" length="0.1"/>
    <xacro:link_joint prefix="${prefix}" index="2" parent="${prefix}link1" axis="0 1 0"/>
    <xacro:link_joint prefix="${prefix}" index="3" parent="${prefix}link2" length="${0.5 / 2}" axis="0 1 0"/>
  </xacro:macro>
</robot>
