# agrl::task: a task in a world. Task and scene files, worlds built from
# scenes, the sim -> learn adapter, the automaton-guided region chooser,
# demonstrations checked against the automaton, files written atomically,
# the option table and presets, training runs and their directories,
# experiments and figures. The agrl commands (app/) declare options and
# call it.
add_library(agrl_task
  demos.cc
  experiment.cc
  experiment_slurm.cc
  formulas.cc
  io.cc
  playback.cc
  process.cc
  progress.cc
  recording.cc
  training.cc
  run_config.cc
  setup.cc
  scene_file.cc
  slurm.cc
  task.cc
  task_env.cc
  teleop.cc
  terminal_view.cc
  watch.cc
  worlds.cc
)
add_library(agrl::task ALIAS agrl_task)
set_target_properties(agrl_task PROPERTIES EXPORT_NAME task)
target_include_directories(agrl_task PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:include/agrl>)
target_link_libraries(agrl_task PUBLIC agrl::fsa agrl::sim agrl::learn agrl::media yaml-cpp)
agrl_target_warnings(agrl_task)
