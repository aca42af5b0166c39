# Project-wide warning and sanitizer flags, applied through the ptzcov_flags interface target.
add_library(ptzcov_flags INTERFACE)
target_compile_options(ptzcov_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
  -ffp-contract=off)
if(PTZCOV_WERROR)
  target_compile_options(ptzcov_flags INTERFACE -Werror)
endif()
if(PTZCOV_SANITIZE)
  target_compile_options(ptzcov_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(ptzcov_flags INTERFACE -fsanitize=address,undefined)
endif()
