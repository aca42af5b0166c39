# Tests: one subdirectory per layer; each registers its gtest binaries with CTest.
# Shared fixtures live beside the clone (../shared/fixtures); tests get the path as an env var.
set(PTZCOV_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder (spec, fixtures)")
include(GoogleTest)
file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir IN LISTS _test_dirs)
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
