# ptzcovd as deployed: the real daemon process with real camsim processes, over loopback
# REST and WebSocket (convergence, a camera's death, restarts, kill -9, SIGHUP, sd_notify).
find_package(Boost 1.81 REQUIRED)
add_executable(ptzcovd_tests daemon_client.cpp ptzcovd_test.cpp lifecycle_test.cpp hardening_test.cpp state_test.cpp connections_test.cpp
  tags_test.cpp drivers_test.cpp shelf_test.cpp obstacles_test.cpp token_tool_test.cpp ops_test.cpp)
target_link_libraries(ptzcovd_tests PRIVATE ptzcov_flags ptzcov_test_support ptzcov_daemon ptzcov_camera_model ptzcov_onvif
                                            Boost::headers Threads::Threads GTest::gtest_main)
ptzcov_test_paths(ptzcovd_tests PROGRAMS ptzcov ptzcovd
                  SOURCES daemon_client.cpp ptzcovd_test.cpp lifecycle_test.cpp hardening_test.cpp state_test.cpp connections_test.cpp
                          tags_test.cpp drivers_test.cpp shelf_test.cpp obstacles_test.cpp token_tool_test.cpp ops_test.cpp)
ptzcov_beast_sources(daemon_client.cpp)
ptzcov_discover_tests(ptzcovd_tests TIMEOUT 180 INTEGRATION)
