# The camera interface every driver implements, and the calibration between native PTZ
# coordinates and the coverage model's (v, alpha), and the motion model simulated heads share.
add_library(ptzcov_camera
  src/status.cpp
  src/calibration.cpp
  src/calibration_json.cpp
  src/calibration_fit.cpp
  src/motion.cpp
  src/settle.cpp)
target_include_directories(ptzcov_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_camera PUBLIC ptzcov_flags Eigen3::Eigen nlohmann_json::nlohmann_json)
