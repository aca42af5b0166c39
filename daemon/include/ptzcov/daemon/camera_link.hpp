// CameraLink: one configured camera as the loop sees it: its driver, online/offline state with
// retry backoff, the last reading and the last error, its settling, and its calibration cut to
// the ranges the camera advertises. Every call is bounded by a deadline.
//
// Settling is per camera: the loop waits for every camera's move_and_settle concurrently, so the
// rule below bounds what one misbehaving camera costs the others.
// - At rest: no axis reports MOVING and the position changes by at most kSettleTolerance over
//   kStablePolls polls (drivers::settle). The wait ends at settle_timeout_s.
// - A camera that reaches settle_timeout_s with its position stable but MOVING still reported has
//   proved its MoveStatus stuck (move_status_stuck()): from then on its rest is judged by the
//   position alone, until a read shows it not MOVING again.
// - A camera that reaches settle_timeout_s with its position still changing is unsettled
//   (unsettled()): its moves are sent but not waited for, so the iteration goes on without it and
//   the next one reads where it got to, until a refresh sees it at rest (not MOVING, unless its
//   MoveStatus is stuck, and the same position as the previous read).
// Either way the camera stays online and last_error() says what happened; a timeout thus costs
// the loop one settle_timeout_s, not one per iteration.
//
// Calibration from the camera: a vendor camera's config may leave pan, tilt or zoom to what the
// camera reports (CameraConfig::partial); on connect it is completed from the driver's
// device_axes() and ranges(), and a camera that does not report what was left to it stays
// offline with the missing field named.
//
// Ranges: on connect, each axis of the calibration is cut to its overlap with the range the
// camera advertises (drivers::fit_calibration). calibration() is the cut one, the one the loop
// computes targets with, and moves are clamped into the overlap, so a calibration that asks for
// more than the camera allows is reported once (log and range_mismatches()) instead of failing
// every move and taking the camera offline again and again.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ptzcov/daemon/camera_factory.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/drivers/calibration_fit.hpp"
#include "ptzcov/drivers/camera_model.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/drivers/snapshot_at_rest.hpp"

namespace ptzcov::daemon {

class CameraLink {
 public:
  // Native units: a camera whose position changes by less than this between polls is still.
  static constexpr double kSettleTolerance = 1e-4;
  static constexpr int kStablePolls = 2;

  CameraLink(CameraConfig config, const CameraFactory& factory);

  const CameraConfig& config() const noexcept { return config_; }
  bool online() const noexcept { return online_; }
  // The last failure; while online, the standing problem (settling, ranges), else empty.
  const std::string& last_error() const noexcept { return last_error_; }
  const std::optional<drivers::PtzReading>& reading() const noexcept { return reading_; }
  std::int64_t io_errors() const noexcept { return io_errors_; }  // failed calls so far
  bool move_status_stuck() const noexcept { return move_status_stuck_; }
  bool unsettled() const noexcept { return unsettled_; }
  // The configured calibration, cut to the advertised ranges once connected.
  const drivers::Calibration& calibration() const noexcept { return fit_.calibration; }
  const std::vector<std::string>& range_mismatches() const noexcept { return fit_.mismatches; }
  // The axes it moves: those whose calibrated range overlaps an advertised one. The others are
  // pinned in the model where the camera is (drivers::model_camera).
  drivers::MovableAxes movable() const noexcept {
    return {fit_.pan.present(), fit_.tilt.present(), fit_.zoom.present()};
  }
  // Where a move to `pose` takes the camera (drivers::CalibrationFit::reachable).
  drivers::NativePose reachable(const drivers::NativePose& pose) const {
    return fit_.reachable(pose);
  }

  enum class Announced { kNothing, kOnline, kOffline };
  // The camera's online/offline transition since the previous call, once: kOnline when it is
  // online and was not last announced so, kOffline when it is offline for a reason (a failed
  // call) and was not last announced so, else kNothing. A new link starts with nothing
  // announced; a link kept across a reconfiguration keeps what it announced.
  Announced take_transition();

  // Whether `other` reaches the same device the same way (a new calibration or sensing
  // override does not need a new connection).
  bool same_connection(const CameraConfig& other) const;
  void update_config(CameraConfig config);  // only when same_connection(config)

  // Reads the pose; an offline camera whose retry time has come is reconnected first. A
  // failure marks it offline and schedules the next retry (doubling from retry_min_s up to
  // retry_max_s). Returns whether the camera is online with a fresh reading.
  bool refresh(const LoopConfig& loop, drivers::Clock::time_point now);

  // Sends the move (clamped into the advertised ranges) and waits for rest by the rule above, or
  // until `cancel` is set (shutdown must not wait for a slow camera). False when a call failed
  // (the camera is then offline).
  bool move_and_settle(const drivers::MoveRequest& move, const LoopConfig& loop,
                       const std::atomic<bool>& cancel);

  // A snapshot and the pose it was taken at (drivers::snapshot_at_rest), for tag detection, each
  // call under io_timeout_s. A failure counts as an I/O error but leaves the camera's status to
  // the next refresh: a camera that moves well but serves a bad image is still a camera.
  drivers::RestSnapshot snapshot_at_rest(const LoopConfig& loop);

 private:
  void fail(const drivers::Status& status, const LoopConfig& loop, drivers::Clock::time_point now);
  // After connect or a new calibration: completes a partial calibration from the camera's report
  // and cuts it to the advertised ranges. False (calibration_problem_ says why) when the camera
  // does not report what the configuration left to it.
  bool fit_ranges();
  std::string standing() const;  // last_error while online

  CameraConfig config_;
  std::unique_ptr<drivers::PtzCamera> driver_;
  drivers::CalibrationFit fit_;
  std::vector<std::string> logged_mismatches_;  // reported once, not at every reconnect
  bool connected_ = false;
  bool online_ = false;
  Announced announced_ = Announced::kNothing;
  std::string last_error_;
  std::string settle_problem_;  // why the camera is stuck or unsettled
  std::string calibration_problem_;
  bool move_status_stuck_ = false;
  bool unsettled_ = false;
  std::optional<drivers::PtzReading> reading_;
  drivers::Clock::time_point retry_at_{};
  double backoff_s_ = 0.0;
  std::int64_t io_errors_ = 0;
};

}  // namespace ptzcov::daemon
