# camsim tests: scene validation, rendering checked by the apriltag detector, and the ONVIF
# service over real loopback sockets.
add_executable(camsim_tests scene_test.cpp render_test.cpp server_test.cpp device_robustness_test.cpp
                            http_client.cpp)
target_link_libraries(camsim_tests PRIVATE ptzcov_flags ptzcov_camsim GTest::gtest_main)
target_compile_definitions(camsim_tests PRIVATE
  PTZCOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PTZCOV_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output/camsim")
gtest_discover_tests(camsim_tests TEST_PREFIX "camsim." DISCOVERY_TIMEOUT 30)

# The real process, when the CLI is part of the build.
if(TARGET ptzcov)
  add_executable(camsim_cli_tests cli_test.cpp http_client.cpp)
  target_link_libraries(camsim_cli_tests PRIVATE ptzcov_flags ptzcov_camsim GTest::gtest_main)
  target_compile_definitions(camsim_cli_tests PRIVATE
    PTZCOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PTZCOV_BIN="$<TARGET_FILE:ptzcov>")
  add_dependencies(camsim_cli_tests ptzcov)
  gtest_discover_tests(camsim_cli_tests TEST_PREFIX "camsim." DISCOVERY_TIMEOUT 30)
endif()
