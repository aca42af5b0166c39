# ptzcov_vision: snapshots to tags. Decoding with limits (JPEG by libjpeg, strict about corrupt
# data; PNG by OpenCV), AprilTag detection and pose (apriltag), localisation in the site frame
# through the calibration, fusion of sightings, and annotated snapshots (the tags outlined in the
# camera's colour).
# Depends on the calibration (ptzcov_camera), never on a driver or the daemon. Debian ships the
# library's matd_* (used by the pose) in apriltag-utils.
if(NOT TARGET apriltag::apriltag)
  find_package(apriltag REQUIRED)
  set_target_properties(apriltag::apriltag apriltag::apriltag-utils PROPERTIES IMPORTED_GLOBAL TRUE)
endif()
if(NOT TARGET JPEG::JPEG)
  find_package(JPEG REQUIRED)
  set_target_properties(JPEG::JPEG PROPERTIES IMPORTED_GLOBAL TRUE)
endif()
add_library(ptzcov_vision STATIC
  src/image.cpp
  src/strict_jpeg.cpp
  src/annotate.cpp
  src/families.cpp
  src/detector.cpp
  src/tag_pose.cpp
  src/localise.cpp
  src/fusion.cpp
  src/view.cpp
  src/tag_book.cpp
  src/scan_cells.cpp
  src/scan_site.cpp
  src/scan_plan.cpp)
target_include_directories(ptzcov_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ptzcov_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ptzcov_vision
  PUBLIC ptzcov_flags ptzcov_camera ptzcov_coverage Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE ptzcov_codecs apriltag::apriltag apriltag::apriltag-utils JPEG::JPEG Threads::Threads)
