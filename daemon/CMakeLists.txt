# ptzcov_daemon: ptzcovd's service layer: configuration, persistence, tokens, the control loop and
# the service object the API calls.
add_library(ptzcov_daemon
  src/accepted_state.cpp
  src/camera_factory.cpp
  src/camera_link.cpp
  src/config.cpp
  src/config_book.cpp
  src/control_loop.cpp
  src/control_loop_tags.cpp
  src/density_book.cpp
  src/density_limits.cpp
  src/log.cpp
  src/service.cpp
  src/service_error.cpp
  src/service_loop.cpp
  src/service_tags.cpp
  src/tag_work.cpp
  src/state_document.cpp
  src/state_store.cpp
  src/tag_finder.cpp
  src/tags_config.cpp
  src/tokens.cpp)
target_include_directories(ptzcov_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_daemon PUBLIC nlohmann_json::nlohmann_json ptzcov_coverage ptzcov_camera ptzcov_onvif ptzcov_vapix ptzcov_isapi
                                           ptzcov_fake
                                           ptzcov_vision
                                    PRIVATE ptzcov_flags ptzcov_fields ptzcov_camera_model ptzcov_scenario ptzcov_render ptzcov_soap)
