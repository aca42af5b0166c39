# ptzcov_daemon: ptzcovd's service layer: configuration, persistence, the control loop (the API follows).
add_library(ptzcov_daemon src/state_store.cpp src/config.cpp src/camera_link.cpp src/control_loop.cpp)
target_include_directories(ptzcov_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_daemon PUBLIC nlohmann_json::nlohmann_json ptzcov_coverage ptzcov_camera ptzcov_onvif
                                    PRIVATE ptzcov_flags ptzcov_scenario)
