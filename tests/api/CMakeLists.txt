# Tests of ptzcovd's REST/WebSocket API: a real Service and Server in process, talked to over
# loopback sockets with a Beast client; camsim processes where the loop has to run.
find_package(Boost 1.81 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS SSL Crypto)
add_executable(api_tests
  client.cpp tls_client.cpp harness.cpp
  bad_requests_test.cpp rest_test.cpp auth_test.cpp websocket_test.cpp limits_test.cpp
  metrics_test.cpp openapi_test.cpp tls_test.cpp security_headers_test.cpp
  websocket_shutdown_test.cpp render_test.cpp)
target_link_libraries(api_tests PRIVATE ptzcov_flags ptzcov_api ptzcov_daemon ptzcov_test_support
                                        Boost::headers OpenSSL::SSL OpenSSL::Crypto Threads::Threads
                                        GTest::gtest_main)
ptzcov_test_paths(api_tests PROGRAMS ptzcov SOURCES harness.cpp)
ptzcov_beast_sources(client.cpp tls_client.cpp)
ptzcov_discover_tests(api_tests TIMEOUT 120 INTEGRATION)
