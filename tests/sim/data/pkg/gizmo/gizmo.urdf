<?xml version="1.0"?>
<!-- A test robot for the loader: package:// meshes, a root link whose
     inertial origin is off its frame, an OBJ whose colour is in its MTL,
     Z-up and Y-up COLLADA, two fingers, the second mimicking the first, and
     links with products of inertia (one in a rotated inertial frame). -->
<robot name="gizmo">
  <link name="root">
    <inertial><origin xyz="0.05 0.02 0.03" rpy="0 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0.002" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://gizmo/meshes/block.obj"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute"><parent link="root"/><child link="arm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" velocity="1" effort="10"/></joint>
  <link name="arm">
    <inertial><origin xyz="0.1 0 0" rpy="0.3 0 0.2"/><mass value="1"/><inertia ixx="0.001" ixy="0.0008" ixz="0.0002" iyy="0.01" iyz="0.0005" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://gizmo/meshes/tri_Z_UP.dae"/></geometry></visual>
    <visual><geometry><mesh filename="package://gizmo/meshes/tri_Y_UP.dae"/></geometry></visual>
    <collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.04 0.04"/></geometry></collision>
  </link>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="hand"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="10"/></joint>
  <link name="hand"><inertial><mass value="0.2"/><inertia ixx="0.0001" ixy="0.00002" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/></inertial></link>
  <joint name="finger_a" type="prismatic"><parent link="hand"/><child link="finger_a"/>
    <origin xyz="0.05 0.01 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="5"/></joint>
  <link name="finger_a"><inertial><mass value="0.05"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="finger_b" type="prismatic"><parent link="hand"/><child link="finger_b"/>
    <origin xyz="0.05 -0.01 0"/><axis xyz="0 1 0"/><limit lower="-0.04" upper="0" velocity="0.1" effort="5"/>
    <mimic joint="finger_a" multiplier="-1" offset="0"/></joint>
  <link name="finger_b"><inertial><mass value="0.05"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="tip_joint" type="fixed"><parent link="hand"/><child link="tip"/><origin xyz="0.08 0 0"/></joint>
  <link name="tip"/>
</robot>
