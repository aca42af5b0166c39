# ptzcov calibrate: its fits and the config splice on their own (unit), and the real command
# against camsim's cameras, whose true calibration is their scene's (integration).
add_executable(calibrate_unit_tests calibrate_fit_test.cpp)
target_link_libraries(calibrate_unit_tests PRIVATE ptzcov_flags ptzcov_calibrate ptzcov_fields
                                                   GTest::gtest_main)
ptzcov_discover_tests(calibrate_unit_tests PREFIX calibrate)

add_executable(calibrate_tests calibrate_test.cpp)
target_link_libraries(calibrate_tests PRIVATE ptzcov_flags ptzcov_test_support ptzcov_camsim
                                              ptzcov_camera nlohmann_json::nlohmann_json
                                              GTest::gtest_main)
ptzcov_test_paths(calibrate_tests PROGRAMS ptzcov ptzcovd SOURCES calibrate_test.cpp)
ptzcov_discover_tests(calibrate_tests PREFIX calibrate TIMEOUT 300 INTEGRATION)
