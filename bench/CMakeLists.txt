find_package(benchmark REQUIRED)

add_executable(fsa_bench fsa_bench.cc ${PROJECT_SOURCE_DIR}/tests/support/brute_force.cc)
target_include_directories(fsa_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fsa_bench PRIVATE agrl::fsa benchmark::benchmark)
agrl_target_warnings(fsa_bench)

add_executable(sim_bench sim_bench.cc)
target_include_directories(sim_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_bench PRIVATE agrl_app_lib benchmark::benchmark)
agrl_target_warnings(sim_bench)

add_executable(media_bench media_bench.cc)
target_include_directories(media_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(media_bench PRIVATE agrl_app_lib benchmark::benchmark)
agrl_target_warnings(media_bench)

add_executable(learn_bench learn_bench.cc)
target_include_directories(learn_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(learn_bench PRIVATE AGRL_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(learn_bench PRIVATE agrl::learn benchmark::benchmark)
agrl_target_warnings(learn_bench)
