find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio freetype)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
pkg_check_modules(CHAFA REQUIRED IMPORTED_TARGET chafa)

agrl_library(media
  automaton_panel.cc
  camera.cc
  codecs.cc
  recorder.cc
  terminal.cc
  video.cc
  world_scene.cc
)
# The codecs (videoio, imgcodecs, and through them FFmpeg, GStreamer and
# some 150 more libraries) are a plugin that media loads when it first
# writes or reads a video or an image (media/internal/codecs.h): a command
# that does neither starts without them. It lies in lib/agrl of the build
# tree and of the installed prefix.
target_link_libraries(agrl_media PUBLIC agrl::render agrl::fsa agrl::sim
                      PRIVATE opencv_core opencv_imgproc opencv_freetype PkgConfig::GVC
                              PkgConfig::CHAFA ${CMAKE_DL_LIBS})
target_include_directories(agrl_media PRIVATE ${OpenCV_INCLUDE_DIRS})

add_library(agrl_codecs MODULE codecs_plugin.cc)
target_include_directories(agrl_codecs PRIVATE ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(agrl_codecs PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
set_target_properties(agrl_codecs PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/agrl)
agrl_target_warnings(agrl_codecs)
add_dependencies(agrl_media agrl_codecs)  # whatever links media can load it
