# Two disks on either side of a hazard box (15 cm tall) that the gripper
# must not touch: an avoidance task passes over it.
robot:
  urdf: ../robots/baxter_arm/baxter_arm.urdf
  tip: gripper_tip
  joints: [s0, s1, e0, e1, w0, w1, w2]
  home: [0.252, -1.372, -0.055, 1.522, 0.011, 1.421, 0.0]
  start_spread: 0.45
table: {size: [1.2, 1.6], center: [0.75, 0.1]}
regions:
  - {name: red,    shape: disk, radius: 0.05, color: [0.80, 0.06, 0.05], sample: {x: [0.55, 0.80], y: [-0.15, -0.05]}}
  - {name: green,  shape: disk, radius: 0.05, color: [0.05, 0.55, 0.10], sample: {x: [0.55, 0.80], y: [0.25, 0.35]}}
  - {name: hazard, shape: box, size: [0.40, 0.08, 0.15], color: "#404040", at: [0.675, 0.10, 0.075], role: obstacle}
min_separation: 0.14
