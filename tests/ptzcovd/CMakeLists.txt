# ptzcovd as deployed: the real daemon process with real camsim processes, over loopback
# REST and WebSocket (convergence, a camera's death, restarts, kill -9, SIGHUP, sd_notify).
if(NOT TARGET ptzcovd)
  return()
endif()
find_package(Boost 1.81 REQUIRED)
add_executable(ptzcovd_tests daemon_client.cpp ptzcovd_test.cpp lifecycle_test.cpp)
target_link_libraries(ptzcovd_tests PRIVATE ptzcov_flags ptzcov_test_support ptzcov_daemon ptzcov_camera_model ptzcov_onvif
                                            Boost::headers Threads::Threads GTest::gtest_main)
target_compile_definitions(ptzcovd_tests PRIVATE
  PTZCOV_BIN="$<TARGET_FILE:ptzcov>"
  PTZCOVD_BIN="$<TARGET_FILE:ptzcovd>"
  PTZCOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PTZCOV_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output")
add_dependencies(ptzcovd_tests ptzcov ptzcovd)
gtest_discover_tests(ptzcovd_tests TEST_PREFIX "ptzcovd." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 180)
