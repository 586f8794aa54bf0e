# agrl::base: what every module needs and nothing else (header-only).
add_library(agrl_base INTERFACE)
add_library(agrl::base ALIAS agrl_base)
set_target_properties(agrl_base PROPERTIES EXPORT_NAME base)
target_include_directories(agrl_base INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                               $<INSTALL_INTERFACE:include/agrl>)
# Installed, every agrl library carries the instruction set and the
# floating-point rule it was built with: Eigen's member layout depends on
# the SIMD width, so a consumer built for another one would crash.
target_compile_options(agrl_base INTERFACE $<INSTALL_INTERFACE:${AGRL_ABI_FLAGS}>)
