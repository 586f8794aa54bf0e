# agrl_add_test(NAME SOURCES... [LIBS ...]): one GoogleTest binary whose
# tests are discovered one by one into ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

function(agrl_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  agrl_target_warnings(${name})
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "AGRL_SOURCE_DIR=${PROJECT_SOURCE_DIR};AGRL_BINARY=$<TARGET_FILE:agrl>;GALLIUM_DRIVER=llvmpipe"
    DISCOVERY_TIMEOUT 60)
endfunction()
