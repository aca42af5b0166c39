# The camera library's tests: calibration properties (seeded random poses, round trips and
# nearest-reachable clamps, fits, the calibration as the coverage core sees it) and printable().
add_executable(calibration_tests calibration_test.cpp calibration_json_test.cpp
                                 calibration_fit_test.cpp calibration_spec_test.cpp camera_model_test.cpp
                                 printable_test.cpp
                                 random_calibration.cpp)
target_link_libraries(calibration_tests PRIVATE ptzcov_flags ptzcov_camera_model GTest::gtest_main)
ptzcov_discover_tests(calibration_tests)
