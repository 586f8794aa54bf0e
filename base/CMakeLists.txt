# agrl::base: what every module needs and nothing else (header-only).
add_library(agrl_base INTERFACE)
add_library(agrl::base ALIAS agrl_base)
target_include_directories(agrl_base INTERFACE ${PROJECT_SOURCE_DIR})
