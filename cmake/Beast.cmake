# ptzcov_beast_sources(<source>...): marks the sources of the current directory that include
# Boost.Asio/Beast (the slowest files to compile here, kept apart from the rest on purpose).
function(ptzcov_beast_sources)
  # GCC 12's flow-based -Wnull-dereference, once optimised, reports Asio's inlined executor
  # comparisons inside boost/asio/detail (not our code). ptzcov_flags leaves it off (g++ -Q
  # --help=warnings); this keeps those files quiet for a build that turns it on.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -Wno-null-dereference)
  endif()
  # Sanitizer builds exist to run the tests instrumented, and these files are I/O glue: -O0 (last
  # on the line, so it wins over the build type's -O1) halves their compile time under the
  # sanitizers (api/src/websocket_session.cpp with address,undefined: 230 s at -O1 -g1, 110 s at
  # -O0 -g1, two compiles at once on the 2-core CI machine) and leaves every check in place.
  if(_ptzcov_sanitizers)
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -O0)
  endif()
endfunction()
