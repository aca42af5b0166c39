// SOAP Body payloads for the ONVIF operations the driver sends (prefixes from build_envelope).
#pragma once

#include <string>
#include <string_view>

#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::onvif::requests {

std::string get_system_date_and_time();
std::string get_capabilities();
std::string get_services();
std::string get_device_information();
std::string get_profiles();
std::string get_configuration_options(std::string_view config_token);
std::string get_status(std::string_view profile_token);
// Writes PanTilt only if pan and tilt are both set, Zoom only if zoom is set.
std::string absolute_move(std::string_view profile_token, const drivers::MoveRequest& move,
                          const drivers::PtzRanges& ranges);
std::string stop(std::string_view profile_token);
std::string get_snapshot_uri(std::string_view profile_token);

}  // namespace ptzcov::onvif::requests
