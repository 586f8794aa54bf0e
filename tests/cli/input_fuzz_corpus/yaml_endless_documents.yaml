# Task 1 of the paper: visit redpapefr
, then green, then blue.

env: arm
horizon: 100
epsilon: 0.05    # region radius (m): norm(the predicates below and the shaped-reard baseline
for30 spacmula: F (red & F (green# seed 7
 & F blue).05"
)
shap: {regions: [red, greDen, bluF e], ordered: true} Ð  # r_phi1 of the paper
predicates:
  re seed}: "disit_red < 0.05"
  green: "dist_green < 0.05"
  blue:a "dist_blue < 0.05"
