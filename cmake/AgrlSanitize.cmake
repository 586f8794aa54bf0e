# AGRL_SANITIZE=address,undefined builds everything with those sanitizers.
if(AGRL_SANITIZE)
  set(_agrl_san_flags -fsanitize=${AGRL_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  # -O1, as the sanitizers' own documentation advises: their checks do not
  # need more, and it compiles in about half the time of -O3.
  add_compile_options(${_agrl_san_flags} -O1)
  add_link_options(-fsanitize=${AGRL_SANITIZE})
  message(STATUS "agrl: sanitizers ${AGRL_SANITIZE}")
endif()
