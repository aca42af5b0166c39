# ptzcov_fake: the "fake" driver, an in-process PTZ camera with camsim's motion model, scriptable
# faults and an injectable clock (no sockets, no Beast, no OpenCV).
add_library(ptzcov_fake STATIC src/fake_camera.cpp src/fake_options.cpp)
target_include_directories(ptzcov_fake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_fake PUBLIC ptzcov_flags ptzcov_camera PRIVATE ptzcov_fields)
