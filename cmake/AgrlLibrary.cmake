# agrl_library(NAME sources...): the library of one top-level folder,
# agrl_NAME with the alias agrl::NAME, includes from the repository root,
# the project's warnings.
function(agrl_library name)
  add_library(agrl_${name} ${ARGN})
  add_library(agrl::${name} ALIAS agrl_${name})
  target_include_directories(agrl_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  agrl_target_warnings(agrl_${name})
endfunction()
