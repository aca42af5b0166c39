# ptzcov_soap unit tests: hash/Base64 vectors, WS-Security, HTTP Digest (RFC vectors), XML, envelopes.
add_executable(test_soap
  test_crypto.cpp test_wsse.cpp test_http_digest.cpp test_xml.cpp test_envelope.cpp)
target_link_libraries(test_soap PRIVATE ptzcov_flags ptzcov_soap GTest::gtest_main)
ptzcov_test_paths(test_soap SOURCES test_xml.cpp test_envelope.cpp)  # through fixtures.hpp
ptzcov_discover_tests(test_soap)
