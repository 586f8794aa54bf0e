find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio freetype)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)

add_library(agrl_media
  automaton_panel.cc
  recorder.cc
  video.cc
  world_scene.cc
)
add_library(agrl::media ALIAS agrl_media)
target_include_directories(agrl_media PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_media PUBLIC agrl::render agrl::fsa agrl::sim
                      PRIVATE ${OpenCV_LIBS} PkgConfig::GVC)
target_include_directories(agrl_media PRIVATE ${OpenCV_INCLUDE_DIRS})
agrl_target_warnings(agrl_media)
