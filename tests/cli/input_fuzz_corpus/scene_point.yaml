# The point robot among five regions: three disks on the table, a sphere
# and a box in the air above it.
robot: {type: point, max_speed: 0.5}
table: {size: [1.2, 1.6], center: [0.75, 0.1]}
regions:
  - {name: red,    shape: disk,   radius: 0.05, color: [0.80, 0.06, 0.05], sample: {x: [0.45, 0.95], y: [-0.25, 0.50]}}
  - {name: green,  shape: disk,   radius: 0.05, color: [0.05, 0.55, 0.10], sample: {x: [0.45, 0.95], y: [-0.25, 0.50]}}
  - {name: blue,   shape: disk,   radius: 0.05, color: [0.04, 0.12, 0.80], sample: {x: [0.45, 0.95], y: [-0.25, 0.50]}}
  - {name: orb,    shape: sphere, radius: 0.06, color: "#e8c020", sample: {x: [0.45, 0.95], y: [-0.25, 0.50], z: [0.25, 0.45]}}
  - {name: crate,  shape: box, size: [0.10, 0.10, 0.10], color: "#9040c0", sample: {x: [0.45, 0.95], y: [-0.25, 0.50], z: [0.20, 0.40]}}
min_separation: 0.14
