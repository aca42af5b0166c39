# ptzcov_daemon: ptzcovd's service layer: configuration, persistence, tokens, the control loop and
# the service object the API calls.
add_library(ptzcov_daemon
  src/state_store.cpp src/config.cpp src/camera_factory.cpp src/camera_link.cpp src/control_loop.cpp src/log.cpp
  src/tokens.cpp src/density_book.cpp src/state_document.cpp src/service.cpp src/service_loop.cpp)
target_include_directories(ptzcov_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_daemon PUBLIC nlohmann_json::nlohmann_json ptzcov_coverage ptzcov_camera ptzcov_onvif ptzcov_fake
                                    PRIVATE ptzcov_flags ptzcov_scenario ptzcov_render ptzcov_soap)
