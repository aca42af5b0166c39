# ptzcov_http: the camera drivers' HTTP/1.1 client on Boost.Beast, URLs, the logging hook, and
# HTTP authentication (Digest, opt-in Basic) for the vendor drivers and the ONVIF one.
# Beast lives in src/http_client.cpp only: it is by far the slowest thing to compile here.
find_package(Boost 1.81 REQUIRED)
add_library(ptzcov_http STATIC
  src/http_client.cpp src/url.cpp src/digest_session.cpp src/auth_client.cpp src/jpeg_reply.cpp)
target_include_directories(ptzcov_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_http
  PUBLIC ptzcov_flags ptzcov_camera ptzcov_soap
  PRIVATE Boost::headers Threads::Threads)
ptzcov_beast_sources(src/http_client.cpp)
