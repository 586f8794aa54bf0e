add_library(agrl_fsa
  automaton.cc
  export.cc
  formula.cc
  guard.cc
  parse.cc
  robustness.cc
)
add_library(agrl::fsa ALIAS agrl_fsa)
target_include_directories(agrl_fsa PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_fsa PUBLIC Eigen3::Eigen)
agrl_target_warnings(agrl_fsa)
