agrl_library(learn
  checkpoint.cc
  ddpg.cc
  intervals.cc
  mdp.cc
  mlp.cc
  replay.cc
  trainer.cc
)
target_link_libraries(agrl_learn PUBLIC agrl::base agrl::fsa Eigen3::Eigen PRIVATE PkgConfig::HDF5)
