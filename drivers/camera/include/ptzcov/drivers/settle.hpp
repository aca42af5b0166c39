// settle(): polls a camera after a move until it is at rest, the one settle algorithm of the
// project (the daemon's camera link and the tests use it).
#pragma once

#include <atomic>
#include <chrono>

#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

struct SettleOptions {
  // At rest: successive polls differ by at most `tolerance` (native units, every axis) for
  // `stable_polls` polls in a row and no axis reports MOVING. Cameras that report MoveStatus
  // wrongly are common, so by default neither signal is trusted alone.
  double tolerance = 1e-4;
  int stable_polls = 2;
  std::chrono::duration<double> poll_interval{0.1};
  // Each read's own deadline (never past the settle deadline).
  std::chrono::duration<double> read_timeout{3.0};
  // false: rest is judged by the position alone (for a camera whose MoveStatus is known to lie).
  bool trust_move_status = true;
};

struct SettleResult {
  // ok: at rest. kTimeout: not at rest by the deadline (stuck_moving says which way). Anything
  // else: a read failed, as the driver said.
  Status status;
  bool have_reading = false;
  PtzReading reading;         // the last successful read, when have_reading
  int polls = 0;              // reads attempted
  bool stuck_moving = false;  // at the deadline: position stable, MOVING still reported
  bool cancelled = false;     // `cancel` was set; status is ok, the camera may still move

  bool settled() const noexcept { return status.ok() && !cancelled; }
};

// Reads at once, then every poll_interval, until rest, `deadline`, a failed read or `cancel`.
SettleResult settle(PtzCamera& camera, Deadline deadline, const SettleOptions& options = {},
                    const std::atomic<bool>* cancel = nullptr);

// The largest per-axis difference between two poses.
double pose_change(const NativePose& a, const NativePose& b) noexcept;

}  // namespace ptzcov::drivers
