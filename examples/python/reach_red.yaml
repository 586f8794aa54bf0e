# The examples' task: the point robot of the paper's scene reaches the red disk.
scene: ../../assets/scenes/paper.yaml
env: point
horizon: 100
epsilon: 0.05
formula: F red
shaped: {regions: [red], ordered: true}
predicates:
  red: "dist_red < 0.05"
