// IsapiCamera: a PtzCamera over Hikvision ISAPI (deviceInfo, PTZCtrl, Streaming picture).
//
// Native units are the device's own: pan = azimuth and tilt = elevation in tenths of a degree,
// zoom = absoluteZoom, the zoom ratio times ten (10 = 1x).
//
// Sign conventions (drivers/isapi/README.md gives the evidence):
// - Azimuth grows clockwise seen from above an upright head (a compass bearing): panning right
//   in the image raises it. The mount frame's pan is right-handed about +z (counter-clockwise
//   seen from above), so pan angle = -azimuth.
// - Elevation is positive BELOW the horizon (a ceiling dome looking straight down reads 900), so
//   tilt angle = -elevation.
// device_axes() gives exactly these maps, so an ISAPI camera needs a mount (position and yaw
// of azimuth 0) but no pan/tilt calibration. The pan range is advertised as 0..3600 whenever
// the camera advertises a full turn (Max >= 3590), so that the map's span is 360 degrees and
// the calibration wraps; a request for 3600 is sent as 0.
//
// ISAPI has no move status. `moving` is true when the position changed since the previous
// read (azimuth compared across the 3599/0 seam), or, for up to `move_timeout` after an
// absolute move, while the position is further than one tenth (one zoom step) from the target
// sent. After that the target is forgotten: the camera may have clamped or refused it silently.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/http/auth_client.hpp"
#include "ptzcov/http/log.hpp"
#include "ptzcov/http/url.hpp"
#include "ptzcov/isapi/parsers.hpp"

namespace ptzcov::isapi {

struct IsapiConfig {
  std::string url;  // base, http://host:port (a path prefix is kept, e.g. behind a proxy)
  std::string username, password;
  http::DigestRequirement digest = http::DigestRequirement::kAny;
  http::BasicPolicy basic = http::BasicPolicy::kRefuse;
  http::LogSink log;
  http::HttpLimits limits;
  int channel = 1;  // PTZ channel; the snapshot is its main stream, {channel}01
  std::chrono::milliseconds move_timeout{10000};
};

class IsapiCamera final : public drivers::PtzCamera {
 public:
  explicit IsapiCamera(IsapiConfig config);

  drivers::Status connect(drivers::Deadline deadline) override;
  drivers::Status read(drivers::PtzReading& out, drivers::Deadline deadline) override;
  drivers::Status absolute_move(const drivers::MoveRequest& move,
                                drivers::Deadline deadline) override;
  drivers::Status stop(drivers::Deadline deadline) override;
  drivers::Status snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline deadline) override;
  const drivers::DeviceInfo& device_info() const override { return device_; }
  const drivers::PtzRanges& ranges() const override { return ranges_; }
  drivers::DeviceAxes device_axes() const override;

  // For `ptzcov probe` and the daemon's status page.
  std::string auth_in_use() const { return client_.auth_in_use(); }  // "" before a challenge
  const std::string& snapshot_uri() const noexcept { return snapshot_uri_; }
  const Capabilities& capabilities() const noexcept { return caps_; }
  // The connect() step that failed last ("deviceInfo", "capabilities", "status"), empty after
  // success.
  const std::string& failed_step() const noexcept { return failed_step_; }

 private:
  http::Url path(const std::string& p) const;
  // GET/PUT with the ISAPI error mapping: a ResponseStatus body (HTTP 200 or 4xx) that is not
  // OK becomes a Status naming `what` and the camera's statusCode/subStatusCode.
  drivers::Status request(std::string_view what, const std::string& method, const std::string& p,
                          const std::string& body, http::HttpResponse& out,
                          drivers::Deadline deadline);
  drivers::Status put(std::string_view what, const std::string& p, const std::string& body,
                      drivers::Deadline deadline);
  drivers::Status bad(std::string_view what, const std::string& error) const;
  drivers::Status fail(std::string step, drivers::Status s);

  IsapiConfig config_;
  http::AuthClient client_;
  http::Url base_;
  std::string url_error_;
  std::string ptz_;  // "/ISAPI/PTZCtrl/channels/{n}"
  drivers::DeviceInfo device_;
  drivers::PtzRanges ranges_;
  Capabilities caps_;
  std::string snapshot_uri_;
  std::string failed_step_;
  bool connected_ = false;
  std::optional<drivers::NativePose> last_;    // previous reading, for `moving`
  std::optional<drivers::NativePose> target_;  // last absolute move sent (native, wrapped)
  drivers::Clock::time_point target_sent_{};
};

// Maps an ISAPI ResponseStatus that is not OK to a drivers::Status: notSupport and
// methodNotAllowed are kUnsupported, bad parameters or XML kInvalidArgument, the rest
// kHttpError. fault_code holds the statusCode, fault_subcode the subStatusCode.
drivers::Status status_from(const ResponseStatus& rs, std::string_view what, int http_status);

}  // namespace ptzcov::isapi
