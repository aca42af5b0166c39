# ptzcov_beast_sources(<source>...): marks the sources of the current directory that include
# Boost.Asio/Beast (the slowest files to compile here, kept apart from the rest on purpose).
function(ptzcov_beast_sources)
  # GCC 12's flow-based -Wnull-dereference, once optimised, reports Asio's inlined executor
  # comparisons inside boost/asio/detail (not our code). ptzcov_flags leaves it off (g++ -Q
  # --help=warnings); this keeps those files quiet for a build that turns it on.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -Wno-null-dereference)
  endif()
endfunction()
