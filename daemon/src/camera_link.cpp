// CameraLink: connection state with backoff, reads, moves, the per-camera settle rule, and the
// calibration cut to the advertised ranges.
#include "ptzcov/daemon/camera_link.hpp"

#include <algorithm>

#include "ptzcov/daemon/log.hpp"
#include "ptzcov/drivers/printable.hpp"
#include "ptzcov/drivers/settle.hpp"

namespace ptzcov::daemon {
namespace {

drivers::Deadline after(double seconds) {
  return drivers::Clock::now() + std::chrono::duration_cast<drivers::Clock::duration>(
                                     std::chrono::duration<double>(seconds));
}

std::string seconds_text(double s) {
  std::string t = std::to_string(s);
  t.erase(t.find_last_not_of('0') + 1);
  if (t.back() == '.') t.pop_back();
  return t;
}

}  // namespace

CameraLink::CameraLink(CameraConfig config, const CameraFactory& factory)
    : config_(std::move(config)), driver_(factory(config_)) {
  fit_.calibration = config_.calibration;
}

CameraLink::Announced CameraLink::take_transition() {
  Announced now = Announced::kNothing;
  if (online_) {
    now = Announced::kOnline;
  } else if (!last_error_.empty()) {
    now = Announced::kOffline;
  }
  if (now == Announced::kNothing || now == announced_) return Announced::kNothing;
  announced_ = now;
  return now;
}

void CameraLink::fail(const drivers::Status& status, const LoopConfig& loop,
                      drivers::Clock::time_point now) {
  online_ = false;
  connected_ = false;
  ++io_errors_;
  // The camera's words (a fault reason, a reason phrase) are bounded and escaped here, once, for
  // every place last_error goes: the state, the stream, the log.
  last_error_ =
      std::string(drivers::to_string(status.code)) + ": " + drivers::printable(status.message);
  backoff_s_ = backoff_s_ == 0.0 ? loop.retry_min_s : std::min(2.0 * backoff_s_, loop.retry_max_s);
  retry_at_ = now + std::chrono::duration_cast<drivers::Clock::duration>(
                        std::chrono::duration<double>(backoff_s_));
}

bool CameraLink::fit_ranges() {
  drivers::Calibration calibration = config_.calibration;
  if (config_.partial) {
    std::string error;
    auto resolved = drivers::resolve_calibration(*config_.partial, driver_->device_axes(),
                                                 driver_->ranges(), error);
    if (!resolved) {
      calibration_problem_ = "calibration." + error;
      return false;
    }
    calibration = std::move(*resolved);
  }
  calibration_problem_.clear();
  fit_ = drivers::fit_calibration(calibration, driver_->ranges());
  if (fit_.mismatches == logged_mismatches_) return true;
  for (const auto& m : fit_.mismatches) log_warning(config_.id + ": " + m);
  logged_mismatches_ = fit_.mismatches;
  return true;
}

std::string CameraLink::standing() const {
  if (!settle_problem_.empty()) return settle_problem_;
  std::string text;
  for (const auto& m : fit_.mismatches) text += (text.empty() ? "" : "; ") + m;
  return text;
}

bool CameraLink::refresh(const LoopConfig& loop, drivers::Clock::time_point now) {
  if (!connected_) {
    if (now < retry_at_) return false;
    if (const auto s = driver_->connect(after(loop.io_timeout_s)); !s.ok()) {
      fail(s, loop, now);
      return false;
    }
    if (!fit_ranges()) {
      // Connected, but the camera does not report what the config left to it: nothing to move
      // it by. Retried with the usual backoff (a firmware update or a reconfiguration mends it).
      drivers::Status s;
      s.code = drivers::StatusCode::kUnsupported;
      s.message = calibration_problem_;
      fail(s, loop, now);
      return false;
    }
    connected_ = true;
  }
  drivers::PtzReading r;
  if (const auto s = driver_->read(r, after(loop.io_timeout_s)); !s.ok()) {
    fail(s, loop, now);
    return false;
  }
  if (move_status_stuck_ && !r.moving) {
    move_status_stuck_ = false;
    log_info(config_.id + ": reports rest again; its MoveStatus is trusted again");
  }
  if (unsettled_ && (!r.moving || move_status_stuck_) && reading_ &&
      drivers::pose_change(reading_->pose, r.pose) <= kSettleTolerance) {
    unsettled_ = false;
    log_info(config_.id + ": at rest again; its moves are waited for again");
  }
  if (!move_status_stuck_ && !unsettled_) settle_problem_.clear();
  reading_ = r;
  online_ = true;
  backoff_s_ = 0.0;
  last_error_ = standing();
  return true;
}

bool CameraLink::same_connection(const CameraConfig& other) const {
  return config_.id == other.id && config_.driver == other.driver && config_.url == other.url &&
         config_.user == other.user && config_.password == other.password &&
         config_.profile == other.profile && config_.digest == other.digest &&
         config_.channel == other.channel && config_.basic_auth == other.basic_auth &&
         config_.fake == other.fake;
}

void CameraLink::update_config(CameraConfig config) {
  config_ = std::move(config);
  if (connected_) {
    if (!fit_ranges()) {
      // The new calibration leaves to the camera what it cannot report: reconnect to say so.
      connected_ = false;
      online_ = false;
      last_error_ = std::string(drivers::to_string(drivers::StatusCode::kUnsupported)) + ": " +
                    calibration_problem_;
    }
  } else {
    fit_.calibration = config_.calibration;
  }
}

bool CameraLink::move_and_settle(const drivers::MoveRequest& move, const LoopConfig& loop,
                                 const std::atomic<bool>& cancel) {
  const drivers::MoveRequest clamped = fit_.clamp(move);
  if (!clamped.pan && !clamped.tilt && !clamped.zoom) return true;  // no axis it can move
  if (const auto s = driver_->absolute_move(clamped, after(loop.io_timeout_s)); !s.ok()) {
    fail(s, loop, drivers::Clock::now());
    return false;
  }
  if (unsettled_) return true;  // not waited for until seen at rest (see the header)

  drivers::SettleOptions options;
  options.tolerance = kSettleTolerance;
  options.stable_polls = kStablePolls;
  options.poll_interval = std::chrono::duration<double>(loop.settle_poll_s);
  options.read_timeout = std::chrono::duration<double>(loop.io_timeout_s);
  options.trust_move_status = !move_status_stuck_;
  const drivers::SettleResult settled =
      drivers::settle(*driver_, after(loop.settle_timeout_s), options, &cancel);
  if (settled.have_reading) reading_ = settled.reading;
  if (settled.status.ok()) return true;  // at rest, or cancelled
  if (settled.status.code != drivers::StatusCode::kTimeout || !settled.have_reading) {
    fail(settled.status, loop, drivers::Clock::now());
    return false;
  }
  // Not at rest by the deadline: still online; the loop reads the pose it reached next iteration.
  const std::string what = "did not settle within " + seconds_text(loop.settle_timeout_s) +
                           " s: " + drivers::printable(settled.status.message);
  if (settled.stuck_moving) {
    move_status_stuck_ = true;
    settle_problem_ = what + "; its rest is judged by position alone until it reports rest";
  } else {
    unsettled_ = true;
    settle_problem_ = what + "; its moves are not waited for until it is seen at rest";
  }
  log_warning(config_.id + ": " + settle_problem_);
  last_error_ = settle_problem_;
  return true;
}

drivers::RestSnapshot CameraLink::snapshot_at_rest(const LoopConfig& loop) {
  if (!online_) {
    drivers::RestSnapshot r;
    r.status = {drivers::StatusCode::kUnreachable, "offline", {}, {}, 0};
    return r;
  }
  // Three calls: read, snapshot, read.
  drivers::RestSnapshot r = drivers::snapshot_at_rest(*driver_, after(3.0 * loop.io_timeout_s),
                                                      kSettleTolerance, !move_status_stuck_);
  if (!r.status.ok()) ++io_errors_;
  return r;
}

}  // namespace ptzcov::daemon
