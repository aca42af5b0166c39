# ptzcov_test_support: what several test binaries share: child processes, simulated cameras.
add_library(ptzcov_test_support STATIC src/process.cpp src/camsim_process.cpp)
target_include_directories(ptzcov_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_test_support PRIVATE ptzcov_flags)
target_compile_definitions(ptzcov_test_support PRIVATE
  PTZCOV_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output" PTZCOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
