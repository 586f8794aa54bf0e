find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge)
find_package(assimp REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5)

add_library(agrl_sim
  arm_world.cc
  demo_file.cc
  demonstrator.cc
  disks.cc
  model.cc
  point_world.cc
)
add_library(agrl::sim ALIAS agrl_sim)
target_include_directories(agrl_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_sim PUBLIC Eigen3::Eigen PRIVATE PkgConfig::BULLET PkgConfig::URDFDOM assimp::assimp PkgConfig::HDF5)
agrl_target_warnings(agrl_sim)
