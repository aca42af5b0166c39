# Tests of the coverage core, the scenario format and ptzcov simulate.
add_executable(coverage_tests
  random_scenarios.cpp
  fast_exp_test.cpp
  centroid_test.cpp
  kernel_test.cpp
  gradient_test.cpp
  laws_test.cpp
  limits_test.cpp
  expected_test.cpp
  obstacles_test.cpp
  worker_pool_test.cpp)
target_include_directories(coverage_tests PRIVATE ${PROJECT_SOURCE_DIR}/coverage/src)
target_link_libraries(coverage_tests PRIVATE ptzcov_flags ptzcov_coverage ptzcov_scenario GTest::gtest_main)
ptzcov_test_paths(coverage_tests SOURCES laws_test.cpp expected_test.cpp)
ptzcov_discover_tests(coverage_tests)

# The real CLI process.
add_executable(simulate_cli_tests simulate_cli_test.cpp numpy_check_test.cpp)
target_link_libraries(simulate_cli_tests PRIVATE ptzcov_flags ptzcov_test_support nlohmann_json::nlohmann_json GTest::gtest_main
                                                 ${OpenCV_LIBS})
target_include_directories(simulate_cli_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
ptzcov_test_paths(simulate_cli_tests PROGRAMS ptzcov SOURCES simulate_cli_test.cpp numpy_check_test.cpp)
ptzcov_discover_tests(simulate_cli_tests INTEGRATION)
