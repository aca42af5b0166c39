# Project-wide warning and sanitizer flags, applied through the ptzcov_flags interface target.
add_library(ptzcov_flags INTERFACE)
target_compile_options(ptzcov_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wdouble-promotion
  # C++20 designated initializers may leave members at their defaults on purpose.
  -Wno-missing-field-initializers
  # No fused multiply-add contraction: every build and ISA computes the same bits.
  -ffp-contract=off)
if(PTZCOV_WERROR)
  target_compile_options(ptzcov_flags INTERFACE -Werror)
endif()
if(PTZCOV_SANITIZE)
  target_compile_options(ptzcov_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(ptzcov_flags INTERFACE -fsanitize=address,undefined)
endif()
