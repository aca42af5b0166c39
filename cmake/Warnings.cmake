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

# PTZCOV_SANITIZE: OFF, "address,undefined" (ON means the same) or "thread". ThreadSanitizer
# cannot share a binary with AddressSanitizer, hence one set per build directory.
if(NOT DEFINED PTZCOV_SANITIZE OR PTZCOV_SANITIZE MATCHES "^(|OFF|off|NO|no|FALSE|false|0)$")
  set(_ptzcov_sanitizers "")
elseif(PTZCOV_SANITIZE MATCHES "^(ON|on|YES|yes|TRUE|true|1|address,undefined)$")
  set(_ptzcov_sanitizers address,undefined)
elseif(PTZCOV_SANITIZE STREQUAL "thread")
  set(_ptzcov_sanitizers thread)
else()
  message(FATAL_ERROR "PTZCOV_SANITIZE=${PTZCOV_SANITIZE}: expected OFF, address,undefined (or ON) or thread")
endif()
if(_ptzcov_sanitizers STREQUAL "address,undefined")
  target_compile_options(ptzcov_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(ptzcov_flags INTERFACE -fsanitize=address,undefined)
elseif(_ptzcov_sanitizers STREQUAL "thread")
  target_compile_options(ptzcov_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(ptzcov_flags INTERFACE -fsanitize=thread)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC warns that TSan does not model std::atomic_thread_fence, which Asio's fenced_block
    # uses around every handler call (boost/asio/detail, not our code). The order between a
    # handler and the thread that queued it comes from the scheduler's mutex, which TSan sees.
    target_compile_options(ptzcov_flags INTERFACE -Wno-tsan)
  endif()
endif()
