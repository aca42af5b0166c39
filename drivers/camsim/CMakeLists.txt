# ptzcov_camsim: simulated ONVIF PTZ cameras (scene, motion, rendering, SOAP service, Beast
# server). Beast lives only in src/server.cpp so the rest compiles quickly.
# Debian ships image_u8_* in apriltag-utils. apriltag's exported targets refuse a second find_package: find it once, make it global.
if(NOT TARGET apriltag::apriltag)
  find_package(apriltag REQUIRED)
  set_target_properties(apriltag::apriltag apriltag::apriltag-utils PROPERTIES IMPORTED_GLOBAL TRUE)
endif()
find_package(Boost 1.81 REQUIRED)
add_library(ptzcov_camsim STATIC
  src/scene.cpp
  src/render.cpp)
target_include_directories(ptzcov_camsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_camsim
  PUBLIC ptzcov_flags ptzcov_camera ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PUBLIC apriltag::apriltag apriltag::apriltag-utils PRIVATE Threads::Threads)
target_include_directories(ptzcov_camsim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
