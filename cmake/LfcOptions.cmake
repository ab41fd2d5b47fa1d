# Sanitizers are chosen by preset (asan, tsan); they apply to everything built in that tree.
set(LFC_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address', or 'thread'")
if(LFC_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(LFC_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT LFC_SANITIZE STREQUAL "")
  message(FATAL_ERROR "LFC_SANITIZE must be '', 'address' or 'thread', not '${LFC_SANITIZE}'")
endif()

option(LFC_FUZZ "Build libFuzzer targets (needs clang)" OFF)
