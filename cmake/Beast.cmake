# ptzcov_beast_sources(<source>...): marks the sources of the current directory that include
# Boost.Asio/Beast (the slowest files to compile here, kept apart from the rest on purpose).
function(ptzcov_beast_sources)
  # Asio's inlined executor comparisons trip GCC 12's flow-based -Wnull-dereference inside
  # boost/asio/detail (not our code) once optimised.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -Wno-null-dereference)
  endif()
endfunction()
