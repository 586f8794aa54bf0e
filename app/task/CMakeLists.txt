# agrl::task: a task in a world. Task and scene files, worlds built from
# scenes and the sim -> learn adapter, the automaton-guided region chooser,
# demonstrations (generated, checked against the automaton, imported), the
# option table and presets, recordings of worlds and demonstrations
# (agrl render, replay, filmstrip).
# agrl::formulas, its light part: formulas (agrl fsa, agrl robustness),
# predicate, trace and YAML files, files written atomically. It links fsa
# and yaml-cpp alone, and so does the front binary that runs those commands
# (app/front.cc).
agrl_library(formulas
  formulas.cc
  io.cc
)
target_link_libraries(agrl_formulas PUBLIC agrl::fsa yaml-cpp)

agrl_library(task
  chooser.cc
  data_dir.cc
  demos.cc
  playback.cc
  progress.cc
  recording.cc
  run_config.cc
  scene_file.cc
  setup.cc
  task.cc
  task_env.cc
  worlds.cc
)
target_link_libraries(agrl_task PUBLIC agrl::formulas agrl::fsa agrl::sim agrl::learn agrl::media yaml-cpp)
