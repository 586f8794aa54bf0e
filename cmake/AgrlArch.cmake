# AGRL_ARCH: the instruction set the whole build targets.
#   auto (default)  the best x86-64 level the building CPU runs: x86-64-v4
#                   (AVX-512), x86-64-v3 (AVX2 + FMA), or the compiler's default
#   none            the compiler's default (SSE2 on x86-64): portable binaries
#   anything else   passed as -march=VALUE (native, znver4, x86-64-v3, ...)
#
# One flag set for every target: Eigen's types and kernels differ by SIMD
# width, so mixing widths across translation units breaks the one-definition
# rule (seen: "double free or corruption" with AVX2 in learn only).
# -ffp-contract=off keeps scalar arithmetic as written (no implicit FMA), so
# robustness and physics are rounded the same at every level; Eigen's
# kernels still use FMA explicitly. The networks (learn) gain the most
# (bench/README.md: bench/learn_bench --summary by level).
set(AGRL_ARCH "auto" CACHE STRING "Target instruction set: auto, none, or a -march value")

set(_agrl_march "")
if(AGRL_ARCH STREQUAL "auto")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CMAKE_CROSSCOMPILING)
    try_run(_agrl_level_run _agrl_level_compiled
            ${CMAKE_BINARY_DIR}/agrl_arch_probe ${CMAKE_CURRENT_LIST_DIR}/arch_probe.cc
            RUN_OUTPUT_VARIABLE _agrl_level)
    if(_agrl_level_compiled AND _agrl_level_run EQUAL 0)
      string(STRIP "${_agrl_level}" _agrl_level)
      if(NOT _agrl_level STREQUAL "baseline")
        set(_agrl_march ${_agrl_level})
      endif()
    endif()
  endif()
elseif(NOT AGRL_ARCH STREQUAL "none")
  set(_agrl_march ${AGRL_ARCH})
endif()

if(_agrl_march)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=${_agrl_march} AGRL_HAS_MARCH_${_agrl_march})
  if(NOT AGRL_HAS_MARCH_${_agrl_march})
    if(AGRL_ARCH STREQUAL "auto")
      message(STATUS "agrl: the compiler does not take -march=${_agrl_march}; using its default")
      set(_agrl_march "")
    else()
      message(FATAL_ERROR "AGRL_ARCH=${AGRL_ARCH}: the compiler does not accept -march=${AGRL_ARCH}")
    endif()
  endif()
endif()

add_compile_options(-ffp-contract=off)
if(_agrl_march)
  add_compile_options(-march=${_agrl_march})
  message(STATUS "agrl: instruction set -march=${_agrl_march} (AGRL_ARCH=${AGRL_ARCH})")
  # GCC 12 warns that the AVX-512 intrinsics' own _mm512_undefined_*()
  # values "may be used uninitialized" wherever Eigen's kernels inline them
  # (GCC bug 105593, fixed in GCC 13).
  # With the sanitizers' instrumentation the same false positive comes as
  # "is used uninitialized"; the plain build keeps -Wuninitialized on.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized)
    if(AGRL_SANITIZE)
      add_compile_options(-Wno-uninitialized)
    endif()
  endif()
else()
  message(STATUS "agrl: instruction set: the compiler's default (AGRL_ARCH=${AGRL_ARCH})")
endif()
set(AGRL_MARCH "${_agrl_march}")
# What a consumer of the installed libraries must compile with (base's
# INTERFACE options, cmake/AgrlInstall.cmake).
set(AGRL_ABI_FLAGS -ffp-contract=off)
if(_agrl_march)
  list(APPEND AGRL_ABI_FLAGS -march=${_agrl_march})
endif()
