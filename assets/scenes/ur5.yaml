# A 6-DOF arm of a different structure (UR5 kinematics, assets/robots/ur5_arm)
# on the paper's table, its base at the near edge, among the paper's three
# disks.
robot:
  urdf: ../robots/ur5_arm/ur5_arm.urdf
  tip: tool_tip
  base: {xyz: [0.2, 0.1, 0.0], rpy: [0, 0, 0]}
  home: [-0.233, -1.519, 1.994, -2.033, -1.567, -0.131]   # the tool down, 15 cm over the table's middle
  start_spread: 0.3
  max_joint_velocity: 1.0
table: {size: [1.2, 1.6], center: [0.75, 0.1]}
regions:
  - {name: red,   shape: disk, radius: 0.05, color: [0.80, 0.06, 0.05], sample: {x: [0.50, 0.85], y: [-0.15, 0.40]}}
  - {name: green, shape: disk, radius: 0.05, color: [0.05, 0.55, 0.10], sample: {x: [0.50, 0.85], y: [-0.15, 0.40]}}
  - {name: blue,  shape: disk, radius: 0.05, color: [0.04, 0.12, 0.80], sample: {x: [0.50, 0.85], y: [-0.15, 0.40]}}
min_separation: 0.14
