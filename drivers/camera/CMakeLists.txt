# The camera interface every driver implements (header only for now; calibration joins it).
add_library(ptzcov_camera INTERFACE)
target_include_directories(ptzcov_camera INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_camera INTERFACE ptzcov_flags)
