# ptzcov_api: ptzcovd's REST and WebSocket server (Boost.Beast, optional TLS), thin over
# daemon::Service. Beast is confined to the session/listener/server sources: they are by far the
# slowest files to compile here; the router, auth, metrics and static files are Beast-free.
find_package(Boost 1.81 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS SSL Crypto)

# api/openapi.json is the one source of the document; it is embedded as bytes at build time so
# that editing it rebuilds the library (no reconfigure) and no string-literal limits apply.
set(_openapi_cpp ${CMAKE_CURRENT_BINARY_DIR}/openapi_data.cpp)
add_custom_command(
  OUTPUT ${_openapi_cpp}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/openapi.json -DOUT=${_openapi_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_openapi.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_openapi.cmake
  COMMENT "Embedding api/openapi.json"
  VERBATIM)

add_library(ptzcov_api STATIC
  src/server.cpp
  src/listener.cpp
  src/http_session.cpp
  src/websocket_session.cpp
  src/sessions.cpp
  src/router.cpp
  src/render_queue.cpp
  src/url.cpp
  src/auth.cpp
  src/static_files.cpp
  src/metrics.cpp
  src/errors.cpp
  ${_openapi_cpp})
# The installed dashboard's directory (kDefaultWebRoot) from the install prefix.
configure_file(cmake/install_dirs.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/ptzcov/api/install_dirs.hpp
               @ONLY)
target_include_directories(ptzcov_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             ${CMAKE_CURRENT_BINARY_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ptzcov_api
  PUBLIC ptzcov_daemon
  PRIVATE ptzcov_flags ptzcov_fields Boost::headers OpenSSL::SSL OpenSSL::Crypto nlohmann_json::nlohmann_json
          Threads::Threads)
ptzcov_beast_sources(src/server.cpp src/listener.cpp src/http_session.cpp src/websocket_session.cpp
                     src/sessions.cpp)
