# agrl_add_test(NAME SOURCES... [LIBS ...]): one GoogleTest binary whose
# tests are discovered one by one into ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

function(agrl_add_test name)
  # LABELS: ctest labels (default "fast"; "slow" for the end-to-end learning
  # runs, which the sanitizer step leaves out).
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS fast)
  endif()
  # The sanitizer build runs the fast tests only: it does not build the rest.
  if(AGRL_SANITIZE AND NOT ARG_LABELS MATCHES "fast")
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES} ${ARG_UNPARSED_ARGUMENTS}
                 ${PROJECT_SOURCE_DIR}/tests/support/test_env.cc
                 ${PROJECT_SOURCE_DIR}/tests/support/lsan_suppressions.cc)
  target_compile_definitions(${name} PRIVATE AGRL_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             AGRL_TEST_BINARY="$<TARGET_FILE:agrl>")
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  agrl_target_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${ARG_LABELS}")
endfunction()
