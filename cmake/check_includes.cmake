# The include rule of docs/architecture.md, checked by reading every source file:
#   cmake -DROOT=<source dir> -P cmake/check_includes.cmake
# A module may include only the modules it links (the table below), no
# module includes another module's internal/ headers, no installed header
# names a third-party type, and no library writes to stdout or stderr
# itself (base/report.h does). Tests and benchmarks obey the table too: a
# test in tests/<module>/ includes what its module may, and links that
# module's library (the command line's own only in tests/cli/); a benchmark
# never includes or links the command line's. Fails listing every
# violation.
cmake_policy(SET CMP0007 NEW)  # lists keep empty elements (and do not warn)
set(below_app "base;fsa;sim;learn;render;media")
set(allowed_base "base")
set(allowed_fsa "base;fsa")
set(allowed_sim "base;sim")
set(allowed_learn "base;fsa;learn")
set(allowed_render "base;render")
set(allowed_media "base;render;fsa;sim;media")
# The wings of app/: a task in a world, then runs and experiments, then the
# live terminal tools; the command line (app/*.cc) above them all.
set(allowed_app/task "${below_app};app/task")
set(allowed_app/experiment "${below_app};app/task;app/experiment")
set(allowed_app/live "${below_app};app/task;app/experiment;app/live")
set(allowed_app "${below_app};app/task;app/experiment;app/live;app")
set(allowed_python "${below_app};app/task;app/experiment;python")
set(allowed_bench "${below_app};app/task;app/experiment;app/live;bench")
set(allowed_support "${below_app};support")
set(modules base fsa sim learn render media app/task app/experiment app/live app python)

# The module an include names ("app/task/x.h": app/task, "app/x.h": app).
function(module_of inc out)
  string(REGEX MATCH "^app/(task|experiment|live)/" wing "${inc}")
  if(wing)
    string(REGEX REPLACE "/$" "" m "${wing}")
  else()
    string(REGEX MATCH "^([a-z_]+)/" head "${inc}")
    string(REGEX REPLACE "/$" "" m "${head}")
  endif()
  set(${out} "${m}" PARENT_SCOPE)
endfunction()

set(violations "")
# Whose internal/ headers a module may use besides its own: the wings above
# the task wing read and write YAML with app/task/internal/yaml.h (yaml-cpp's
# types stay out of every installed header, and the reader is one).
set(internal_of_app/experiment "app/task")
set(internal_of_app/live "app/task")

# Checks each #include "..." of the files in `sources` against
# allowed_<as>; `own` is the module whose internal/ headers they may use.
function(check_files as own)
  set(found "")
  foreach(src ${ARGN})
    file(STRINGS "${src}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" inc "${line}")
      module_of("${inc}" target)
      list(FIND modules "${target}" is_module)
      if(target STREQUAL "" OR is_module LESS 0)
        continue()
      endif()
      file(RELATIVE_PATH rel "${ROOT}" "${src}")
      list(FIND allowed_${as} "${target}" ok)
      list(FIND internal_of_${own} "${target}" shared)
      if(inc MATCHES "/internal/" AND NOT inc STREQUAL "app/task/internal/yaml.h")
        set(shared -1)
      endif()
      if(ok LESS 0)
        list(APPEND found "${rel}: ${as} includes ${inc}, but ${as} does not link ${target}")
      elseif(NOT target STREQUAL own AND inc MATCHES "/internal/" AND shared LESS 0)
        list(APPEND found "${rel}: ${as} includes ${inc}, another module's internal header")
      endif()
    endforeach()
  endforeach()
  set(violations "${violations};${found}" PARENT_SCOPE)
endfunction()

foreach(module ${modules})
  if(module STREQUAL "app")  # the command line: app/*.h and app/*.cc, not the wings
    file(GLOB sources "${ROOT}/app/*.h" "${ROOT}/app/*.cc")
  else()
    file(GLOB_RECURSE sources "${ROOT}/${module}/*.h" "${ROOT}/${module}/*.cc")
  endif()
  check_files("${module}" "${module}" ${sources})
endforeach()

# Tests: tests/<folder>/ tests one module (the wings by their short names,
# cli the command line) and may use its internal/ headers.
set(test_modules fsa sim learn render media task experiment live cli)
set(test_module_of_task app/task)
set(test_module_of_experiment app/experiment)
set(test_module_of_live app/live)
set(test_module_of_cli app)
foreach(folder ${test_modules})
  set(m "${folder}")
  if(DEFINED test_module_of_${folder})
    set(m "${test_module_of_${folder}}")
  endif()
  file(GLOB_RECURSE sources "${ROOT}/tests/${folder}/*.h" "${ROOT}/tests/${folder}/*.cc")
  check_files("${m}" "${m}" ${sources})
