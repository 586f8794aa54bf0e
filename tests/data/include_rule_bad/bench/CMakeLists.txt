# Planted: a benchmark links the command line's library.
target_link_libraries(bad_bench PRIVATE agrl_app_lib benchmark::benchmark)
