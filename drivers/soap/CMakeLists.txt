# ptzcov_soap: XML DOM (libxml2), hashes (OpenSSL), WS-Security, HTTP Digest, SOAP envelopes.
# No networking here, so both the ONVIF client and the camera simulator can build on it.
find_package(LibXml2 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(ptzcov_soap STATIC
  src/xml.cpp src/xml_writer.cpp src/crypto.cpp src/wsse.cpp src/http_digest.cpp
  src/envelope.cpp)
target_include_directories(ptzcov_soap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_soap PUBLIC ptzcov_flags PRIVATE LibXml2::LibXml2 OpenSSL::Crypto)
