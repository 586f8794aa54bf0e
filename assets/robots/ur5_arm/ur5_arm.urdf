<?xml version="1.0"?>
<!-- A 6-DOF arm with the kinematics of Universal Robots' UR5 (joint origins,
     axes and masses as published in ur_description: d1 0.089159, a2 0.425,
     a3 0.39225, d4 0.10915, d5 0.09465, d6 0.0823), with a 10 cm tool of the
     project's own. Geometry: cylinders written for agrl, not UR's meshes.
     Joint limits: +-pi (the real arm allows +-2 pi), the shoulder lift
     [-pi, 0] (the arm stays above its base). Written by hand. -->
<robot name="ur5_arm">
  <material name="blue"><color rgba="0.20 0.38 0.62 1"/></material>
  <material name="grey"><color rgba="0.70 0.72 0.74 1"/></material>
  <material name="black"><color rgba="0.06 0.06 0.07 1"/></material>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.02"/><mass value="4.0"/><inertia ixx="0.0044" ixy="0" ixz="0" iyy="0.0044" iyz="0" izz="0.0072"/></inertial>
    <visual><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.075" length="0.08"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="3.14159265359" velocity="3.15" effort="150"/></joint>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0"/><mass value="3.7"/><inertia ixx="0.0103" ixy="0" ixz="0" iyy="0.0103" iyz="0" izz="0.0067"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="blue"/></visual>
    <visual><origin xyz="0 0.07 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.06" length="0.13"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.5707963268 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="0" velocity="3.15" effort="150"/></joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="0 0 0.28"/><mass value="8.393"/><inertia ixx="0.2269" ixy="0" ixz="0" iyy="0.2269" iyz="0" izz="0.0151"/></inertial>
    <visual><origin xyz="0 0 0.2125"/><geometry><cylinder radius="0.054" length="0.425"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.2125"/><geometry><cylinder radius="0.054" length="0.38"/></geometry></collision>
  </link>
  <joint name="elbow_joint" type="revolute"><parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="3.14159265359" velocity="3.15" effort="150"/></joint>
  <link name="forearm_link">
    <inertial><origin xyz="0 0 0.25"/><mass value="2.275"/><inertia ixx="0.0312" ixy="0" ixz="0" iyy="0.0312" iyz="0" izz="0.0041"/></inertial>
    <visual><origin xyz="0 0 0.196"/><geometry><cylinder radius="0.045" length="0.39"/></geometry><material name="blue"/></visual>
    <visual><origin xyz="0 0.06 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.054" length="0.12"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.045" length="0.3"/></geometry></collision>
  </link>
  <joint name="wrist_1_joint" type="revolute"><parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.5707963268 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="3.14159265359" velocity="3.2" effort="28"/></joint>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 0 0"/><mass value="1.219"/><inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0026" iyz="0" izz="0.0022"/></inertial>
    <visual><origin xyz="0 0.05 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.04" length="0.11"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="3.14159265359" velocity="3.2" effort="28"/></joint>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0 0"/><mass value="1.219"/><inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0026" iyz="0" izz="0.0022"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.04" length="0.1"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="wrist_3_joint" type="revolute"><parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="3.14159265359" velocity="3.2" effort="28"/></joint>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 0.07 0"/><mass value="0.3"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0004"/></inertial>
    <visual><origin xyz="0 0.04 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.038" length="0.08"/></geometry><material name="grey"/></visual>
    <visual><origin xyz="0 0.1323 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.015" length="0.10"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0.1323 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.015" length="0.10"/></geometry></collision>
  </link>
  <joint name="tool_joint" type="fixed"><parent link="wrist_3_link"/><child link="tool_tip"/>
    <origin xyz="0 0.1823 0" rpy="0 0 0"/></joint>
  <link name="tool_tip"/>
</robot>
