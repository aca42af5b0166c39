// VapixCamera: a PtzCamera over Axis VAPIX (param.cgi, ptz.cgi, jpg/image.cgi), HTTP Digest.
//
// Conventions (VAPIX PTZ, as the AXIS 2400 manual's example "camera=3&pan=45 moves the camera 45
// degrees to the right" and every Axis dome do it):
// - Native units are the device's own: pan and tilt in degrees, zoom 1 (wide) .. 9999 (tele).
// - VAPIX pan grows clockwise seen from above the camera, i.e. towards the image's right, which
//   is a LEFT-handed rotation about the mount's +z: our right-handed pan angle is -pan degrees.
//   Tilt is the elevation in degrees (0 level, -90 straight down on a ceiling dome): our tilt
//   angle is +tilt degrees. device_axes() gives these maps; camsim's VAPIX cameras follow them
//   (scene pan angle_deg = native negated), so they need no calibration.
// - Field angles: root.PTZ.Limit.L<n>.MaxFieldAngle / MinFieldAngle are tenths of a degree of the
//   full horizontal angle of view at zoom min / max (see parsers.hpp).
//
// VAPIX has no move status. read()'s `moving` rule, with the last absolute move's target T and
// time t_move, and the time t_change the position last changed (by more than kChangeEpsilon):
//   moving = the position changed since the previous read
//         || (a move is pending, some commanded axis is more than kArrivalTolerance from T, and
//             now - max(t_move, t_change) < config.stall_grace)
// so a position that stops updating for a poll or two mid-move (a known firmware quirk) is not
// taken for arrival, while a camera that stopped short of T is at rest stall_grace after its
// last change. stop() clears the pending move.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/http/auth_client.hpp"
#include "ptzcov/http/log.hpp"
#include "ptzcov/http/url.hpp"
#include "ptzcov/vapix/parsers.hpp"

namespace ptzcov::vapix {

struct VapixConfig {
  std::string url;  // base, http://host[:port]
  std::string username, password;
  http::DigestRequirement digest = http::DigestRequirement::kAny;
  http::BasicPolicy basic = http::BasicPolicy::kRefuse;
  http::LogSink log;
  http::HttpLimits limits;
  int camera = 1;  // VAPIX camera= index (multi-channel encoders)
  // See the header comment: how long an unchanged position still counts as moving while the
  // camera is away from the commanded target.
  std::chrono::duration<double> stall_grace{2.0};
};

class VapixCamera final : public drivers::PtzCamera {
 public:
  // Native units: pan/tilt within this of the target count as arrived (VAPIX prints 4 decimals,
  // mechanics settle to ~0.1 degree); zoom within 1 step.
  static constexpr double kArrivalToleranceDeg = 0.1;
  static constexpr double kArrivalToleranceZoom = 1.0;
  static constexpr double kChangeEpsilon = 1e-3;

  explicit VapixCamera(VapixConfig config);

  drivers::Status connect(drivers::Deadline deadline) override;
  drivers::Status read(drivers::PtzReading& out, drivers::Deadline deadline) override;
  drivers::Status absolute_move(const drivers::MoveRequest& move,
                                drivers::Deadline deadline) override;
  // ptz.cgi?camera=N&move=stop: listed by every PTZ driver's "Available commands" and accepted
  // by zoom-only units, unlike continuouspantiltmove=0,0 (refused where ContinuousPan=false).
  drivers::Status stop(drivers::Deadline deadline) override;
  drivers::Status snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline deadline) override;
  const drivers::DeviceInfo& device_info() const override { return params_.device; }
  const drivers::PtzRanges& ranges() const override { return ranges_; }
  drivers::DeviceAxes device_axes() const override;

  // For `ptzcov probe` and the status page.
  std::string auth_in_use() const { return client_.auth_in_use(); }  // "" before a challenge
  const std::string& snapshot_uri() const noexcept { return snapshot_uri_; }
  const PtzParams& params() const noexcept { return params_; }
  // The connect() step that failed last ("param.cgi", "query=position"), empty after success.
  const std::string& failed_step() const noexcept { return failed_step_; }

 private:
  drivers::Status fail(std::string step, drivers::Status s);
  drivers::Status get_text(std::string_view what, const std::string& target,
                           http::HttpResponse& out, drivers::Deadline deadline);
  drivers::Status list_params(drivers::Deadline deadline);
  drivers::Status query_position(drivers::NativePose& pose, drivers::Deadline deadline);
  std::string ptz_target(const std::string& query) const;

  VapixConfig config_;
  http::AuthClient client_;
  http::Url base_;
  std::string url_error_;
  PtzParams params_;
  drivers::PtzRanges ranges_;
  std::string snapshot_uri_;
  std::string failed_step_;
  bool connected_ = false;

  // The moving rule's memory.
  std::optional<drivers::NativePose> last_pose_;
  drivers::Clock::time_point last_change_{};
  std::optional<drivers::MoveRequest> target_;
  drivers::Clock::time_point move_time_{};
};

}  // namespace ptzcov::vapix
