scene:
  robot: {type: point, max_speed: 0.5, bounds: {x: [0.3, 1.05], y: [-0.35, 0.6], z: [0, 0.6]}}
  table: {size: [1.2, 1.6], center: [0.75, 0.1]}
  regions:
    - {name: red, shape: disk, radius: 0.05, color: [0.8, 0.06, 0.05], sample: {x: [0.5, 0.85], y: [-0.15, 0.4]}}
    - {name: orb, shape: sphere, radius: 0.06, color: "#e8c020", sample: {x: [0.5, 0.9], y: [-0.2, 0.4], z: [0.2, 0.4]}}
    - {name: hazard, shape: box, size: [0.1, 0.3, 0.15], color: "#404040", at: [0.65, 0.0, 0.075], role: obstacle}
  min_separation: 0.14
horizon: 120
epsilon: 0.05
formula: "!hazard U (red & F orb)"
predicates:
  near: "dist_red < 0.1"
shaped: {regions: [red, orb], ordered: true}
