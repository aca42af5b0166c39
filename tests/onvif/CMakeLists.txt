# ONVIF driver tests: response parsers on every relevant fixture, and the client over loopback
# sockets against an in-test Beast server (fixtures, auth, broken and stalled peers).
find_package(Boost 1.81 REQUIRED)
add_executable(test_onvif
  test_parsers.cpp test_url.cpp test_server.cpp test_http_client.cpp test_camera.cpp)
target_include_directories(test_onvif PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../soap)
target_link_libraries(test_onvif PRIVATE ptzcov_flags ptzcov_onvif Boost::headers Threads::Threads
                                         GTest::gtest_main)
ptzcov_test_paths(test_onvif SOURCES test_parsers.cpp test_camera.cpp)  # through fixtures.hpp
ptzcov_beast_sources(test_server.cpp)
ptzcov_discover_tests(test_onvif)

# Against the real simulator process: `ptzcov camsim` started by the test on a free loopback
# port, driven through OnvifCamera (auth modes, clock skew, moves, every injected fault).
add_executable(test_onvif_camsim test_camsim.cpp)
target_link_libraries(test_onvif_camsim PRIVATE ptzcov_flags ptzcov_onvif nlohmann_json::nlohmann_json
                                                GTest::gtest_main)
ptzcov_test_paths(test_onvif_camsim PROGRAMS ptzcov SOURCES test_camsim.cpp)
ptzcov_discover_tests(test_onvif_camsim PREFIX onvif.camsim INTEGRATION)
