# Tests of the JSON reader every parser uses.
add_executable(fields_tests reader_test.cpp)
target_link_libraries(fields_tests PRIVATE ptzcov_flags ptzcov_fields GTest::gtest_main)
ptzcov_discover_tests(fields_tests)
