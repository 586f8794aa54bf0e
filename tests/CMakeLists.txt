add_library(agrl_test_support STATIC support/brute_force.cc support/run.cc support/pty.cc)
target_include_directories(agrl_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(agrl_test_support PUBLIC agrl::fsa)
agrl_target_warnings(agrl_test_support)

agrl_add_test(fsa_test
  SOURCES
    fsa/formula_test.cc
    fsa/parse_test.cc
    fsa/robustness_test.cc
    fsa/automaton_test.cc
    fsa/guard_test.cc
  LIBS agrl_test_support)

# tests/<module>/ tests that module: it links that module's library (the
# CLI's own library only for tests/cli/), and includes what the module may
# (cmake/check_includes.cmake checks both).

# The command line end to end, and its own pieces (the reporter it installs).
agrl_add_test(cli_test
  SOURCES cli/cli_test.cc cli/reporter_test.cc
  LIBS agrl_test_support agrl_app_fsa)
add_dependencies(cli_test agrl)

agrl_add_test(docs_test
  SOURCES docs_test.cc
  LIBS agrl_test_support)

# The parser fuzz target: with AGRL_FUZZ (clang) a real libFuzzer binary; in
# every build a deterministic driver that feeds it a bounded number of
# mutated inputs, run by ctest.
add_executable(parse_fuzz_driver fsa/parse_fuzz.cc fsa/fuzz_driver.cc)
target_link_libraries(parse_fuzz_driver PRIVATE agrl::fsa)
agrl_target_warnings(parse_fuzz_driver)
add_test(NAME fsa.parse_fuzz_driver
         COMMAND parse_fuzz_driver --runs 20000 --seed 1 ${CMAKE_CURRENT_SOURCE_DIR}/fsa/fuzz_corpus)
if(AGRL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AGRL_FUZZ needs clang (CXX=clang++)")
  endif()
  add_executable(parse_fuzz fsa/parse_fuzz.cc)
  target_compile_options(parse_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(parse_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(parse_fuzz PRIVATE agrl::fsa)
  add_test(NAME fsa.parse_fuzz
           COMMAND parse_fuzz -runs=200000 -seed=1 -max_len=256 ${CMAKE_CURRENT_SOURCE_DIR}/fsa/fuzz_corpus)
endif()

agrl_add_test(sim_test
  SOURCES sim/model_test.cc sim/world_test.cc sim/demo_file_test.cc sim/loader_test.cc sim/ik_test.cc
  LIBS agrl_test_support agrl::sim PkgConfig::HDF5)

agrl_add_test(demos_test
  SOURCES task/demos_test.cc
  LIBS agrl_test_support agrl::task)
add_dependencies(demos_test agrl)

agrl_add_test(render_test
  SOURCES task/render_test.cc support/image_compare.cc
  LIBS agrl_test_support agrl::task)
add_dependencies(render_test agrl)

agrl_add_test(learn_test
  SOURCES learn/learn_test.cc learn/crm_test.cc learn/intervals_test.cc support/learn_fixtures.cc
  LIBS agrl_test_support agrl::learn)

# Its own binary: it replaces malloc to count allocations.
agrl_add_test(alloc_test
  SOURCES task/alloc_test.cc support/learn_fixtures.cc
  LIBS agrl_test_support agrl::task)

agrl_add_test(exploration_test
  SOURCES task/exploration_test.cc
  LIBS agrl_test_support agrl::task)

agrl_add_test(relabel_test
  SOURCES task/relabel_test.cc support/learn_fixtures.cc
  LIBS agrl_test_support agrl::task)

agrl_add_test(train_test
  SOURCES experiment/train_test.cc
  LIBS agrl_test_support agrl::experiment
  LABELS slow)
if(TARGET train_test)
  add_dependencies(train_test agrl)
endif()

# The paper's numbers, bit for bit (hashes per instruction set).
agrl_add_test(golden_test
  SOURCES experiment/golden_test.cc
  LIBS agrl_test_support agrl::experiment)
# The hashes hold for one instruction set in the Release build; a sanitizer
# build compiles differently (its floating-point results differ in the last
# bits) and has no golden values: the test says so and skips.
if(AGRL_SANITIZE)
  target_compile_definitions(golden_test PRIVATE AGRL_MARCH="${AGRL_MARCH}+sanitizers")
else()
  target_compile_definitions(golden_test PRIVATE AGRL_MARCH="${AGRL_MARCH}")
endif()
add_dependencies(golden_test agrl)

agrl_add_test(experiment_test
  SOURCES experiment/quoting_test.cc
  LIBS agrl_test_support agrl::experiment)

agrl_add_test(slurm_launcher_test
  SOURCES experiment/slurm_test.cc
  LIBS agrl_test_support agrl::experiment)
add_dependencies(slurm_launcher_test agrl)

# Installed, moved, with the trees hidden; the consumer project; the .deb.
add_test(NAME install.relocated_package
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(install.relocated_package PROPERTIES LABELS install TIMEOUT 900)

# Against a real one-node Slurm on localhost (slurm-wlm, munge; root).
add_test(NAME slurm.one_node_cluster
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_test.sh $<TARGET_FILE:agrl>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.one_node_cluster PROPERTIES LABELS slurm SKIP_RETURN_CODE 77
                     TIMEOUT 900)

agrl_add_test(signal_test
  SOURCES cli/signal_test.cc
  LIBS agrl_test_support
  LABELS slow)
if(TARGET signal_test)
  add_dependencies(signal_test agrl)
endif()

agrl_add_test(preset_test
  SOURCES task/preset_test.cc
  LIBS agrl_test_support agrl::task yaml-cpp)
add_dependencies(preset_test agrl)

agrl_add_test(task_env_test
  SOURCES task/task_env_test.cc
  LIBS agrl_test_support agrl::task)

agrl_add_test(scene_test
  SOURCES task/scene_test.cc
  LIBS agrl_test_support agrl::task yaml-cpp)

# The include rule of docs/architecture.md over the source tree, and proof that
# it fails on a tree that breaks it.
add_test(NAME architecture.include_rule
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)
add_test(NAME architecture.include_rule_catches_violations
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/data/include_rule_bad
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)
set_tests_properties(architecture.include_rule_catches_violations PROPERTIES
                     PASS_REGULAR_EXPRESSION "sim includes learn/env.h, but sim does not link learn.*media includes sim/internal/detail.h, another module's internal header.*app/task includes app/experiment/training.h, but app/task does not link app/experiment.*app/experiment includes app/live/watch.h, but app/experiment does not link app/live.*tests/task/bad_test.cc: app/task includes app/cli_main.h.*bench/bad_bench.cc: bench includes app/commands.h.*bad_test links the command line's library, but task/bad_test.cc is not a CLI test.*a benchmark links the command line's library.*fsa/bad.h: an installed header names a third-party type: #include <yaml-cpp/yaml.h>.*fsa/bad.h: an installed header names a third-party type: YAML::Node.*app/live/bad.cc: a library writes to the process's streams")

# Fault injection: a shim that fails writes (ENOSPC, EIO) to chosen files,
# preloaded into agrl by the test (not under the sanitizers, whose runtime
# must come first).
add_library(agrl_fail_writes MODULE support/fail_writes.cc)
target_link_libraries(agrl_fail_writes PRIVATE dl)
agrl_add_test(fault_test
  SOURCES cli/fault_test.cc
  LIBS agrl_test_support)
if(AGRL_SANITIZE)
  set(_agrl_sanitized 1)
else()
  set(_agrl_sanitized 0)
endif()
target_compile_definitions(fault_test PRIVATE AGRL_FAIL_WRITES="$<TARGET_FILE:agrl_fail_writes>"
                           AGRL_SANITIZED=${_agrl_sanitized})
add_dependencies(fault_test agrl agrl_fail_writes)

# The input fuzz target (task files with inline scenes, trace CSVs), run by
# the deterministic driver in every build.
add_executable(input_fuzz_driver cli/input_fuzz.cc fsa/fuzz_driver.cc)
target_link_libraries(input_fuzz_driver PRIVATE agrl::live)
agrl_target_warnings(input_fuzz_driver)
add_test(NAME app.input_fuzz_driver
         COMMAND input_fuzz_driver --runs 4000 --seed 1 ${CMAKE_CURRENT_SOURCE_DIR}/cli/input_fuzz_corpus)

# The plain ctest entries are fast too (the sanitizer step runs -L fast).
set_tests_properties(fsa.parse_fuzz_driver architecture.include_rule
                     architecture.include_rule_catches_violations app.input_fuzz_driver
                     PROPERTIES LABELS fast)

# A stand-in for a person at agrl teleop: writes key logs (examples/teleop/).
add_executable(teleop_person live/teleop_person.cc)
target_link_libraries(teleop_person PRIVATE agrl::live)
agrl_target_warnings(teleop_person)

agrl_add_test(terminal_test
  SOURCES media/terminal_test.cc
  LIBS agrl_test_support agrl::media)

agrl_add_test(teleop_test
  SOURCES live/teleop_test.cc
  LIBS agrl_test_support agrl::sim)
add_dependencies(teleop_test agrl)

agrl_add_test(teleop_hold_test
  SOURCES live/teleop_hold_test.cc
  LIBS agrl_test_support agrl::live)

# Security and faults: hostile names, planted links, unbounded inputs.
agrl_add_test(security_test
  SOURCES cli/security_test.cc
  LIBS agrl_test_support agrl_app_lib yaml-cpp)
add_dependencies(security_test agrl)

agrl_add_test(run_integrity_test
  SOURCES experiment/run_integrity_test.cc
  LIBS agrl_test_support agrl::experiment yaml-cpp
  LABELS slow)
if(TARGET run_integrity_test)
  add_dependencies(run_integrity_test agrl)
endif()

agrl_add_test(watch_test
  SOURCES live/watch_test.cc
  LIBS agrl_test_support)
add_dependencies(watch_test agrl)

# The Python module: unittest files run by Debian's python3 from the build
# tree, against the CLI beside it; and the examples that CI runs.
if(AGRL_PYTHON_BUILT)
  set(_py_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "AGRL_BIN=$<TARGET_FILE:agrl>"
              "AGRL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  foreach(t language env vector wrapper data hostile)
    add_test(NAME python.${t}
             COMMAND ${AGRL_PYTHON_EXECUTABLE} -m unittest -v test_${t}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(python.${t} PROPERTIES LABELS python ENVIRONMENT "${_py_env}"
                         TIMEOUT 600)
  endforeach()
  add_test(NAME python.example_random_rollout
           COMMAND ${AGRL_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/random_rollout.py
                   --task task2 --seed 3)
  add_test(NAME python.example_cem_point
           COMMAND ${AGRL_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/cem_point.py
                   --check)
  set_tests_properties(python.example_random_rollout python.example_cem_point PROPERTIES
                       LABELS python ENVIRONMENT "${_py_env}" TIMEOUT 300)
endif()

# The format check (scripts/format.sh --check, CI's first step) fails on a
# file that differs from .clang-format and passes the same file formatted.
add_test(NAME format.check_catches_a_misformatted_file
         COMMAND bash -c "d=$(mktemp -d) && trap 'rm -rf $d' EXIT && printf 'int  main( ){return 0;}\\n' > $d/bad.cc && printf 'int main() { return 0; }\\n' > $d/good.cc && ! bash scripts/format.sh --check $d/bad.cc 2> $d/err && grep -q \"differs from .clang-format: $d/bad.cc\" $d/err && bash scripts/format.sh --check $d/good.cc"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(format.check_catches_a_misformatted_file PROPERTIES LABELS fast)

# Each installed header compiles alone, twice over (its own includes
# suffice; its include guard holds): one translation unit per header, at
# -O0, built with the Release build (the sanitizer build leaves it out).
if(NOT AGRL_SANITIZE)
  set(_alone_sources)
  foreach(dir ${AGRL_INSTALLED_HEADER_DIRS})
    file(GLOB _headers RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.h)
    foreach(h ${_headers})
      string(MAKE_C_IDENTIFIER ${h} _id)
      set(_tu ${CMAKE_CURRENT_BINARY_DIR}/header_alone/${_id}.cc)
      file(CONFIGURE OUTPUT ${_tu} CONTENT "#include \"${h}\"\n#include \"${h}\"\n")
      list(APPEND _alone_sources ${_tu})
    endforeach()
  endforeach()
  add_library(header_alone OBJECT ${_alone_sources})
  # The libraries' include directories and their public dependencies' (Eigen,
  # yaml-cpp), nothing more: a header that needs another must include it.
  target_link_libraries(header_alone PRIVATE agrl_live agrl_experiment agrl_task agrl::formulas)
  target_compile_options(header_alone PRIVATE -O0)
  agrl_target_warnings(header_alone)
endif()
