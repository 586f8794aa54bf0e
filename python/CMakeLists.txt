# The Python module: agrl._agrl (pybind11) inside the pure-Python package
# python/agrl/, laid out in build/python/agrl so that PYTHONPATH=build/python
# imports it from the build tree; `cmake --install` puts the same package in
# the prefix's dist-packages.
#
# Debian's python3 (/usr/bin/python3) is the one with python3-numpy; another
# python3 earlier on PATH (pyenv, a venv) is not used unless
# Python3_EXECUTABLE names it.
if(AGRL_SANITIZE)
  # Python itself is not built with the sanitizers, so it cannot load a module
  # that is; the sanitizer build tests the C++ that the module wraps.
  message(STATUS "agrl: the Python module is not built with AGRL_SANITIZE")
  set(AGRL_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(WARNING "agrl: the Python module is not built (it needs pybind11-dev, python3-dev and "
                  "python3-numpy: scripts/deps.sh installs them)")
  set(AGRL_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
set(AGRL_PYTHON_BUILT ON PARENT_SCOPE)
set(AGRL_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)

# NO_EXTRAS: no LTO and no strip, so that the module is built from the same
# objects and flags as the rest (AGRL_ARCH, -ffp-contract=off).
pybind11_add_module(agrl_python MODULE NO_EXTRAS module.cc)
# agrl._agrl.__version__, which the package checks against its own at import.
target_compile_definitions(agrl_python PRIVATE AGRL_VERSION="${PROJECT_VERSION}")
set_target_properties(agrl_python PROPERTIES OUTPUT_NAME _agrl
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/agrl)
target_link_libraries(agrl_python PRIVATE agrl::experiment agrl::task)
agrl_target_warnings(agrl_python)

# The package's Python files, and where each copy finds agrl's data
# directory relative to itself.
set(AGRL_PYTHON_FILES __init__.py _messages.py env.py spaces.py wrappers.py)
set(_copies)
foreach(f ${AGRL_PYTHON_FILES})
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/agrl/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/agrl/${f}
                             ${CMAKE_BINARY_DIR}/python/agrl/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/agrl/${f} VERBATIM)
  list(APPEND _copies ${CMAKE_BINARY_DIR}/python/agrl/${f})
endforeach()
add_custom_target(agrl_python_files ALL DEPENDS ${_copies})
add_dependencies(agrl_python agrl_python_files)
set(AGRL_DATA_RELATIVE ../../share/agrl)
configure_file(agrl/_paths.py.in ${CMAKE_BINARY_DIR}/python/agrl/_paths.py @ONLY)

# Installed: <prefix>/lib/python3/dist-packages for /usr (Debian's own
# layout, which the .deb uses), else <prefix>/lib/python3.X/dist-packages,
# which Debian's python3 reads for /usr/local.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_default lib/python3/dist-packages)
else()
  set(_default lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
include(GNUInstallDirs)
set(AGRL_PYTHON_INSTALL_DIR ${_default} CACHE STRING
    "Where cmake --install puts the agrl Python package (relative to the prefix)")
file(RELATIVE_PATH AGRL_DATA_RELATIVE /${AGRL_PYTHON_INSTALL_DIR}/agrl /${CMAKE_INSTALL_DATADIR}/agrl)
configure_file(agrl/_paths.py.in ${CMAKE_BINARY_DIR}/python/install/_paths.py @ONLY)
install(TARGETS agrl_python LIBRARY DESTINATION ${AGRL_PYTHON_INSTALL_DIR}/agrl COMPONENT python)
foreach(f ${AGRL_PYTHON_FILES})
  install(FILES agrl/${f} DESTINATION ${AGRL_PYTHON_INSTALL_DIR}/agrl COMPONENT python)
endforeach()
install(FILES ${CMAKE_BINARY_DIR}/python/install/_paths.py
        DESTINATION ${AGRL_PYTHON_INSTALL_DIR}/agrl COMPONENT python)
