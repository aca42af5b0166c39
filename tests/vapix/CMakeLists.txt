# VAPIX driver tests: the parsers on every recorded fixture and on broken bodies (unit), and the
# driver against a scripted loopback server (tests/onvif's, unit) and against camsim's VAPIX
# personality served in-process on loopback ports (integration).
find_package(Boost 1.81 REQUIRED)
add_executable(test_vapix parsers_test.cpp scripted_test.cpp camsim_test.cpp
                          ../onvif/test_server.cpp ../camsim/http_client.cpp)
target_link_libraries(test_vapix PRIVATE ptzcov_flags ptzcov_vapix ptzcov_camsim Boost::headers
                                         Threads::Threads GTest::gtest_main)
ptzcov_test_paths(test_vapix SOURCES parsers_test.cpp scripted_test.cpp camsim_test.cpp)
ptzcov_beast_sources(../onvif/test_server.cpp)
ptzcov_discover_tests(test_vapix INTEGRATION_FILTER "VapixCamsim.*")
