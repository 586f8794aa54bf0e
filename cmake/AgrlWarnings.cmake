# agrl_target_warnings(TARGET): the project's warning set on one target.
function(agrl_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
                         -Woverloaded-virtual)
  # GCC 12's -Wrestrict fires inside libstdc++ on `"literal" + std::string`
  # at -O2 (GCC bug 105329, a false positive); it is off for GCC 12 only.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(AGRL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
