# agrl::live: the live terminal tools. Teleoperation (agrl teleop), the
# dashboard of runs and experiments (agrl watch), and the terminal views of
# demonstrations (agrl replay --view) and evaluations (agrl eval --view).
agrl_library(live
  eval_view.cc
  replay_view.cc
  teleop.cc
  terminal_view.cc
  watch.cc
)
target_link_libraries(agrl_live PUBLIC agrl::experiment agrl::task agrl::media PRIVATE yaml-cpp)
