# Task 1 of the paper: visit red, then green, then blue.

env: arm
horizon: 100
epsilon: 0.05    # region radius (m): the predicates below and the shaped-reward baseline
formula: F (red & F (green & F blue))
shaped: {regions: [red, green, blue], ordered: true}    # r_phi1 of the paper
predicates:
  red: "dist_red < 0.05"
  green: "dist_green < 0.05"
  blue: "dist_blue < 0.05"
