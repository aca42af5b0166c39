// PtzCamera: one pan/tilt/zoom camera as the control loop sees it; every call has a deadline.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ptzcov/drivers/axis_map.hpp"

namespace ptzcov::drivers {

using Clock = std::chrono::steady_clock;
using Deadline = Clock::time_point;

// Distinct outcomes, because the loop reacts differently to each (retry, back off, report).
enum class StatusCode {
  kOk,
  kTimeout,          // no complete answer before the deadline
  kUnreachable,      // connection refused / reset / DNS
  kAuthFailed,       // credentials rejected in every mode tried
  kSoapFault,        // camera answered with a SOAP fault (see fault_* fields)
  kHttpError,        // non-2xx HTTP status without a SOAP fault body
  kBadResponse,      // body is not the SOAP/JPEG we asked for (HTML page, empty 200, garbage)
  kUnsupported,      // the camera lacks the capability (no PTZ service, axis missing)
  kInvalidArgument,  // the request itself is out of the advertised ranges
};

const char* to_string(StatusCode code) noexcept;

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;        // one line for logs and the API's last_error
  std::string fault_code;     // SOAP Code/Value, when code == kSoapFault
  std::string fault_subcode;  // SOAP Subcode/Value, when present
  int http_status = 0;        // last HTTP status seen, 0 when none

  bool ok() const noexcept { return code == StatusCode::kOk; }
  static Status Ok() { return {}; }
  static Status Failure(StatusCode code, std::string message, int http_status = 0) {
    Status s;
    s.code = code;
    s.message = std::move(message);
    s.http_status = http_status;
    return s;
  }
};

// Native PTZ coordinates exactly as the camera advertises them (generic space or degrees).
struct NativePose {
  double pan = 0.0;
  double tilt = 0.0;
  double zoom = 0.0;
};

struct PtzReading {
  NativePose pose;
  bool moving = false;  // any axis reported MOVING (case-insensitive), or position still changing
};

// Axes left empty are not moved.
struct MoveRequest {
  std::optional<double> pan;
  std::optional<double> tilt;
  std::optional<double> zoom;
};

struct Range {
  double min = 0.0;
  double max = 0.0;
  // The device's resolution in native units: it takes and reports multiples of it (ISAPI's
  // whole tenths of a degree, VAPIX's whole zoom steps); 0 is continuous.
  double step = 0.0;
  bool present() const noexcept { return max > min; }  // Min == Max means the axis is missing
};

struct PtzRanges {
  std::string pan_tilt_space;  // URI of the absolute pan/tilt space
  std::string zoom_space;      // URI of the absolute zoom space
  Range pan;
  Range tilt;
  Range zoom;
};

struct DeviceInfo {
  std::string manufacturer;
  std::string model;
  std::string firmware;
  std::string serial;
};

// What a camera's own protocol says its native units mean, for the vendor drivers that report
// angles: the pan and tilt maps in the mount frame (calibration.hpp's conventions) where the
// device reports degrees, and the full horizontal angle of view at the zoom's native ends where
// it reports them (VAPIX field angles). Empty members need the configuration's calibration.
struct DeviceAxes {
  std::optional<AxisMap> pan;
  std::optional<AxisMap> tilt;
  std::optional<double> hfov_deg_at_zoom_min;  // widest, at ranges().zoom.min
  std::optional<double> hfov_deg_at_zoom_max;  // narrowest, at ranges().zoom.max
  std::optional<double> image_aspect;          // width / height of the images, when known
};

class PtzCamera {
 public:
  virtual ~PtzCamera() = default;

  // Probe the camera: clock, auth mode, services, profiles, PTZ ranges. Safe to call again.
  virtual Status connect(Deadline deadline) = 0;
  virtual Status read(PtzReading& out, Deadline deadline) = 0;
  virtual Status absolute_move(const MoveRequest& move, Deadline deadline) = 0;
  virtual Status stop(Deadline deadline) = 0;
  // JPEG bytes (magic checked).
  virtual Status snapshot(std::vector<std::uint8_t>& jpeg, Deadline deadline) = 0;

  // Valid after a successful connect().
  virtual const DeviceInfo& device_info() const = 0;
  virtual const PtzRanges& ranges() const = 0;
  // Valid after a successful connect(); ONVIF's generic spaces say nothing about angles.
  virtual DeviceAxes device_axes() const { return {}; }
};

}  // namespace ptzcov::drivers
