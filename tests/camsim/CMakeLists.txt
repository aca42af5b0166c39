# camsim tests: scene validation, rendering checked by the apriltag detector, the ONVIF service,
# the run-time tag set and the bad snapshots over real loopback sockets, and the printed ptzcovd
# configuration (checked by the daemon's own parsers).
add_executable(camsim_tests scene_test.cpp render_test.cpp server_test.cpp device_robustness_test.cpp
                            tags_test.cpp ptzcovd_config_test.cpp snapshot_fault_test.cpp
                            obstacles_test.cpp http_client.cpp tag_detector.cpp)
target_link_libraries(camsim_tests PRIVATE ptzcov_flags ptzcov_camsim ptzcov_vision ptzcov_daemon
                                           GTest::gtest_main)
ptzcov_test_paths(camsim_tests
                  SOURCES scene_test.cpp render_test.cpp server_test.cpp device_robustness_test.cpp
                          tags_test.cpp ptzcovd_config_test.cpp snapshot_fault_test.cpp obstacles_test.cpp)
ptzcov_discover_tests(camsim_tests
                      INTEGRATION_FILTER "CamsimServer.*:CamsimOnly.*:CamsimTags.*:CamsimSnapshotFault.*")

# The real process.
add_executable(camsim_cli_tests cli_test.cpp http_client.cpp)
target_link_libraries(camsim_cli_tests PRIVATE ptzcov_flags ptzcov_camsim ptzcov_daemon GTest::gtest_main)
ptzcov_test_paths(camsim_cli_tests PROGRAMS ptzcov SOURCES cli_test.cpp)
ptzcov_discover_tests(camsim_cli_tests INTEGRATION)

# `ptzcov probe` with each driver against the real process serving the mixed scene.
add_executable(probe_tests probe_test.cpp)
target_link_libraries(probe_tests PRIVATE ptzcov_flags ptzcov_test_support nlohmann_json::nlohmann_json
                                          GTest::gtest_main)
ptzcov_test_paths(probe_tests PROGRAMS ptzcov SOURCES probe_test.cpp)
ptzcov_discover_tests(probe_tests PREFIX camsim.probe INTEGRATION)
