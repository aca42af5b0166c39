# vision tests. scan_plan_tests stands alone until the lead's vision_tests lands here; then
# scan_plan_test.cpp joins vision_tests (it needs ptzcov_vision, ptzcov_camsim and the paths).
add_executable(scan_plan_tests scan_plan_test.cpp)
target_link_libraries(scan_plan_tests PRIVATE ptzcov_flags ptzcov_vision ptzcov_camsim GTest::gtest_main)
ptzcov_test_paths(scan_plan_tests SOURCES scan_plan_test.cpp)
ptzcov_discover_tests(scan_plan_tests)
