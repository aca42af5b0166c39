# libFuzzer targets for the parsers that see untrusted camera bytes. A project of its own,
# clang only (libFuzzer); built and run by scripts/fuzz.sh.
cmake_minimum_required(VERSION 3.25)
project(ptzcov_fuzz LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(_root ${CMAKE_CURRENT_SOURCE_DIR}/..)
include(${_root}/cmake/Warnings.cmake)
find_package(LibXml2 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

set(_san -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
         -fno-omit-frame-pointer)
# The code under test, compiled with coverage instrumentation (not the project's libraries,
# which are built without it). Only the Beast-free parts of the driver are needed.
add_library(fuzz_parsers STATIC
  ${_root}/drivers/soap/src/xml.cpp ${_root}/drivers/soap/src/xml_writer.cpp
  ${_root}/drivers/soap/src/crypto.cpp ${_root}/drivers/soap/src/wsse.cpp
  ${_root}/drivers/soap/src/http_digest.cpp ${_root}/drivers/soap/src/envelope.cpp
  ${_root}/drivers/onvif/src/parsers.cpp ${_root}/drivers/onvif/src/url.cpp)
target_include_directories(fuzz_parsers PUBLIC ${_root}/drivers/soap/include
                                               ${_root}/drivers/onvif/include
                                               ${_root}/drivers/camera/include)
target_compile_options(fuzz_parsers PUBLIC ${_san})
target_link_libraries(fuzz_parsers PUBLIC ptzcov_flags LibXml2::LibXml2 OpenSSL::Crypto)

foreach(_target fuzz_soap_response fuzz_digest_challenge)
  add_executable(${_target} ${_target}.cpp)
  target_link_libraries(${_target} PRIVATE fuzz_parsers)
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
