# OSMesa only: with glvnd's libGL also linked, gl* calls bind to the wrong
# library and frames come out black with no error.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

agrl_library(render renderer.cc)
target_link_libraries(agrl_render PUBLIC agrl::base Eigen3::Eigen PRIVATE PkgConfig::OSMESA)
