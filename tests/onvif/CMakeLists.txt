# ONVIF driver tests: response parsers on every relevant fixture, and the client over loopback
# sockets against an in-test Beast server (fixtures, auth, broken and stalled peers).
find_package(Boost 1.81 REQUIRED)
add_executable(test_onvif
  test_parsers.cpp test_url.cpp test_server.cpp test_http_client.cpp test_camera.cpp)
target_include_directories(test_onvif PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../soap)
target_link_libraries(test_onvif PRIVATE ptzcov_flags ptzcov_onvif Boost::headers Threads::Threads
                                         GTest::gtest_main)
target_compile_definitions(test_onvif PRIVATE PTZCOV_SHARED_DIR="${PTZCOV_SHARED_DIR}")
gtest_discover_tests(test_onvif TEST_PREFIX "onvif." DISCOVERY_TIMEOUT 30)
# Same Asio -Wnull-dereference false positive as drivers/onvif/src/http_client.cpp.
set_source_files_properties(test_server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

# Against the real simulator process: `ptzcov camsim` started by the test on a free loopback
# port, driven through OnvifCamera (auth modes, clock skew, moves, every injected fault).
if(TARGET ptzcov_camsim AND TARGET ptzcov)
  add_executable(test_onvif_camsim test_camsim.cpp)
  target_link_libraries(test_onvif_camsim PRIVATE ptzcov_flags ptzcov_onvif
                                                  nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(test_onvif_camsim PRIVATE
    PTZCOV_BIN="$<TARGET_FILE:ptzcov>" PTZCOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_onvif_camsim ptzcov)
  gtest_discover_tests(test_onvif_camsim TEST_PREFIX "onvif.camsim." DISCOVERY_TIMEOUT 30)
endif()
