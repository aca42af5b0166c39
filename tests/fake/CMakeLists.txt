# The fake driver: its motion (camsim's model) on an injected clock, its faults, its options.
add_executable(fake_tests fake_camera_test.cpp fake_options_test.cpp)
target_link_libraries(fake_tests PRIVATE ptzcov_flags ptzcov_fake nlohmann_json::nlohmann_json
                                         GTest::gtest_main)
gtest_discover_tests(fake_tests TEST_PREFIX "fake." DISCOVERY_TIMEOUT 30)
