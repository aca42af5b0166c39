# ISAPI driver tests: the parsers on every recorded body and on synthetic bad ones, the camsim
# ISAPI personality's scene checks, and IsapiCamera against an in-process camsim::Server on
# loopback (moves across the azimuth seam, auth, faults, error bodies).
add_executable(test_isapi test_parsers.cpp camsim_test.cpp)
target_link_libraries(test_isapi PRIVATE ptzcov_flags ptzcov_isapi ptzcov_camsim GTest::gtest_main)
ptzcov_test_paths(test_isapi SOURCES test_parsers.cpp camsim_test.cpp)
ptzcov_discover_tests(test_isapi INTEGRATION_FILTER "IsapiCamsim.*")
