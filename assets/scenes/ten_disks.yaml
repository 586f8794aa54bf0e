# Ten disks on the paper's table, 12 cm or more apart: a scene for
# measuring how the worlds scale with regions (bench/sim_bench).
robot:
  urdf: ../robots/baxter_arm/baxter_arm.urdf
  tip: gripper_tip
  joints: [s0, s1, e0, e1, w0, w1, w2]
  home: [0.252, -1.372, -0.055, 1.522, 0.011, 1.421, 0.0]
  start_spread: 0.45
table: {size: [1.2, 1.6], center: [0.75, 0.1]}
regions:
  - {name: r0, shape: disk, radius: 0.04, color: "#d62728", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r1, shape: disk, radius: 0.04, color: "#2ca02c", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r2, shape: disk, radius: 0.04, color: "#1f77b4", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r3, shape: disk, radius: 0.04, color: "#e8c020", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r4, shape: disk, radius: 0.04, color: "#9467bd", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r5, shape: disk, radius: 0.04, color: "#8c564b", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r6, shape: disk, radius: 0.04, color: "#e377c2", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r7, shape: disk, radius: 0.04, color: "#7f7f7f", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r8, shape: disk, radius: 0.04, color: "#bcbd22", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
  - {name: r9, shape: disk, radius: 0.04, color: "#17becf", sample: {x: [0.45, 0.95], y: [-0.30, 0.50]}}
min_separation: 0.12
