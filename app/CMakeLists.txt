include(GNUInstallDirs)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 QUIET CONFIG)

add_subdirectory(task)
add_subdirectory(experiment)
add_subdirectory(live)

# The commands: options declared, the wings called. The formula
# commands are a library of their own, which the front links alone.
add_library(agrl_app_fsa fsa_commands.cc)
target_include_directories(agrl_app_fsa PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_app_fsa PUBLIC agrl::formulas agrl::fsa)
# --version: project(agrl VERSION ...)'s, the one the packages carry.
target_compile_definitions(agrl_app_fsa PUBLIC AGRL_VERSION="${PROJECT_VERSION}")
if(TARGET CLI11::CLI11)
  target_link_libraries(agrl_app_fsa PUBLIC CLI11::CLI11)
endif()
agrl_target_warnings(agrl_app_fsa)

add_library(agrl_app_lib
  media_commands.cc
  sim_commands.cc
  train_commands.cc
  experiment_commands.cc
  interactive_commands.cc
)
target_include_directories(agrl_app_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_app_lib PUBLIC agrl_app_fsa agrl::live agrl::experiment agrl::task agrl::fsa agrl::sim agrl::media agrl::learn PRIVATE yaml-cpp)
if(TARGET CLI11::CLI11)
  target_link_libraries(agrl_app_lib PUBLIC CLI11::CLI11)
endif()
agrl_target_warnings(agrl_app_lib)

# Two binaries (app/command_table.h): agrl-full runs every command; agrl,
# the front users type, runs the formula commands and --help itself, linked
# against fsa and yaml-cpp alone, and execs agrl-full for the others. The
# front finds agrl-full beside itself (the build tree) or at
# AGRL_FULL_FROM_BINDIR from its own directory (installed: libexec).
add_executable(agrl-full main.cc cpu_check.cc)
target_link_libraries(agrl-full PRIVATE agrl_app_lib)
agrl_target_warnings(agrl-full)

add_executable(agrl front.cc cpu_check.cc)
target_link_libraries(agrl PRIVATE agrl_app_fsa)
file(RELATIVE_PATH _full_from_bindir "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBEXECDIR}/agrl/agrl-full")
target_compile_definitions(agrl PRIVATE AGRL_FULL_FROM_BINDIR="${_full_from_bindir}")
add_dependencies(agrl agrl-full)  # a build of agrl is a build of both
agrl_target_warnings(agrl)

# The check runs before anything else, so it is compiled for any x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(cpu_check.cc PROPERTIES COMPILE_OPTIONS "-march=x86-64"
                              COMPILE_DEFINITIONS "$<$<BOOL:${AGRL_MARCH}>:AGRL_MARCH=\"${AGRL_MARCH}\">")
endif()
if(AGRL_SANITIZE)
  target_sources(agrl PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/lsan_suppressions.cc)
  target_sources(agrl-full PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/lsan_suppressions.cc)
endif()
