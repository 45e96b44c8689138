<?xml version="1.0"?>
<!-- The lecture's URDF exercise: a 3-DoF robot from primitives. A box base; a prismatic joint
     along y; a revolute joint about z carrying a cylinder; a sphere on a fixed joint (the lecture's
     j0 at xyz "0 0 1"); a revolute joint about x carrying a second cylinder. -->
<robot name="urdf_exercise">
  <material name="grey"><color rgba="0.55 0.55 0.6 1"/></material>
  <material name="red"><color rgba="0.85 0.2 0.15 1"/></material>
  <material name="green"><color rgba="0.2 0.7 0.3 1"/></material>
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="5.0"/>
      <inertia ixx="1.6708" ixy="0" ixz="0" iyy="0.070833" iyz="0" izz="1.7333"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.4 2.0 0.1"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.4 2.0 0.1"/></geometry></collision>
  </link>
  <link name="carriage">
    <inertial><origin xyz="0 0 0.025"/><mass value="1.0"/>
      <inertia ixx="0.0035417" ixy="0" ixz="0" iyy="0.0035417" iyz="0" izz="0.0066667"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.2 0.2 0.05"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.2 0.2 0.05"/></geometry></collision>
  </link>
  <link name="column">
    <inertial><origin xyz="0 0 0.5"/><mass value="2.0"/>
      <inertia ixx="0.16792" ixy="0" ixz="0" iyy="0.16792" iyz="0" izz="0.0025"/></inertial>
    <visual><origin xyz="0 0 0.5"/><geometry><cylinder radius="0.05" length="1.0"/></geometry>
      <material name="red"/></visual>
    <collision><origin xyz="0 0 0.5"/><geometry><cylinder radius="0.05" length="1.0"/></geometry></collision>
  </link>
  <link name="ball">
    <inertial><mass value="0.5"/><inertia ixx="0.00128" ixy="0" ixz="0" iyy="0.00128" iyz="0" izz="0.00128"/></inertial>
    <visual><geometry><sphere radius="0.08"/></geometry><material name="green"/></visual>
    <collision><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><origin xyz="0 0 0.3"/><mass value="1.0"/>
      <inertia ixx="0.0304" ixy="0" ixz="0" iyy="0.0304" iyz="0" izz="0.0008"/></inertial>
    <visual><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.04" length="0.6"/></geometry>
      <material name="red"/></visual>
    <collision><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.04" length="0.6"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="slide_y" type="prismatic">
    <parent link="base"/><child link="carriage"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="100" velocity="0.5"/>
  </joint>
  <joint name="turn_z" type="revolute">
    <parent link="carriage"/><child link="column"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="10" velocity="2"/>
  </joint>
  <joint name="j0" type="fixed">
    <parent link="column"/><child link="ball"/><origin xyz="0 0 1"/>
  </joint>
  <joint name="tilt_x" type="revolute">
    <parent link="ball"/><child link="arm"/>
    <axis xyz="1 0 0"/><limit lower="-3.14" upper="3.14" effort="10" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="arm"/><child link="tool"/><origin xyz="0 0 0.6"/>
  </joint>
</robot>
