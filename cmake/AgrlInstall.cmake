# cmake --install: bin/agrl (the front) and libexec/agrl/agrl-full (every
# command), share/agrl (presets, robots, scenes, tasks), the libraries
# with their public headers under include/agrl, and a CMake package
# (find_package(agrl): agrl::fsa, agrl::sim, agrl::render, agrl::media,
# agrl::learn, agrl::formulas, agrl::task, agrl::experiment, agrl::live,
# agrl::base). CPack makes .deb
# packages of it: agrl (the program and its data) and agrl-dev (libraries,
# headers, the CMake package).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(AGRL_LIBRARIES agrl_base agrl_fsa agrl_sim agrl_render agrl_media agrl_learn agrl_formulas agrl_task
                   agrl_experiment agrl_live)

install(TARGETS agrl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT agrl)
install(TARGETS agrl-full RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/agrl COMPONENT agrl)
# The codec plugin, where media looks for it: lib/agrl under the prefix
# (not the multiarch libdir: it is agrl's own, loaded by path).
install(TARGETS agrl_codecs LIBRARY DESTINATION lib/agrl COMPONENT agrl)
install(FILES ${PROJECT_SOURCE_DIR}/assets/presets.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/agrl
        COMPONENT agrl)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/robots ${PROJECT_SOURCE_DIR}/assets/scenes
                  ${PROJECT_SOURCE_DIR}/assets/tasks
        DESTINATION ${CMAKE_INSTALL_DATADIR}/agrl COMPONENT agrl)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT agrl)
# Debian's place for a package's license: /usr/share/doc/PACKAGE/copyright,
# one for each of the three packages.
configure_file(${PROJECT_SOURCE_DIR}/cmake/copyright.in ${CMAKE_BINARY_DIR}/copyright @ONLY)
set(_agrl_packages agrl:agrl agrl-dev:dev)
if(AGRL_PYTHON_BUILT)
  list(APPEND _agrl_packages python3-agrl:python)
endif()
foreach(pkg ${_agrl_packages})
  string(REPLACE ":" ";" pair ${pkg})
  list(GET pair 0 package)
  list(GET pair 1 component)
  install(FILES ${CMAKE_BINARY_DIR}/copyright
          DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/${package} COMPONENT ${component})
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs
        COMPONENT agrl FILES_MATCHING PATTERN "*.md" PATTERN "*.png")

install(TARGETS ${AGRL_LIBRARIES} EXPORT agrlTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
# The folders whose headers are installed (tests/CMakeLists.txt compiles
# each of them alone).
set(AGRL_INSTALLED_HEADER_DIRS base fsa sim render media learn app/task app/experiment app/live)
foreach(dir ${AGRL_INSTALLED_HEADER_DIRS})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/agrl/${dir}
          COMPONENT dev FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
endforeach()
# app/task's headers include app/task/*.h only; media's public header needs
# none of media/internal.

set(AGRL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/agrl)
install(EXPORT agrlTargets NAMESPACE agrl:: DESTINATION ${AGRL_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/agrlConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/agrlConfig.cmake INSTALL_DESTINATION ${AGRL_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/agrlConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/agrlConfig.cmake ${CMAKE_BINARY_DIR}/agrlConfigVersion.cmake
        DESTINATION ${AGRL_CMAKE_DIR} COMPONENT dev)

# --- .deb (cpack -G DEB in the build directory) ------------------------------
if(AGRL_MARCH)
  set(AGRL_ISA "${AGRL_MARCH}")
else()
  set(AGRL_ISA "x86-64 (the compiler's default, SSE2)")
endif()
set(CPACK_PACKAGE_NAME agrl)
set(CPACK_PACKAGE_VENDOR "agrl")
set(CPACK_PACKAGE_CONTACT "agrl developers <agrl@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL agrl dev)
if(AGRL_PYTHON_BUILT)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
set(CPACK_DEBIAN_AGRL_PACKAGE_NAME agrl)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME agrl-dev)
# Debian's Description: a synopsis line, then the long text (the component
# descriptions alone would repeat the package summary as their first line).
string(CONCAT CPACK_DEBIAN_AGRL_DESCRIPTION
    "Automata-guided reinforcement learning from demonstrations\n"
    "Temporal-logic tasks become finite automata that reward a reinforcement-learning\n"
    "agent; agrl trains it from demonstrations and renders every evaluation offscreen.\n"
    "Built for the instruction set ${AGRL_ISA}.")
string(CONCAT CPACK_DEBIAN_DEV_DESCRIPTION
    "agrl's libraries, headers and CMake package\n"
    "find_package(agrl) gives agrl::fsa, agrl::sim, agrl::render, agrl::media,\n"
    "agrl::learn, agrl::task, agrl::experiment and agrl::live: static libraries\n"
    "built for ${AGRL_ISA}, whose "
    "targets carry the matching -march and -ffp-contract=off to every consumer.")
set(CPACK_COMPONENT_DEV_DEPENDS agrl)
# python3-agrl: the module, beside agrl's data directory (package agrl).
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-agrl)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
string(CONCAT CPACK_DEBIAN_PYTHON_DESCRIPTION
    "agrl's task language, worlds and policies from Python
"
    "import agrl: parse, Automaton, robustness and run on NumPy traces; agrl.make gives
"
    "agrl's worlds with Gymnasium's API, VectorEnv steps them in C++ threads;
"
    "ProductWrapper, load_demos and Policy. Built for the instruction set ${AGRL_ISA}.")
set(CPACK_COMPONENT_PYTHON_DEPENDS agrl)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3 (>= 3.11), python3 (<< 3.12), python3-numpy")
# The program's shared libraries, from dpkg-shlibdeps; what it runs besides.
set(CPACK_DEBIAN_AGRL_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_AGRL_PACKAGE_DEPENDS "fonts-dejavu-core, gnuplot-nox")
set(CPACK_DEBIAN_AGRL_PACKAGE_SUGGESTS "slurm-client, ffmpeg")
# A consumer links the static libraries: the development packages they need.
string(CONCAT CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "cmake, pkg-config, libeigen3-dev, libbullet-dev, liburdfdom-dev, libassimp-dev, "
    "libhdf5-dev, libosmesa6-dev, libopencv-dev, libopencv-contrib-dev, libgraphviz-dev, "
    "libchafa-dev, libglib2.0-dev, libyaml-cpp-dev")
include(CPack)
