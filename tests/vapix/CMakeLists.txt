# VAPIX driver tests: the parsers on every recorded fixture and on broken bodies (unit), and the
# driver against camsim's VAPIX personality served in-process on loopback ports (integration).
add_executable(test_vapix parsers_test.cpp camsim_test.cpp ../camsim/http_client.cpp)
target_link_libraries(test_vapix PRIVATE ptzcov_flags ptzcov_vapix ptzcov_camsim GTest::gtest_main)
ptzcov_test_paths(test_vapix SOURCES parsers_test.cpp camsim_test.cpp)
ptzcov_discover_tests(test_vapix INTEGRATION_FILTER "VapixCamsim.*")
