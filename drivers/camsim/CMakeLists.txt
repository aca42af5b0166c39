# ptzcov_camsim: simulated ONVIF PTZ cameras (scene, rendering, SOAP service, Beast
# server). Beast lives only in src/server.cpp so the rest compiles quickly.
# Debian ships image_u8_* in apriltag-utils. apriltag's exported targets refuse a second
# find_package: find it once, make it global.
if(NOT TARGET apriltag::apriltag)
  find_package(apriltag REQUIRED)
  set_target_properties(apriltag::apriltag apriltag::apriltag-utils PROPERTIES IMPORTED_GLOBAL TRUE)
endif()
find_package(Boost 1.81 REQUIRED)
add_library(ptzcov_camsim STATIC
  src/scene.cpp
  src/render.cpp
  src/tag_set.cpp
  src/auth.cpp
  src/faults.cpp
  src/bad_snapshot.cpp
  src/soap_fault.cpp
  src/onvif_responses.cpp
  src/device.cpp
  src/device_vapix.cpp
  src/device_isapi.cpp
  src/ptzcovd_config.cpp
  src/server.cpp)
target_include_directories(ptzcov_camsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ptzcov_camsim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ptzcov_camsim
  PUBLIC ptzcov_flags ptzcov_camera ptzcov_soap ptzcov_scenario ${OpenCV_LIBS} nlohmann_json::nlohmann_json
         apriltag::apriltag apriltag::apriltag-utils
  PRIVATE ptzcov_codecs Boost::headers Threads::Threads)
ptzcov_beast_sources(src/server.cpp)
