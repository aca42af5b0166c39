# Camera drivers: one subdirectory per component (soap, onvif, camera, camsim), each a target.
# Order matters only through target dependencies, which CMake resolves after all are added.
file(GLOB _driver_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir IN LISTS _driver_dirs)
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
