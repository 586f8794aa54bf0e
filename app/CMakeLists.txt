find_package(yaml-cpp REQUIRED)
find_package(CLI11 QUIET CONFIG)

add_subdirectory(task)

# The commands: options declared, the task library called.
add_library(agrl_app_lib
  fsa_commands.cc
  media_commands.cc
  sim_commands.cc
  train_commands.cc
  experiment_commands.cc
  interactive_commands.cc
)
target_include_directories(agrl_app_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_app_lib PUBLIC agrl::task agrl::fsa agrl::sim agrl::media agrl::learn PRIVATE yaml-cpp)
if(TARGET CLI11::CLI11)
  target_link_libraries(agrl_app_lib PUBLIC CLI11::CLI11)
endif()
agrl_target_warnings(agrl_app_lib)

add_executable(agrl main.cc cpu_check.cc)
# The check runs before anything else, so it is compiled for any x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(cpu_check.cc PROPERTIES COMPILE_OPTIONS "-march=x86-64"
                              COMPILE_DEFINITIONS "$<$<BOOL:${AGRL_MARCH}>:AGRL_MARCH=\"${AGRL_MARCH}\">")
endif()
if(AGRL_SANITIZE)
  target_sources(agrl PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/lsan_suppressions.cc)
endif()
target_link_libraries(agrl PRIVATE agrl_app_lib)
agrl_target_warnings(agrl)
