# Tests of ptzcovd's service layer.
if(NOT TARGET ptzcov_daemon)
  return()
endif()
add_executable(daemon_tests state_store_test.cpp config_test.cpp control_loop_test.cpp
  camera_link_camsim_test.cpp camera_link_test.cpp config_fake_test.cpp control_loop_fake_test.cpp
  density_book_test.cpp tokens_test.cpp service_test.cpp)
# ptzcov_camsim for its --print-config logic: the fake-driver site is built from the demo scene.
target_link_libraries(daemon_tests PRIVATE ptzcov_flags ptzcov_daemon ptzcov_camsim ptzcov_test_support
                                           GTest::gtest_main)
target_compile_definitions(daemon_tests PRIVATE
  PTZCOV_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output"
  PTZCOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PTZCOV_BIN="$<TARGET_FILE:ptzcov>")
gtest_discover_tests(daemon_tests DISCOVERY_TIMEOUT 60)
