find_package(benchmark REQUIRED)

add_executable(fsa_bench fsa_bench.cc ${PROJECT_SOURCE_DIR}/tests/support/brute_force.cc)
target_include_directories(fsa_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fsa_bench PRIVATE agrl::fsa benchmark::benchmark)
agrl_target_warnings(fsa_bench)

add_executable(sim_bench sim_bench.cc)
target_include_directories(sim_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_bench PRIVATE agrl::task benchmark::benchmark)
agrl_target_warnings(sim_bench)

add_executable(media_bench media_bench.cc)
target_include_directories(media_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(media_bench PRIVATE agrl::task benchmark::benchmark)
agrl_target_warnings(media_bench)

add_executable(learn_bench learn_bench.cc)
target_include_directories(learn_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(learn_bench PRIVATE AGRL_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(learn_bench PRIVATE agrl::learn benchmark::benchmark)
agrl_target_warnings(learn_bench)

# MuJoCo's renderer beside ours, when libmujoco-dev is there (deps.sh bench).
find_library(MUJOCO_LIBRARY mujoco)
find_path(MUJOCO_INCLUDE mujoco/mujoco.h)
if(MUJOCO_LIBRARY AND MUJOCO_INCLUDE)
  pkg_check_modules(OSMESA_BENCH REQUIRED IMPORTED_TARGET osmesa)
  add_executable(mujoco_bench mujoco_bench.cc)
  target_include_directories(mujoco_bench PRIVATE ${MUJOCO_INCLUDE})
  target_compile_definitions(mujoco_bench PRIVATE AGRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(mujoco_bench PRIVATE ${MUJOCO_LIBRARY} PkgConfig::OSMESA_BENCH benchmark::benchmark)
  agrl_target_warnings(mujoco_bench)
endif()

# Key press to frame in agrl teleop, through a pseudo-terminal.
add_executable(teleop_latency teleop_latency.cc)
target_include_directories(teleop_latency PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(teleop_latency PRIVATE AGRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           AGRL_BINARY="$<TARGET_FILE:agrl>")
target_link_libraries(teleop_latency PRIVATE agrl_test_support)
add_dependencies(teleop_latency agrl)
agrl_target_warnings(teleop_latency)

# A command's start: the front (agrl) beside agrl-full, process by process.
add_executable(startup_bench startup_bench.cc)
target_compile_definitions(startup_bench PRIVATE AGRL_BINARY_DIR="$<TARGET_FILE_DIR:agrl>")
target_link_libraries(startup_bench PRIVATE benchmark::benchmark)
add_dependencies(startup_bench agrl)
agrl_target_warnings(startup_bench)
