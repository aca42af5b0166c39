# ptzcov_isapi: the Hikvision ISAPI PTZ camera driver (XML via ptzcov_soap, over ptzcov_http).
# The parsers are a library of their own so that the fuzzer (fuzz/) builds them without Beast.
add_library(ptzcov_isapi_parsers STATIC src/parsers.cpp)
target_include_directories(ptzcov_isapi_parsers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_isapi_parsers PUBLIC ptzcov_flags ptzcov_camera ptzcov_soap)
add_library(ptzcov_isapi STATIC src/isapi_camera.cpp)
target_link_libraries(ptzcov_isapi PUBLIC ptzcov_flags ptzcov_isapi_parsers ptzcov_camera
                                          ptzcov_http ptzcov_soap)
