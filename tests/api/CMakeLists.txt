# Tests of ptzcovd's REST/WebSocket API: a real Service and Server in process, talked to over
# loopback sockets with a Beast client; camsim processes where the loop has to run.
if(NOT TARGET ptzcov_api)
  return()
endif()
find_package(Boost 1.81 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS SSL Crypto)
add_executable(api_tests
  client.cpp tls_client.cpp harness.cpp
  bad_requests_test.cpp rest_test.cpp auth_test.cpp websocket_test.cpp limits_test.cpp
  metrics_test.cpp openapi_test.cpp tls_test.cpp)
target_link_libraries(api_tests PRIVATE ptzcov_flags ptzcov_api ptzcov_daemon ptzcov_test_support
                                        Boost::headers OpenSSL::SSL OpenSSL::Crypto Threads::Threads
                                        GTest::gtest_main)
target_compile_definitions(api_tests PRIVATE
  PTZCOV_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output"
  PTZCOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PTZCOV_BIN="$<TARGET_FILE:ptzcov>")
# Asio's inlined executor comparisons trip GCC 12's -Wnull-dereference inside Boost itself.
set_source_files_properties(client.cpp tls_client.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
gtest_discover_tests(api_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
