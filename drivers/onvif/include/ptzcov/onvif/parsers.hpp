// Parsers for the ONVIF responses the driver uses; each takes the Body's first element.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/soap/xml.hpp"

namespace ptzcov::onvif {

// Service addresses as the camera advertises them (before rebasing onto the configured host).
struct ServiceAddresses {
  std::string device;
  std::string media;
  std::string ptz;
};

struct PtzConfigRef {
  std::string token;
  std::string node_token;
  std::string default_pan_tilt_space;  // DefaultAbsolutePantTiltPositionSpace (sic, the schema)
  std::string default_zoom_space;
};

struct Profile {
  std::string token;
  std::string name;
  std::optional<PtzConfigRef> ptz;
};

// Each returns false with a one-line reason naming the missing/invalid element.
bool parse_system_date_and_time(const soap::Element& r, std::chrono::system_clock::time_point& utc,
                                std::string& error);
bool parse_capabilities(const soap::Element& r, ServiceAddresses& out, std::string& error);
// Overrides what GetCapabilities said for the services it lists (GetServices is authoritative).
bool parse_services(const soap::Element& r, ServiceAddresses& out, std::string& error);
bool parse_device_information(const soap::Element& r, drivers::DeviceInfo& out, std::string& error);
bool parse_profiles(const soap::Element& r, std::vector<Profile>& out, std::string& error);
// Ranges of the absolute spaces, preferring the configuration's default spaces.
bool parse_configuration_options(const soap::Element& r, const PtzConfigRef& config,
                                 drivers::PtzRanges& out, std::string& error);
// Position and MoveStatus. A missing Position (or PanTilt, or Zoom) is an error for an axis
// `ranges` has; axes the camera does not have keep their value in `out`.
bool parse_ptz_status(const soap::Element& r, const drivers::PtzRanges& ranges,
                      drivers::PtzReading& out, std::string& error);
bool parse_snapshot_uri(const soap::Element& r, std::string& uri, std::string& error);

// The configured token if given (nullptr when absent), else the first profile with PTZ.
const Profile* pick_profile(const std::vector<Profile>& profiles, const std::string& wanted);

}  // namespace ptzcov::onvif
