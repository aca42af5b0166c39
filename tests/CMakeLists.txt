# Tests: one subdirectory per layer; each registers its gtest binaries with CTest.
# Shared fixtures live beside the clone (../shared: spec/ and fixtures/), or where the
# PTZCOV_SHARED_DIR environment variable says; tests get the path as a macro. Without them most
# tests fail on missing files, so configuring stops here and says so instead.
if(DEFINED ENV{PTZCOV_SHARED_DIR})
  set(_shared_default "$ENV{PTZCOV_SHARED_DIR}")
else()
  set(_shared_default "${PROJECT_SOURCE_DIR}/../shared")
endif()
set(PTZCOV_SHARED_DIR "${_shared_default}" CACHE PATH "The shared/ folder (spec, fixtures)")
if(NOT IS_DIRECTORY "${PTZCOV_SHARED_DIR}/spec" OR NOT IS_DIRECTORY "${PTZCOV_SHARED_DIR}/fixtures")
  message(FATAL_ERROR "PTZCOV_SHARED_DIR: ${PTZCOV_SHARED_DIR} has no spec/ and fixtures/ (the "
                      "shared folder the tests read); put the clone beside it, or set "
                      "PTZCOV_SHARED_DIR (environment or -D) to it")
endif()
include(GoogleTest)

# ptzcov_test_paths(<target> [PROGRAMS <program>...] SOURCES <source>...)
# The paths a test needs as macros (PTZCOV_SOURCE_DIR, PTZCOV_SHARED_DIR, PTZCOV_TEST_OUTPUT, and
# <PROGRAM>_BIN, e.g. PTZCOV_BIN, for each program it starts, which it then depends on). Set on
# the sources that use them only: the others then compile to the same bytes in every clone, and a
# compiler cache shared between clones (scripts/build.sh) serves them.
function(ptzcov_test_paths target)
  cmake_parse_arguments(arg "" "" "PROGRAMS;SOURCES" ${ARGN})
  set(_defs "PTZCOV_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"" "PTZCOV_SHARED_DIR=\"${PTZCOV_SHARED_DIR}\""
            "PTZCOV_TEST_OUTPUT=\"${CMAKE_BINARY_DIR}/test-output\"")
  foreach(_program IN LISTS arg_PROGRAMS)
    string(TOUPPER "${_program}" _name)
    list(APPEND _defs "${_name}_BIN=\"$<TARGET_FILE:${_program}>\"")
    add_dependencies(${target} ${_program})
  endforeach()
  set_property(SOURCE ${arg_SOURCES} APPEND PROPERTY COMPILE_DEFINITIONS ${_defs})
endfunction()

# ptzcov_discover_tests(<target> [PREFIX <p>] [TIMEOUT <s>] [INTEGRATION | INTEGRATION_FILTER <f>])
# Registers a gtest binary's tests as `<p>.<Suite>.<Test>` (<p> defaults to the directory's name,
# so that `ctest -R '^api\.'` runs one layer), labelled `unit` or `integration`: a test that starts
# another process (ptzcov, camsim, ptzcovd, node or a browser) is `integration`, so that
# `ctest -L unit` runs the fast ones alone. INTEGRATION_FILTER is a gtest filter of a binary's
# integration tests; its other tests are `unit`. (One label each: gtest_discover_tests cannot
# pass a list-valued property.)
function(ptzcov_discover_tests target)
  cmake_parse_arguments(arg "INTEGRATION" "PREFIX;TIMEOUT;INTEGRATION_FILTER" "" ${ARGN})
  if(NOT arg_PREFIX)
    get_filename_component(arg_PREFIX "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
  endif()
  set(_common TEST_PREFIX "${arg_PREFIX}." DISCOVERY_TIMEOUT 60)
  set(_properties)
  if(arg_TIMEOUT)
    list(APPEND _properties TIMEOUT ${arg_TIMEOUT})
  endif()
  if(arg_INTEGRATION_FILTER)
    gtest_discover_tests(${target} ${_common} TEST_FILTER "${arg_INTEGRATION_FILTER}"
                         PROPERTIES ${_properties} LABELS integration)
    gtest_discover_tests(${target} ${_common} TEST_FILTER "-${arg_INTEGRATION_FILTER}"
                         PROPERTIES ${_properties} LABELS unit)
  elseif(arg_INTEGRATION)
    gtest_discover_tests(${target} ${_common} PROPERTIES ${_properties} LABELS integration)
  else()
    gtest_discover_tests(${target} ${_common} PROPERTIES ${_properties} LABELS unit)
  endif()
endfunction()

add_subdirectory(support)
add_subdirectory(fields)
add_subdirectory(cli)
add_subdirectory(coverage)
add_subdirectory(plan)
add_subdirectory(calibration)
add_subdirectory(soap)
add_subdirectory(http)
add_subdirectory(onvif)
add_subdirectory(vapix)
add_subdirectory(onvif-node)
add_subdirectory(isapi)
add_subdirectory(camsim)
add_subdirectory(vision)
add_subdirectory(fake)
add_subdirectory(daemon)
if(PTZCOV_BUILD_API)
  add_subdirectory(api)
  add_subdirectory(ptzcovd)
  add_subdirectory(web)
  add_subdirectory(docs)
  add_subdirectory(packaging)
  add_subdirectory(calibrate)  # ptzcov calibrate against camsim, its block checked by ptzcovd
endif()
