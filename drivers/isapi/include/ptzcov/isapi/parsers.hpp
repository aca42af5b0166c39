// Parsers for the Hikvision ISAPI bodies the driver reads: pure functions over bytes, no I/O.
//
// Every parser accepts the Hikvision namespaces (ver20, ver10, isapi.org, std-cgi.org) and bodies
// without a namespace, ignores elements it does not use, and fails with a one-line reason naming
// the element when a value it uses is missing, not a number or out of its range. A body that is
// not XML (empty, an HTML page, truncated, above the size limit) fails with what it was instead.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/soap/xml.hpp"

namespace ptzcov::isapi {

// ISAPI's native units: azimuth and elevation in tenths of a degree, zoom ratio times ten.
inline constexpr double kTenthsPerTurn = 3600.0;
inline constexpr double kMaxElevation = 900.0;  // |elevation| in tenths: the horizon +- 90 deg
inline constexpr double kMaxZoom = 10000.0;     // 1000x: anything above is garbage
inline constexpr std::size_t kMaxBodyBytes = 1u << 20;

// <ResponseStatus>: the answer to every PUT, and the error body of any request (HTTP 200 or
// 4xx). statusCode 1 is OK; 2 device busy, 3 device error, 4 invalid operation, 5 invalid XML
// format, 6 invalid XML content, 7 reboot required (the ISAPI guide's list).
struct ResponseStatus {
  std::string request_url;
  int status_code = 0;
  std::string status_string;
  std::string sub_status_code;
  bool ok() const noexcept { return status_code == 1; }
  // "statusCode 4 (Invalid Operation, notSupport)"
  std::string describe() const;
};

// Absolute ranges of one PTZ channel in the device's own units; absent axes are not movable.
struct Capabilities {
  std::optional<drivers::Range> azimuth;    // tenths of a degree, e.g. 0..3600
  std::optional<drivers::Range> elevation;  // tenths of a degree, positive below the horizon
  std::optional<drivers::Range> zoom;       // zoom ratio x 10, e.g. 10..250
  std::string source;  // which element they came from ("AbsolutePanTiltPositionSpace", ...)
};

// One <PTZStatus>; an axis the body lacks is empty (the camera decides whether it must be there).
struct PtzStatus {
  std::optional<double> azimuth;  // tenths of a degree in [0, 3600): 3600 reads as 0
  std::optional<double> elevation;
  std::optional<double> zoom;
};

// Parses `body` as XML within kMaxBodyBytes; on failure an empty document and a reason that
// says what the body was ("an HTML page", "a body of 12 bytes") and what libxml2 said.
soap::Document parse_xml(std::string_view body, std::string& error);

// Whether `root` is a <ResponseStatus>, and if so its fields (false with a reason when a
// ResponseStatus lacks a numeric statusCode).
bool is_response_status(const soap::Element& root) noexcept;
bool parse_response_status(const soap::Element& root, ResponseStatus& out, std::string& error);

bool parse_device_info(const soap::Element& root, drivers::DeviceInfo& out, std::string& error);
// PTZChanelCap (Hikvision's spelling) or PTZChannelCap. Ranges come from
// AbsolutePanTiltPositionSpace/XRange,YRange and AbsoluteZoomPositionSpace/ZRange (Min/Max,
// either case), else from an <AbsoluteHigh> whose azimuth/elevation/absoluteZoom carry min/max
// (or opt="a,b,...") attributes. Other elements with such attributes (LFPositionCap) are not
// ranges of the absolute move and are ignored.
bool parse_capabilities(const soap::Element& root, Capabilities& out, std::string& error);
bool parse_status(const soap::Element& root, PtzStatus& out, std::string& error);

// Byte-level conveniences: parse_xml, then the element parser. A ResponseStatus where another
// document was expected fails with its describe() in the reason.
bool parse_device_info(std::string_view body, drivers::DeviceInfo& out, std::string& error);
bool parse_capabilities(std::string_view body, Capabilities& out, std::string& error);
bool parse_status(std::string_view body, PtzStatus& out, std::string& error);
bool parse_response_status(std::string_view body, ResponseStatus& out, std::string& error);

}  // namespace ptzcov::isapi
