find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5_LEARN REQUIRED IMPORTED_TARGET hdf5)

add_library(agrl_learn
  checkpoint.cc
  ddpg.cc
  mdp.cc
  mlp.cc
  replay.cc
  trainer.cc
)
add_library(agrl::learn ALIAS agrl_learn)
target_include_directories(agrl_learn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_learn PUBLIC agrl::fsa Eigen3::Eigen PRIVATE PkgConfig::HDF5_LEARN)
agrl_target_warnings(agrl_learn)
