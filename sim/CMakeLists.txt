pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge)
find_package(assimp REQUIRED)

agrl_library(sim
  arm_world.cc
  demo_file.cc
  demonstrator.cc
  ik.cc
  jog.cc
  scene.cc
  model.cc
  point_world.cc
  relabel.cc
)
target_link_libraries(agrl_sim PUBLIC agrl::base Eigen3::Eigen PRIVATE PkgConfig::BULLET PkgConfig::URDFDOM assimp::assimp PkgConfig::HDF5)
