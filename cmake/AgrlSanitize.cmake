# AGRL_SANITIZE=address,undefined builds everything with those sanitizers.
if(AGRL_SANITIZE)
  set(_agrl_san_flags -fsanitize=${AGRL_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_compile_options(${_agrl_san_flags})
  add_link_options(-fsanitize=${AGRL_SANITIZE})
  message(STATUS "agrl: sanitizers ${AGRL_SANITIZE}")
endif()
