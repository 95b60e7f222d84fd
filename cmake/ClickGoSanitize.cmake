# CLICKGO_SANITIZE=address|undefined|thread: every target of the tree (ours and the generated
# IDL types) is compiled and linked with the sanitizer. `address` includes `undefined`
# (AddressSanitizer + UBSan in one build: the two combine, TSan combines with neither).
# Runtime options and the suppressions file: scripts/sanitize.sh and tests/sanitizers/.
set(_clickgo_san_flags -fno-omit-frame-pointer -g)
if(CLICKGO_FUZZ)
  # libFuzzer: coverage instrumentation everywhere; the fuzz targets link -fsanitize=fuzzer.
  list(APPEND _clickgo_san_flags -fsanitize=fuzzer-no-link)
endif()
if(NOT CLICKGO_SANITIZE)
elseif(CLICKGO_SANITIZE STREQUAL "address")
  list(APPEND _clickgo_san_flags -fsanitize=address,undefined)
elseif(CLICKGO_SANITIZE STREQUAL "undefined")
  list(APPEND _clickgo_san_flags -fsanitize=undefined)
elseif(CLICKGO_SANITIZE STREQUAL "thread")
  list(APPEND _clickgo_san_flags -fsanitize=thread)
else()
  message(FATAL_ERROR "CLICKGO_SANITIZE must be address, undefined or thread, "
                      "got '${CLICKGO_SANITIZE}'")
endif()
add_compile_options(${_clickgo_san_flags})
add_link_options(${_clickgo_san_flags})
message(STATUS "Sanitizer build: ${CLICKGO_SANITIZE} (${_clickgo_san_flags})")
