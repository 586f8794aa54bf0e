# The paper's table with a fourth, yellow disk: four disks at random, 14 cm
# or more apart, for a four-region sequence.
robot:
  urdf: ../robots/baxter_arm/baxter_arm.urdf
  tip: gripper_tip
  joints: [s0, s1, e0, e1, w0, w1, w2]
  home: [0.252, -1.372, -0.055, 1.522, 0.011, 1.421, 0.0]
  start_spread: 0.45
table: {size: [1.2, 1.6], center: [0.75, 0.1]}
regions:
  - {name: red,    shape: disk, radius: 0.05, color: [0.80, 0.06, 0.05], sample: {x: [0.50, 0.85], y: [-0.15, 0.40]}}
  - {name: green,  shape: disk, radius: 0.05, color: [0.05, 0.55, 0.10], sample: {x: [0.50, 0.85], y: [-0.15, 0.40]}}
  - {name: blue,   shape: disk, radius: 0.05, color: [0.04, 0.12, 0.80], sample: {x: [0.50, 0.85], y: [-0.15, 0.40]}}
  - {name: yellow, shape: disk, radius: 0.05, color: "#e8c020",          sample: {x: [0.50, 0.85], y: [-0.15, 0.40]}}
min_separation: 0.14