endforeach()
file(GLOB sources "${ROOT}/tests/support/*.h" "${ROOT}/tests/support/*.cc")
check_files(support support ${sources})
file(GLOB sources "${ROOT}/bench/*.h" "${ROOT}/bench/*.cc")
check_files(bench bench ${sources})

# What tests and benchmarks link: the command line's libraries (agrl_app_*)
# only in a test whose sources are all in tests/cli/; no benchmark links them.
if(EXISTS "${ROOT}/tests/CMakeLists.txt")
  file(READ "${ROOT}/tests/CMakeLists.txt" cmake_text)
  string(REGEX MATCHALL "agrl_add_test\\([^)]*\\)" blocks "${cmake_text}")
  foreach(block ${blocks})
    if(NOT block MATCHES "agrl_app_")
      continue()
    endif()
    string(REGEX MATCH "agrl_add_test\\(([A-Za-z0-9_]+)" _ "${block}")
    set(name "${CMAKE_MATCH_1}")
    string(REGEX MATCH "SOURCES([^A-Z]*)" _ "${block}")
    string(REGEX MATCHALL "[^ \t\n]+\\.cc" srcs "${CMAKE_MATCH_1}")
    foreach(s ${srcs})
      if(NOT s MATCHES "^cli/" AND NOT s MATCHES "^support/")
        list(APPEND violations
             "tests/CMakeLists.txt: ${name} links the command line's library, but ${s} is not a CLI test")
      endif()
    endforeach()
  endforeach()
endif()
if(EXISTS "${ROOT}/bench/CMakeLists.txt")
  file(STRINGS "${ROOT}/bench/CMakeLists.txt" hits REGEX "target_link_libraries.*agrl_app_")
  foreach(hit ${hits})
    string(STRIP "${hit}" hit)
    list(APPEND violations "bench/CMakeLists.txt: a benchmark links the command line's library: ${hit}")
  endforeach()
endif()

# No third-party type in an installed header (the folders of
# AGRL_INSTALLED_HEADER_DIRS, internal/ left out): Eigen and the standard
# library are the public interface; every other library stays behind a
# pimpl or in internal/.
set(third_party_in_headers
    "#[ \t]*include[ \t]*<(yaml-cpp|opencv2|bullet|btBullet|GL/|H5|hdf5|graphviz|chafa|assimp|urdf|CLI/|pybind11)"
    "(YAML|cv|H5)::" "namespace[ \t]+(YAML|cv|H5)[ \t]*{")
foreach(dir base fsa sim render media learn app/task app/experiment app/live)
  file(GLOB headers "${ROOT}/${dir}/*.h")
  foreach(h ${headers})
    file(RELATIVE_PATH rel "${ROOT}" "${h}")
    foreach(pattern ${third_party_in_headers})
      file(STRINGS "${h}" hits REGEX "${pattern}")
      foreach(hit ${hits})  # (a ';' in the line splits it: the pieces after it are skipped)
        string(STRIP "${hit}" hit)
        if(hit STREQUAL "" OR NOT hit MATCHES "${pattern}")
          continue()
        endif()
        list(APPEND violations "${rel}: an installed header names a third-party type: ${hit}")
      endforeach()
    endforeach()
  endforeach()
endforeach()

# The libraries say what they have to say through base/report.h; only the
# command line (app/*.cc, app/cli_main.h) and the Python module's reporter
# write to the process's streams.
foreach(dir fsa sim learn render media app/task app/experiment app/live)
  file(GLOB_RECURSE sources "${ROOT}/${dir}/*.cc" "${ROOT}/${dir}/*.h")
  foreach(src ${sources})
    file(STRINGS "${src}" hits REGEX "std::(cout|cerr|clog)|f?printf\\(std(out|err)|fputs\\([^;]*std(out|err)\\)")
    foreach(hit ${hits})
      string(STRIP "${hit}" hit)
      if(hit MATCHES "^//")
        continue()
      endif()
      file(RELATIVE_PATH rel "${ROOT}" "${src}")
      list(APPEND violations "${rel}: a library writes to the process's streams (use base/report.h): ${hit}")
    endforeach()
  endforeach()
endforeach()

list(REMOVE_ITEM violations "")
if(violations)
  foreach(v ${violations})
    message(STATUS "include rule: ${v}")
  endforeach()
  list(LENGTH violations n)
  message(FATAL_ERROR "include rule (docs/architecture.md) broken ${n} times")
endif()
message(STATUS "include rule: every include follows docs/architecture.md")
