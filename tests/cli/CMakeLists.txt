# The command-line reader the tools share.
add_executable(cli_args_tests args_test.cpp)
target_link_libraries(cli_args_tests PRIVATE ptzcov_flags ptzcov_cli_args GTest::gtest_main)
ptzcov_discover_tests(cli_args_tests)
