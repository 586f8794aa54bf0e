<?xml version="1.0"?>
<!-- Test fixture: a mesh of two materials, once under a URDF material with
     a colour (white) and once under none. -->
<robot name="colors">
  <material name="white"><color rgba="1 1 1 1"/></material>
  <link name="base">
    <visual><geometry><mesh filename="meshes/two_tone.obj"/></geometry><material name="white"/></visual>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="arm">
    <inertial><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual><geometry><mesh filename="meshes/two_tone.obj"/></geometry></visual>
  </link>
</robot>
