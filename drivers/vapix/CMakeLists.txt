# ptzcov_vapix: the Axis VAPIX PTZ camera driver (param.cgi, ptz.cgi, image.cgi over ptzcov_http).
# parsers.cpp is pure (no I/O), so the fuzzer and the tests use it without a socket.
add_library(ptzcov_vapix STATIC src/parsers.cpp src/vapix_camera.cpp)
target_include_directories(ptzcov_vapix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_vapix PUBLIC ptzcov_flags ptzcov_camera ptzcov_http)
