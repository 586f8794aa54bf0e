find_package(PkgConfig REQUIRED)
# OSMesa only: with glvnd's libGL also linked, gl* calls bind to the wrong
# library and frames come out black with no error.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(agrl_render renderer.cc)
add_library(agrl::render ALIAS agrl_render)
target_include_directories(agrl_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_render PUBLIC Eigen3::Eigen PRIVATE PkgConfig::OSMESA)
agrl_target_warnings(agrl_render)
