# The fake driver (its motion on an injected clock, its faults, its options), and drivers::settle
# and drivers::snapshot_at_rest on it.
add_executable(fake_tests fake_camera_test.cpp fake_options_test.cpp settle_test.cpp
                          snapshot_at_rest_test.cpp)
target_link_libraries(fake_tests PRIVATE ptzcov_flags ptzcov_fake nlohmann_json::nlohmann_json
                                         GTest::gtest_main)
ptzcov_discover_tests(fake_tests)
