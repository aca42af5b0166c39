#include "ptzcov/daemon/camera_link.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

namespace ptzcov::daemon {
namespace {

drivers::Deadline after(double seconds) {
  return drivers::Clock::now() + std::chrono::duration_cast<drivers::Clock::duration>(
                                     std::chrono::duration<double>(seconds));
}

double pose_change(const drivers::NativePose& a, const drivers::NativePose& b) {
  return std::max({std::abs(a.pan - b.pan), std::abs(a.tilt - b.tilt), std::abs(a.zoom - b.zoom)});
}

}  // namespace

CameraLink::CameraLink(CameraConfig config, const CameraFactory& factory)
    : config_(std::move(config)), driver_(factory(config_)) {}

void CameraLink::fail(const drivers::Status& status, const LoopConfig& loop,
                      drivers::Clock::time_point now) {
  online_ = false;
  connected_ = false;
  ++io_errors_;
  last_error_ = std::string(drivers::to_string(status.code)) + ": " + status.message;
  backoff_s_ = backoff_s_ == 0.0 ? loop.retry_min_s : std::min(2.0 * backoff_s_, loop.retry_max_s);
  retry_at_ = now + std::chrono::duration_cast<drivers::Clock::duration>(
                        std::chrono::duration<double>(backoff_s_));
}

bool CameraLink::refresh(const LoopConfig& loop, drivers::Clock::time_point now) {
  if (!connected_) {
    if (now < retry_at_) return false;
    if (const auto s = driver_->connect(after(loop.io_timeout_s)); !s.ok()) {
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
  reading_ = r;
  online_ = true;
  backoff_s_ = 0.0;
  last_error_.clear();
  return true;
}

bool CameraLink::same_connection(const CameraConfig& other) const {
  return config_.id == other.id && config_.driver == other.driver && config_.url == other.url &&
         config_.user == other.user && config_.password == other.password &&
         config_.profile == other.profile && config_.fake == other.fake;
}

void CameraLink::update_config(CameraConfig config) {
  config_ = std::move(config);
}

bool CameraLink::move_and_settle(const drivers::MoveRequest& move, const LoopConfig& loop,
                                 const std::atomic<bool>& cancel) {
  const auto now = drivers::Clock::now();
  if (const auto s = driver_->absolute_move(move, after(loop.io_timeout_s)); !s.ok()) {
    fail(s, loop, now);
    return false;
  }
  // Settled when nothing reports MOVING and the position stopped changing: cameras that
  // report MoveStatus wrongly are common, so neither signal is trusted alone.
  const drivers::Deadline settle_by = after(loop.settle_timeout_s);
  std::optional<drivers::NativePose> previous;
  while (drivers::Clock::now() < settle_by) {
    std::this_thread::sleep_for(std::chrono::duration<double>(loop.settle_poll_s));
    if (cancel.load(std::memory_order_relaxed)) return true;
    drivers::PtzReading r;
    if (const auto s = driver_->read(r, std::min(settle_by, after(loop.io_timeout_s))); !s.ok()) {
      fail(s, loop, drivers::Clock::now());
      return false;
    }
    reading_ = r;
    const bool still = previous && pose_change(*previous, r.pose) <= 1e-6;
    if (!r.moving && still) return true;
    previous = r.pose;
  }
  last_error_ = "did not settle within " + std::to_string(loop.settle_timeout_s) + " s";
  return true;  // still online: the loop reads the pose it reached next iteration
}

}  // namespace ptzcov::daemon
