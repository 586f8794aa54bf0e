# agrl::experiment: runs and what is made of them. Training runs and their
# directories (agrl train, agrl eval), experiments of tasks x methods x
# seeds run locally or on Slurm, the evaluations, figures, table and report
# (agrl experiment, agrl plot).
agrl_library(experiment
  experiment.cc
  experiment_slurm.cc
  process.cc
  slurm.cc
  training.cc
)
target_link_libraries(agrl_experiment PUBLIC agrl::task agrl::learn PRIVATE yaml-cpp)
