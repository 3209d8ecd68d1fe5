# PALPATE_SANITIZE: build everything (libraries, tests, programs) with sanitizers, in a build folder of its own
# (./dev.sh sanitize). "address,undefined": ASan and UBSan, every report fatal; "thread": TSan. Empty: none.
set(PALPATE_SANITIZE "" CACHE STRING "Sanitizers for the whole build: address,undefined | thread | empty")
if(PALPATE_SANITIZE)
  if(NOT PALPATE_SANITIZE MATCHES "^(address,undefined|undefined,address|address|undefined|thread)$")
    message(FATAL_ERROR "PALPATE_SANITIZE='${PALPATE_SANITIZE}': use address,undefined or thread")
  endif()
  add_compile_options(-fsanitize=${PALPATE_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${PALPATE_SANITIZE})
endif()
