# agrl_library(NAME sources...): the library of one top-level folder,
# agrl_NAME with the alias agrl::NAME (also the installed package's name
# for it), includes from the repository root (installed: include/agrl), the
# project's warnings.
function(agrl_library name)
  add_library(agrl_${name} ${ARGN})
  add_library(agrl::${name} ALIAS agrl_${name})
  set_target_properties(agrl_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(agrl_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:include/agrl>)
  agrl_target_warnings(agrl_${name})
endfunction()
