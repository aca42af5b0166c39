# ptzcov_onvif: the ONVIF PTZ camera driver (SOAP via ptzcov_soap, over ptzcov_http).
add_library(ptzcov_onvif STATIC
  src/parsers.cpp src/requests.cpp src/soap_client.cpp src/onvif_camera.cpp)
target_include_directories(ptzcov_onvif PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_onvif PUBLIC ptzcov_flags ptzcov_camera ptzcov_soap ptzcov_http)
