# The camera interface every driver implements, and the calibration between native PTZ
# coordinates and the coverage model's (v, alpha), and the motion model simulated heads share.
add_library(ptzcov_camera
  src/status.cpp
  src/move_check.cpp
  src/printable.cpp
  src/calibration.cpp
  src/calibration_json.cpp
  src/calibration_fit.cpp
  src/calibration_spec.cpp
  src/fixed_camera.cpp
  src/motion.cpp
  src/settle.cpp
  src/snapshot_at_rest.cpp)
target_include_directories(ptzcov_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_camera PUBLIC ptzcov_flags ptzcov_fields Eigen3::Eigen nlohmann_json::nlohmann_json)

# The calibration in the coverage core's types (limits, a pose as a core camera): what the
# daemon's loop and the offline simulator share, so both model the same cameras. A target of
# its own so that the drivers, which need only the calibration, stay free of the core.
add_library(ptzcov_camera_model src/camera_model.cpp)
target_link_libraries(ptzcov_camera_model PUBLIC ptzcov_camera ptzcov_coverage PRIVATE ptzcov_flags)
