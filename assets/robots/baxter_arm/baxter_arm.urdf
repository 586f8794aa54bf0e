<?xml version="1.0"?>
<!-- A 7-DOF arm with the kinematics of Baxter's left arm (joint origins, axes and
     limits of S0 S1 E0 E1 W0 W1 W2 as published in baxter_description), mounted
     at table height (the table top is z = 0). Geometry is the project's own:
     cylinders and the meshes of scripts/make_arm_meshes.py. Written by hand
     from those numbers; inertias are approximations. -->
<robot name="baxter_arm">
  <material name="dark"><color rgba="0.22 0.23 0.25 1"/></material>
  <material name="light"><color rgba="0.78 0.79 0.80 1"/></material>
  <material name="black"><color rgba="0.05 0.05 0.06 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 -0.2" rpy="0 0 0"/><geometry><box size="0.3 0.3 0.4"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 -0.2" rpy="0 0 0"/><geometry><box size="0.3 0.3 0.4"/></geometry></collision>
  </link>
  <joint name="mount" type="fixed"><parent link="base"/><child link="arm_mount"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/></joint>
  <link name="arm_mount"><inertial><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
  <joint name="s0" type="revolute"><parent link="arm_mount"/><child link="upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" velocity="1.5" effort="50"/></joint>
  <link name="upper_shoulder">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="5.7"/><inertia ixx="0.047" ixy="0" ixz="0" iyy="0.038" iyz="0" izz="0.036"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/shoulder.obj"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 0.135" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.27"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.135" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.27"/></geometry></collision>
  </link>
  <joint name="s1" type="revolute"><parent link="upper_shoulder"/><child link="lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" velocity="1.5" effort="50"/></joint>
  <link name="lower_shoulder">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3.23"/><inertia ixx="0.027" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial>
    <visual><origin xyz="0.05 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="light"/></visual>
    <collision><origin xyz="0.05 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>
  <joint name="e0" type="revolute"><parent link="lower_shoulder"/><child link="upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" velocity="1.5" effort="50"/></joint>
  <link name="upper_elbow">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="4.31"/><inertia ixx="0.028" ixy="0" ixz="0" iyy="0.029" iyz="0" izz="0.012"/></inertial>
    <visual><origin xyz="0 0 0.131" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.262"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.131" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.262"/></geometry></collision>
  </link>
  <joint name="e1" type="revolute"><parent link="upper_elbow"/><child link="lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" velocity="1.5" effort="50"/></joint>
  <link name="lower_elbow">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="2.07"/><inertia ixx="0.011" ixy="0" ixz="0" iyy="0.009" iyz="0" izz="0.005"/></inertial>
    <visual><origin xyz="0.05 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry><material name="light"/></visual>
    <collision><origin xyz="0.05 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry></collision>
  </link>
  <joint name="w0" type="revolute"><parent link="lower_elbow"/><child link="upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="4" effort="15"/></joint>
  <link name="upper_forearm">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="2.25"/><inertia ixx="0.017" ixy="0" ixz="0" iyy="0.017" iyz="0" izz="0.004"/></inertial>
    <visual><origin xyz="0 0 0.135" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.27"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.135" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.27"/></geometry></collision>
  </link>
  <joint name="w1" type="revolute"><parent link="upper_forearm"/><child link="lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" velocity="4" effort="15"/></joint>
  <link name="lower_forearm">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.61"/><inertia ixx="0.007" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.003"/></inertial>
    <visual><origin xyz="0.055 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.045" length="0.12"/></geometry><material name="light"/></visual>
    <collision><origin xyz="0.055 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.045" length="0.12"/></geometry></collision>
  </link>
  <joint name="w2" type="revolute"><parent link="lower_forearm"/><child link="wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="4" effort="15"/></joint>
  <link name="wrist">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.35"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0004"/></inertial>
    <visual><origin xyz="0 0 0.055" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.11"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.055" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.11"/></geometry></collision>
  </link>
  <joint name="hand_mount" type="fixed"><parent link="wrist"/><child link="hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/></joint>
  <link name="hand">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="0.4"/><inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0003"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/gripper.obj"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><box size="0.06 0.11 0.12"/></geometry></collision>
  </link>
  <joint name="tip" type="fixed"><parent link="hand"/><child link="gripper_tip"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/></joint>
  <link name="gripper_tip"/>
</robot>
