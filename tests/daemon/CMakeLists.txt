# Tests of ptzcovd's service layer.
add_executable(daemon_tests state_store_test.cpp config_test.cpp control_loop_test.cpp
  camera_link_camsim_test.cpp camera_link_test.cpp config_fake_test.cpp control_loop_fake_test.cpp
  density_book_test.cpp tokens_test.cpp service_test.cpp service_contract_test.cpp
  config_book_test.cpp accepted_state_test.cpp tags_config_test.cpp tag_finder_test.cpp
  config_vendor_test.cpp camera_link_device_test.cpp jpeg_threads_test.cpp)
# ptzcov_camsim for its --print-config logic: the fake-driver site is built from the demo scene.
target_link_libraries(daemon_tests PRIVATE ptzcov_flags ptzcov_daemon ptzcov_camera_model ptzcov_camsim
                                           ptzcov_test_support GTest::gtest_main)
ptzcov_test_paths(daemon_tests PROGRAMS ptzcov
                  SOURCES state_store_test.cpp config_test.cpp control_loop_test.cpp service_test.cpp
                          camera_link_camsim_test.cpp tag_finder_test.cpp)
# These start camsim processes.
ptzcov_discover_tests(daemon_tests
                      INTEGRATION_FILTER "ControlLoop.*:ServiceTest.*:CameraLinkCamsim.*:Config.CamsimPrintedConfigParses")
