# ptzcov_http unit tests: the authentication policy of DigestSession (no sockets; the client over
# loopback is tested in tests/onvif and by the vendor drivers' camsim tests).
add_executable(test_http digest_session_test.cpp)
target_link_libraries(test_http PRIVATE ptzcov_flags ptzcov_http GTest::gtest_main)
ptzcov_discover_tests(test_http)
