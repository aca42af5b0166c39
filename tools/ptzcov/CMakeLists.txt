# ptzcov: the companion CLI (simulate, render; probe and camsim from the drivers).
file(GLOB _ptzcov_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ptzcov ${_ptzcov_sources})
target_link_libraries(ptzcov PRIVATE ptzcov_flags ptzcov_cli_args ptzcov_scenario ptzcov_render)
# Drivers' commands link their libraries here when they exist.
foreach(_lib ptzcov_onvif ptzcov_camsim ptzcov_camera_model)
  if(TARGET ${_lib})
    target_link_libraries(ptzcov PRIVATE ${_lib})
  endif()
endforeach()
