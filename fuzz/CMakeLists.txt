# libFuzzer targets for the parsers that see untrusted bytes (camera replies, API requests). A
# project of its own, clang only (libFuzzer); built and run by scripts/fuzz.sh.
cmake_minimum_required(VERSION 3.25)
project(ptzcov_fuzz LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(_root ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The project's own sanitizer switch: ptzcov_flags then carries address,undefined to every
# library below, and the Beast glue compiles at -O0 (see cmake/Beast.cmake).
set(PTZCOV_SANITIZE address,undefined)
include(${_root}/cmake/Warnings.cmake)
include(${_root}/cmake/Beast.cmake)
find_package(LibXml2 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Boost 1.81 REQUIRED)

set(_san -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
         -fno-omit-frame-pointer)
# The camera-side parsers (SOAP/ONVIF and ISAPI), compiled here with coverage instrumentation.
# Only the Beast-free parts of the drivers are needed, so these targets build quickly.
add_library(fuzz_parsers STATIC
  ${_root}/drivers/soap/src/xml.cpp ${_root}/drivers/soap/src/xml_writer.cpp
  ${_root}/drivers/soap/src/crypto.cpp ${_root}/drivers/soap/src/wsse.cpp
  ${_root}/drivers/soap/src/http_digest.cpp ${_root}/drivers/soap/src/envelope.cpp
  ${_root}/drivers/onvif/src/parsers.cpp ${_root}/drivers/http/src/url.cpp
  ${_root}/drivers/vapix/src/parsers.cpp ${_root}/drivers/isapi/src/parsers.cpp)
target_include_directories(fuzz_parsers PUBLIC ${_root}/drivers/soap/include
                                               ${_root}/drivers/onvif/include
                                               ${_root}/drivers/isapi/include
                                               ${_root}/drivers/http/include
                                               ${_root}/drivers/vapix/include
                                               ${_root}/drivers/camera/include)
target_compile_options(fuzz_parsers PUBLIC ${_san})
target_link_libraries(fuzz_parsers PUBLIC ptzcov_flags LibXml2::LibXml2 OpenSSL::Crypto)

foreach(_target fuzz_soap_response fuzz_digest_challenge fuzz_vapix_response
                fuzz_isapi_response)
  add_executable(${_target} ${_target}.cpp)
  target_link_libraries(${_target} PRIVATE fuzz_parsers)
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# ---- the API request path: the project's own library targets, instrumented ---------------------
# Everything from here on (the daemon and what it links) gets libFuzzer's coverage hooks on top
# of ptzcov_flags' sanitizers. The libraries are the project's CMake targets, so the fuzzer
# follows their sources without a second list to keep up to date.
add_compile_options(-fsanitize=fuzzer-no-link)
foreach(_dir coverage fields scenario codecs render drivers/camera drivers/fake drivers/soap drivers/http
             drivers/onvif drivers/vapix drivers/isapi daemon vision)
  add_subdirectory(${_root}/${_dir} ${CMAKE_CURRENT_BINARY_DIR}/lib/${_dir})
endforeach()
# The router and what it calls, without the Beast session/listener/server sources (the slowest
# files in the tree, and the fuzzer calls the router directly as Beast's own fuzzers call parsers).
set(_openapi_cpp ${CMAKE_CURRENT_BINARY_DIR}/openapi_data.cpp)
add_custom_command(
  OUTPUT ${_openapi_cpp}
  COMMAND ${CMAKE_COMMAND} -DIN=${_root}/api/openapi.json -DOUT=${_openapi_cpp}
          -P ${_root}/api/cmake/embed_openapi.cmake
  DEPENDS ${_root}/api/openapi.json ${_root}/api/cmake/embed_openapi.cmake
  VERBATIM)
add_library(fuzz_api_router STATIC
  ${_root}/api/src/router.cpp ${_root}/api/src/url.cpp ${_root}/api/src/auth.cpp
  ${_root}/api/src/static_files.cpp ${_root}/api/src/metrics.cpp ${_root}/api/src/errors.cpp
  ${_root}/api/src/render_queue.cpp
  ${_openapi_cpp})
# api::ServerOptions (the server's defaults the fuzzer runs with) includes the generated install
# paths; the fuzzer serves its own web root, so any value does.
set(PTZCOV_INSTALL_FULL_WEBDIR ${CMAKE_CURRENT_BINARY_DIR}/no-web)
configure_file(${_root}/api/cmake/install_dirs.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/ptzcov/api/install_dirs.hpp @ONLY)
target_include_directories(fuzz_api_router PUBLIC ${_root}/api/src ${_root}/api/include
                                                  ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(fuzz_api_router PUBLIC ptzcov_daemon PRIVATE ptzcov_flags ptzcov_fields)

add_executable(fuzz_api_request fuzz_api_request.cpp)
target_link_libraries(fuzz_api_request PRIVATE fuzz_api_router ptzcov_flags Boost::headers)
target_link_options(fuzz_api_request PRIVATE -fsanitize=fuzzer)

# Snapshots: decoding, detection and localisation (the vision library, instrumented above).
add_executable(fuzz_snapshot_detect fuzz_snapshot_detect.cpp)
target_link_libraries(fuzz_snapshot_detect PRIVATE ptzcov_vision ptzcov_flags)
target_link_options(fuzz_snapshot_detect PRIVATE -fsanitize=fuzzer)
