// Settling by polling: position stability and MoveStatus, bounded by the caller's deadline.
#include "ptzcov/drivers/settle.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

namespace ptzcov::drivers {
namespace {

Status timed_out(bool stuck_moving, const std::string& detail) {
  Status s;
  s.code = StatusCode::kTimeout;
  s.message = stuck_moving ? "settle: position stable but the camera still reports MOVING"
                           : "settle: position still changing at the deadline";
  if (!detail.empty()) s.message += " (" + detail + ")";
  return s;
}

}  // namespace

double pose_change(const NativePose& a, const NativePose& b) noexcept {
  return std::max({std::abs(a.pan - b.pan), std::abs(a.tilt - b.tilt), std::abs(a.zoom - b.zoom)});
}

SettleResult settle(PtzCamera& camera, Deadline deadline, const SettleOptions& options,
                    const std::atomic<bool>* cancel) {
  SettleResult result;
  const auto poll = std::chrono::duration_cast<Clock::duration>(options.poll_interval);
  const auto read_timeout = std::chrono::duration_cast<Clock::duration>(options.read_timeout);
  int stable = 0;
  while (true) {
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
      result.cancelled = true;
      return result;
    }
    PtzReading r;
    ++result.polls;
    const Deadline read_by = std::min(deadline, Clock::now() + read_timeout);
    if (Status s = camera.read(r, read_by); !s.ok()) {
      // A poll cut short by the settle deadline is a settle timeout: the caller needs to know
      // whether the camera was still moving, not that the last read lost the race.
      if (s.code == StatusCode::kTimeout && result.have_reading && read_by == deadline) {
        result.status = timed_out(result.stuck_moving, s.message);
      } else {
        result.status = std::move(s);
      }
      return result;
    }
    const bool moving = options.trust_move_status && r.moving;
    if (result.have_reading) {
      const bool same = pose_change(r.pose, result.reading.pose) <= options.tolerance;
      stable = same ? stable + 1 : 0;
      result.stuck_moving = same && r.moving;
      if (stable >= options.stable_polls && !moving) {
        result.reading = r;
        return result;
      }
    }
    result.reading = r;
    result.have_reading = true;
    const auto next = Clock::now() + poll;
    if (next >= deadline) {
      result.status = timed_out(result.stuck_moving, {});
      return result;
    }
    std::this_thread::sleep_until(next);
  }
}

}  // namespace ptzcov::drivers
