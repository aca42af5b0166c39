// ONVIF response bodies, element for element as the recorded cameras send them (tds/trt/tptz
// wrappers around tt: types), built with the soap library's writer.
#include "onvif_responses.hpp"

#include <charconv>
#include <ctime>

#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/wsse.hpp"
#include "ptzcov/soap/xml_writer.hpp"

namespace ptzcov::camsim::responses {

namespace {

using soap::XmlWriter;

void range(XmlWriter& w, const char* name, double lo, double hi) {
  w.open(name).leaf("tt:Min", number(lo)).leaf("tt:Max", number(hi)).close();
}

void space_2d(XmlWriter& w, const char* element, const std::string& uri, double xlo, double xhi,
              double ylo, double yhi) {
  w.open(element).leaf("tt:URI", uri);
  range(w, "tt:XRange", xlo, xhi);
  range(w, "tt:YRange", ylo, yhi);
  w.close();
}

void space_1d(XmlWriter& w, const char* element, const std::string& uri, double lo, double hi) {
  w.open(element).leaf("tt:URI", uri);
  range(w, "tt:XRange", lo, hi);
  w.close();
}

// The spaces the simulated head supports: absolute position (the scene's native ranges) and
// the generic speed spaces that AbsoluteMove's Speed uses.
void supported_spaces(XmlWriter& w, const SimCamera& cam) {
  const auto& c = cam.cal;
  space_2d(w, "tt:AbsolutePanTiltPositionSpace", cam.pan_tilt_space, c.pan.native_min,
           c.pan.native_max, c.tilt.native_min, c.tilt.native_max);
  space_1d(w, "tt:AbsoluteZoomPositionSpace", cam.zoom_space, c.zoom.native_min(),
           c.zoom.native_max());
  space_1d(w, "tt:PanTiltSpeedSpace",
           "http://www.onvif.org/ver10/tptz/PanTiltSpaces/GenericSpeedSpace", 0, 1);
  space_1d(w, "tt:ZoomSpeedSpace",
           "http://www.onvif.org/ver10/tptz/ZoomSpaces/ZoomGenericSpeedSpace", 0, 1);
}

void ptz_configuration(XmlWriter& w, const char* element, const SimCamera& cam) {
  w.open(element).attr("token", kPtzConfig);
  w.leaf("tt:Name", kPtzConfig).leaf("tt:UseCount", "1").leaf("tt:NodeToken", kNode);
  w.leaf("tt:DefaultAbsolutePantTiltPositionSpace", cam.pan_tilt_space);
  w.leaf("tt:DefaultAbsoluteZoomPositionSpace", cam.zoom_space);
  w.open("tt:DefaultPTZSpeed");
  w.open("tt:PanTilt")
      .attr("x", "1")
      .attr("y", "1")
      .attr("space", "http://www.onvif.org/ver10/tptz/PanTiltSpaces/GenericSpeedSpace")
      .close();
  w.open("tt:Zoom")
      .attr("x", "1")
      .attr("space", "http://www.onvif.org/ver10/tptz/ZoomSpaces/ZoomGenericSpeedSpace")
      .close();
  w.close();
  w.leaf("tt:DefaultPTZTimeout", "PT10S");
  w.open("tt:PanTiltLimits");
  space_2d(w, "tt:Range", cam.pan_tilt_space, cam.cal.pan.native_min, cam.cal.pan.native_max,
           cam.cal.tilt.native_min, cam.cal.tilt.native_max);
  w.close();
  w.open("tt:ZoomLimits");
  space_1d(w, "tt:Range", cam.zoom_space, cam.cal.zoom.native_min(), cam.cal.zoom.native_max());
  w.close();
  w.close();
}

void video_source_configuration(XmlWriter& w, const SimCamera& cam) {
  w.open("tt:VideoSourceConfiguration").attr("token", kVideoSourceConfig);
  w.leaf("tt:Name", kVideoSourceConfig)
      .leaf("tt:UseCount", "1")
      .leaf("tt:SourceToken", kVideoSource);
  w.open("tt:Bounds")
      .attr("x", "0")
      .attr("y", "0")
      .attr("width", std::to_string(cam.width))
      .attr("height", std::to_string(cam.height))
      .close();
  w.close();
}

void video_encoder_configuration(XmlWriter& w, const SimCamera& cam) {
  w.open("tt:VideoEncoderConfiguration").attr("token", kVideoEncoder);
  w.leaf("tt:Name", kVideoEncoder).leaf("tt:UseCount", "1").leaf("tt:Encoding", "JPEG");
  w.open("tt:Resolution")
      .leaf("tt:Width", std::to_string(cam.width))
      .leaf("tt:Height", std::to_string(cam.height))
      .close();
  w.leaf("tt:Quality", "8");
  w.open("tt:RateControl")
      .leaf("tt:FrameRateLimit", "5")
      .leaf("tt:EncodingInterval", "1")
      .leaf("tt:BitrateLimit", "4000")
      .close();
  w.open("tt:Multicast").open("tt:Address").leaf("tt:Type", "IPv4");
  w.leaf("tt:IPv4Address", "0.0.0.0").close();
  w.leaf("tt:Port", "0").leaf("tt:TTL", "0").leaf("tt:AutoStart", "false").close();
  w.leaf("tt:SessionTimeout", "PT60S");
  w.close();
}

}  // namespace

std::string number(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string system_date_and_time(std::chrono::system_clock::time_point camera_now) {
  const std::time_t t = std::chrono::system_clock::to_time_t(camera_now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  XmlWriter w;
  w.open("tds:GetSystemDateAndTimeResponse").open("tds:SystemDateAndTime");
  w.leaf("tt:DateTimeType", "Manual").leaf("tt:DaylightSavings", "false");
  w.open("tt:TimeZone").leaf("tt:TZ", "UTC0").close();
  w.open("tt:UTCDateTime");
  w.open("tt:Time")
      .leaf("tt:Hour", std::to_string(tm.tm_hour))
      .leaf("tt:Minute", std::to_string(tm.tm_min))
      .leaf("tt:Second", std::to_string(tm.tm_sec))
      .close();
  w.open("tt:Date")
      .leaf("tt:Year", std::to_string(tm.tm_year + 1900))
      .leaf("tt:Month", std::to_string(tm.tm_mon + 1))
      .leaf("tt:Day", std::to_string(tm.tm_mday))
      .close();
  w.close().close().close();
  return w.take();
}

std::string capabilities(const std::string& base_url) {
  XmlWriter w;
  w.open("tds:GetCapabilitiesResponse").open("tds:Capabilities");
  w.open("tt:Device").leaf("tt:XAddr", base_url + kDevicePath);
  w.open("tt:System")
      .leaf("tt:DiscoveryResolve", "false")
      .leaf("tt:DiscoveryBye", "false")
      .leaf("tt:RemoteDiscovery", "false")
      .leaf("tt:SystemBackup", "false")
      .leaf("tt:SystemLogging", "false")
      .leaf("tt:FirmwareUpgrade", "false");
  w.open("tt:SupportedVersions").leaf("tt:Major", "2").leaf("tt:Minor", "40").close();
  w.close();
  w.close();
  w.open("tt:Media").leaf("tt:XAddr", base_url + kMediaPath);
  w.open("tt:StreamingCapabilities")
      .leaf("tt:RTPMulticast", "false")
      .leaf("tt:RTP_TCP", "false")
      .leaf("tt:RTP_RTSP_TCP", "false")
      .close();
  w.close();
  w.open("tt:PTZ").leaf("tt:XAddr", base_url + kPtzPath).close();
  w.close().close();
  return w.take();
}

std::string services(const std::string& base_url, bool include_capability) {
  XmlWriter w;
  w.open("tds:GetServicesResponse");
  auto service = [&](std::string_view ns, const char* path, const char* minor,
                     const std::string& caps) {
    w.open("tds:Service").leaf("tds:Namespace", ns).leaf("tds:XAddr", base_url + path);
    if (include_capability && !caps.empty()) w.open("tds:Capabilities").raw(caps).close();
    w.open("tds:Version").leaf("tt:Major", "2").leaf("tt:Minor", minor).close();
    w.close();
  };
  service(soap::ns::kDevice, kDevicePath, "40", "");
  service(soap::ns::kMedia, kMediaPath, "40", "");
  service(soap::ns::kPtz, kPtzPath, "40", "");
  w.close();
  return w.take();
}

std::string device_information(const SimCamera& cam) {
  XmlWriter w;
  w.open("tds:GetDeviceInformationResponse")
      .leaf("tds:Manufacturer", cam.device.manufacturer)
      .leaf("tds:Model", cam.device.model)
      .leaf("tds:FirmwareVersion", cam.device.firmware)
      .leaf("tds:SerialNumber", cam.device.serial)
      .leaf("tds:HardwareId", cam.id)
      .close();
  return w.take();
}

std::string device_service_capabilities() {
  XmlWriter w;
  w.open("tds:GetServiceCapabilitiesResponse").open("tds:Capabilities");
  w.open("tds:Network").attr("ZeroConfiguration", "false").close();
  w.open("tds:Security")
      .attr("UsernameToken", "true")
      .attr("HttpDigest", "true")
      .attr("TLS1.2", "false")
      .close();
  w.open("tds:System").attr("DiscoveryBye", "false").attr("RemoteDiscovery", "false").close();
  w.close().close();
  return w.take();
}

std::string profiles(const SimCamera& cam, bool single) {
  XmlWriter w;
  w.open(single ? "trt:GetProfileResponse" : "trt:GetProfilesResponse");
  w.open(single ? "trt:Profile" : "trt:Profiles").attr("fixed", "true").attr("token", kProfile);
  w.leaf("tt:Name", kProfile);
  video_source_configuration(w, cam);
  video_encoder_configuration(w, cam);
  ptz_configuration(w, "tt:PTZConfiguration", cam);
  w.close().close();
  return w.take();
}

std::string video_sources(const SimCamera& cam) {
  XmlWriter w;
  w.open("trt:GetVideoSourcesResponse").open("trt:VideoSources").attr("token", kVideoSource);
  w.leaf("tt:Framerate", "5");
  w.open("tt:Resolution")
      .leaf("tt:Width", std::to_string(cam.width))
      .leaf("tt:Height", std::to_string(cam.height))
      .close();
  w.close().close();
  return w.take();
}

std::string snapshot_uri(const std::string& base_url) {
  XmlWriter w;
  w.open("trt:GetSnapshotUriResponse").open("trt:MediaUri");
  w.leaf("tt:Uri", base_url + kSnapshotPath + "?profile=" + kProfile);
  w.leaf("tt:InvalidAfterConnect", "false").leaf("tt:InvalidAfterReboot", "false");
  w.leaf("tt:Timeout", "PT0S");
  w.close().close();
  return w.take();
}

std::string ptz_configurations(const SimCamera& cam, bool single) {
  XmlWriter w;
  w.open(single ? "tptz:GetConfigurationResponse" : "tptz:GetConfigurationsResponse");
  ptz_configuration(w, "tptz:PTZConfiguration", cam);
  w.close();
  return w.take();
}

std::string ptz_configuration_options(const SimCamera& cam) {
  XmlWriter w;
  w.open("tptz:GetConfigurationOptionsResponse").open("tptz:PTZConfigurationOptions");
  w.open("tt:Spaces");
  supported_spaces(w, cam);
  w.close();
  w.open("tt:PTZTimeout").leaf("tt:Min", "PT0S").leaf("tt:Max", "PT60S").close();
  w.close().close();
  return w.take();
}

std::string ptz_nodes(const SimCamera& cam, bool single) {
  XmlWriter w;
  w.open(single ? "tptz:GetNodeResponse" : "tptz:GetNodesResponse");
  w.open(single ? "tptz:PTZNode" : "tptz:PTZNode")
      .attr("token", kNode)
      .attr("FixedHomePosition", "false");
  w.leaf("tt:Name", kNode);
  w.open("tt:SupportedPTZSpaces");
  supported_spaces(w, cam);
  w.close();
  w.leaf("tt:MaximumNumberOfPresets", "0").leaf("tt:HomeSupported", "false");
  w.close().close();
  return w.take();
}

std::string ptz_service_capabilities() {
  XmlWriter w;
  w.open("tptz:GetServiceCapabilitiesResponse").open("tptz:Capabilities");
  w.attr("EFlip", "false").attr("Reverse", "false").attr("GetCompatibleConfigurations", "false");
  w.attr("MoveStatus", "true").attr("StatusPosition", "true");
  w.close().close();
  return w.take();
}

std::string ptz_status(const SimCamera& cam, const std::optional<drivers::NativePose>& pose,
                       bool pan_tilt_moving, bool zoom_moving,
                       std::chrono::system_clock::time_point camera_now) {
  XmlWriter w;
  w.open("tptz:GetStatusResponse").open("tptz:PTZStatus");
  if (pose) {
    w.open("tt:Position");
    w.open("tt:PanTilt")
        .attr("space", cam.pan_tilt_space)
        .attr("x", number(pose->pan))
        .attr("y", number(pose->tilt))
        .close();
    w.open("tt:Zoom").attr("space", cam.zoom_space).attr("x", number(pose->zoom)).close();
    w.close();
  }
  w.open("tt:MoveStatus")
      .leaf("tt:PanTilt", pan_tilt_moving ? "MOVING" : "IDLE")
      .leaf("tt:Zoom", zoom_moving ? "MOVING" : "IDLE")
      .close();
  std::string utc = soap::format_utc(camera_now);
  w.leaf("tt:UtcTime", utc);
  w.close().close();
  return w.take();
}

}  // namespace ptzcov::camsim::responses
