# agrl::task: a task in a world. Task and scene files, worlds built from
# scenes, the sim -> learn adapter, the automaton-guided region chooser,
# demonstrations checked against the automaton, files written atomically,
# the option table and presets, training runs and their directories,
# experiments and figures. The agrl commands (app/) declare options and
# call it.
# agrl::formulas, its light part: formulas (agrl fsa, agrl robustness),
# predicate, trace and YAML files, files written atomically. It links fsa
# and yaml-cpp alone, and so does the front binary that runs those commands
# (app/front.cc).
agrl_library(formulas
  formulas.cc
  io.cc
)
target_link_libraries(agrl_formulas PUBLIC agrl::fsa yaml-cpp)

add_library(agrl_task
  demos.cc
  experiment.cc
  experiment_slurm.cc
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
target_link_libraries(agrl_task PUBLIC agrl::formulas agrl::fsa agrl::sim agrl::learn agrl::media yaml-cpp)
agrl_target_warnings(agrl_task)
