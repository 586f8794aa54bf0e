# agrl_add_test(NAME SOURCES... [LIBS ...]): one GoogleTest binary whose
# tests are discovered one by one into ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

function(agrl_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${ARG_UNPARSED_ARGUMENTS}
                 ${PROJECT_SOURCE_DIR}/tests/support/test_env.cc
                 ${PROJECT_SOURCE_DIR}/tests/support/lsan_suppressions.cc)
  target_compile_definitions(${name} PRIVATE AGRL_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             AGRL_TEST_BINARY="$<TARGET_FILE:agrl>")
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  agrl_target_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
