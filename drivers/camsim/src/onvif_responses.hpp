// Bodies of the ONVIF responses the simulator serves, mirroring the recorded cameras' layout.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "ptzcov/camsim/scene.hpp"

namespace ptzcov::camsim::responses {

inline constexpr const char* kProfile = "Profile_1";
inline constexpr const char* kPtzConfig = "PTZConfig_1";
inline constexpr const char* kNode = "PTZNode_1";
inline constexpr const char* kVideoSource = "VideoSource_1";
inline constexpr const char* kVideoSourceConfig = "VideoSourceConfig_1";
inline constexpr const char* kVideoEncoder = "VideoEncoder_1";
inline constexpr const char* kDevicePath = "/onvif/device_service";
inline constexpr const char* kMediaPath = "/onvif/media_service";
inline constexpr const char* kPtzPath = "/onvif/ptz_service";
inline constexpr const char* kSnapshotPath = "/onvif/snapshot";

std::string number(double x);  // shortest text that reads back to the same double

std::string system_date_and_time(std::chrono::system_clock::time_point camera_now);
std::string capabilities(const std::string& base_url);
std::string services(const std::string& base_url, bool include_capability);
std::string device_information(const SimCamera& cam);
std::string device_service_capabilities();
std::string profiles(const SimCamera& cam, bool single);
std::string video_sources(const SimCamera& cam);
std::string snapshot_uri(const std::string& base_url);
std::string ptz_configurations(const SimCamera& cam, bool single);
std::string ptz_configuration_options(const SimCamera& cam);
std::string ptz_nodes(const SimCamera& cam, bool single);
std::string ptz_service_capabilities();
// No Position element when `pose` is empty (the no_position fault).
std::string ptz_status(const SimCamera& cam, const std::optional<drivers::NativePose>& pose,
                       bool pan_tilt_moving, bool zoom_moving,
                       std::chrono::system_clock::time_point camera_now);

}  // namespace ptzcov::camsim::responses
