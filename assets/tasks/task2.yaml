# Task 2 of the paper: visit red, green and blue, in any order.
scene: ../scenes/paper.yaml
env: arm
horizon: 100
epsilon: 0.05    # region radius (m): the predicates below and the shaped-reward baseline
formula: F red & F green & F blue
shaped: {regions: [red, green, blue], ordered: false}   # r_phi2 of the paper
predicates:
  red: "dist_red < 0.05"
  green: "dist_green < 0.05"
  blue: "dist_blue < 0.05"
