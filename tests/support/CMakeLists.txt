# ptzcov_test_support: what several test binaries share: child processes, simulated cameras.
add_library(ptzcov_test_support STATIC src/process.cpp src/camsim_process.cpp)
target_include_directories(ptzcov_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_test_support PRIVATE ptzcov_flags)
ptzcov_test_paths(ptzcov_test_support SOURCES src/process.cpp)
