# ptzcov_onvif: the ONVIF PTZ camera driver (HTTP/1.1 client on Boost.Beast, SOAP via ptzcov_soap).
# Beast lives in src/http_client.cpp only: it is by far the slowest thing to compile here.
find_package(Boost 1.81 REQUIRED)
add_library(ptzcov_onvif STATIC
  src/http_client.cpp src/url.cpp src/parsers.cpp src/requests.cpp src/soap_client.cpp
  src/onvif_camera.cpp)
target_include_directories(ptzcov_onvif PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_onvif
  PUBLIC ptzcov_flags ptzcov_camera ptzcov_soap
  PRIVATE Boost::headers Threads::Threads)
ptzcov_beast_sources(src/http_client.cpp)
