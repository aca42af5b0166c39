# Tests of the placement planner: the library's search against exhaustive search, and ptzcov plan
# as a process (its JSON, its errors). Tests with PlanCli in their name start ptzcov
# (integration); the others are unit tests.
add_executable(plan_tests plan_test.cpp)
target_link_libraries(plan_tests PRIVATE ptzcov_flags ptzcov_planner ptzcov_scenario ptzcov_test_support
                                         nlohmann_json::nlohmann_json GTest::gtest_main)
ptzcov_test_paths(plan_tests PROGRAMS ptzcov SOURCES plan_test.cpp)
ptzcov_discover_tests(plan_tests INTEGRATION_FILTER "*PlanCli*")
