# A 5-joint desktop arm (assets/robots/desk5_arm, about 0.45 m long) on a
# small table, among three small disks. No home and no start spread are
# given: agrl solves the home by inverse kinematics and derives the spread
# from the regions' area (docs/scenes.md, "How the defaults are found").
robot:
  urdf: ../robots/desk5_arm/desk5_arm.urdf
  tip: tool_tip
table: {size: [0.6, 0.6], center: [0.2, 0.0]}
regions:
  - {name: red,   shape: disk, radius: 0.03, color: [0.80, 0.06, 0.05], sample: {x: [0.14, 0.30], y: [-0.16, 0.16]}}
  - {name: green, shape: disk, radius: 0.03, color: [0.05, 0.55, 0.10], sample: {x: [0.14, 0.30], y: [-0.16, 0.16]}}
  - {name: blue,  shape: disk, radius: 0.03, color: [0.04, 0.12, 0.80], sample: {x: [0.14, 0.30], y: [-0.16, 0.16]}}
min_separation: 0.08
