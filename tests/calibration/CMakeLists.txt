# Calibration property tests: seeded random poses, round trips and nearest-reachable clamps.
add_executable(calibration_tests calibration_test.cpp calibration_json_test.cpp
  calibration_fit_test.cpp)
target_link_libraries(calibration_tests PRIVATE ptzcov_flags ptzcov_camera GTest::gtest_main)
gtest_discover_tests(calibration_tests TEST_PREFIX "calibration." DISCOVERY_TIMEOUT 30)
