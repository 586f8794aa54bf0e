find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio freetype)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
pkg_check_modules(CHAFA REQUIRED IMPORTED_TARGET chafa)

agrl_library(media
  automaton_panel.cc
  camera.cc
  recorder.cc
  terminal.cc
  video.cc
  world_scene.cc
)
target_link_libraries(agrl_media PUBLIC agrl::render agrl::fsa agrl::sim
                      PRIVATE ${OpenCV_LIBS} PkgConfig::GVC PkgConfig::CHAFA)
target_include_directories(agrl_media PRIVATE ${OpenCV_INCLUDE_DIRS})
