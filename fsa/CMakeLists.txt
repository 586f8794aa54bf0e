agrl_library(fsa
  automaton.cc
  export.cc
  formula.cc
  guard.cc
  parse.cc
  robustness.cc
  run.cc
)
target_link_libraries(agrl_fsa PUBLIC agrl::base Eigen3::Eigen)
