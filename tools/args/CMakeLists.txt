# ptzcov_cli_args: the command-line reader both tools use (ptzcov's subcommands and ptzcovd).
add_library(ptzcov_cli_args STATIC src/args.cpp)
target_include_directories(ptzcov_cli_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_cli_args PRIVATE ptzcov_flags)
