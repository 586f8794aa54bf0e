cmake_minimum_required(VERSION 3.22)
project(agrl VERSION 0.1.0 LANGUAGES CXX)

# agrl: automata-guided reinforcement learning from demonstrations.
# One library per top-level folder (docs/architecture.md); `agrl` is the CLI.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AGRL_WERROR "Treat compiler warnings as errors" OFF)
option(AGRL_BUILD_TESTS "Build the tests" ON)
option(AGRL_BUILD_BENCH "Build the benchmarks" ON)
option(AGRL_PYTHON "Build the Python module (pybind11, NumPy)" ON)
option(AGRL_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(AGRL_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AgrlWarnings)
include(AgrlSanitize)
include(AgrlArch)
include(AgrlLibrary)

# __FILE__ (internal checks) and debug info name files relative to the
# source tree, so that the installed files hold no path of the build machine.
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=)

# Position-independent code everywhere, so that the Python module (a shared
# object) can link the same static libraries as the CLI. Without semantic
# interposition the compiler still inlines the libraries' own functions.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
# HDF5 for sim (demo files) and learn (checkpoints).
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5)

# Keep a copy of compile_commands.json at the top for clangd and clang-tidy.
if(NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  file(CREATE_LINK ${CMAKE_BINARY_DIR}/compile_commands.json
       ${CMAKE_SOURCE_DIR}/compile_commands.json SYMBOLIC COPY_ON_ERROR)
endif()

add_subdirectory(base)
add_subdirectory(fsa)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(media)
add_subdirectory(learn)
add_subdirectory(app)
if(AGRL_PYTHON)
  add_subdirectory(python)
endif()

# The data directory of the build tree: build/share/agrl is the source's
# assets/, found like an installed one (../share/agrl beside bin/agrl).
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/assets ${CMAKE_BINARY_DIR}/share/agrl SYMBOLIC)
include(AgrlInstall)

if(AGRL_BUILD_TESTS)
  enable_testing()
  include(AgrlTesting)
  add_subdirectory(tests)
endif()
# Benchmarks measure the Release build; a sanitizer build's figures would
# mean nothing, so it leaves them out (and CI's sanitizer step is faster).
if(AGRL_BUILD_BENCH AND NOT AGRL_SANITIZE)
  add_subdirectory(bench)
endif()
