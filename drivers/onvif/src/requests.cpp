// Request bodies; values are escaped by XmlWriter, numbers printed round-trippably.
#include "ptzcov/onvif/requests.hpp"

#include <charconv>

#include "ptzcov/soap/xml_writer.hpp"

namespace ptzcov::onvif::requests {
namespace {

std::string num(double v) {
  char buf[32];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : "0";
}

std::string with_token(std::string_view op, std::string_view element, std::string_view token) {
  soap::XmlWriter w;
  w.open(op).leaf(element, token).close();
  return w.take();
}

}  // namespace

std::string get_system_date_and_time() {
  return "<tds:GetSystemDateAndTime/>";
}
std::string get_capabilities() {
  return "<tds:GetCapabilities><tds:Category>All</tds:Category></tds:GetCapabilities>";
}
std::string get_services() {
  return "<tds:GetServices><tds:IncludeCapability>false</tds:IncludeCapability></tds:GetServices>";
}
std::string get_device_information() {
  return "<tds:GetDeviceInformation/>";
}
std::string get_profiles() {
  return "<trt:GetProfiles/>";
}

std::string get_configuration_options(std::string_view config_token) {
  return with_token("tptz:GetConfigurationOptions", "tptz:ConfigurationToken", config_token);
}

std::string get_status(std::string_view profile_token) {
  return with_token("tptz:GetStatus", "tptz:ProfileToken", profile_token);
}

std::string absolute_move(std::string_view profile_token, const drivers::MoveRequest& move,
                          const drivers::PtzRanges& ranges) {
  soap::XmlWriter w;
  w.open("tptz:AbsoluteMove").leaf("tptz:ProfileToken", profile_token).open("tptz:Position");
  if (move.pan && move.tilt) {
    w.open("tt:PanTilt").attr("x", num(*move.pan)).attr("y", num(*move.tilt));
    if (!ranges.pan_tilt_space.empty()) w.attr("space", ranges.pan_tilt_space);
    w.close();
  }
  if (move.zoom) {
    w.open("tt:Zoom").attr("x", num(*move.zoom));
    if (!ranges.zoom_space.empty()) w.attr("space", ranges.zoom_space);
    w.close();
  }
  w.close().close();
  return w.take();
}

std::string stop(std::string_view profile_token) {
  soap::XmlWriter w;
  w.open("tptz:Stop").leaf("tptz:ProfileToken", profile_token);
  w.leaf("tptz:PanTilt", "true").leaf("tptz:Zoom", "true").close();
  return w.take();
}

std::string get_snapshot_uri(std::string_view profile_token) {
  return with_token("trt:GetSnapshotUri", "trt:ProfileToken", profile_token);
}

}  // namespace ptzcov::onvif::requests
