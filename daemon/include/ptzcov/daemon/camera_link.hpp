// CameraLink: one configured camera as the loop sees it: its driver, online/offline state with
// retry backoff, the last reading and the last error. Every call is bounded by a deadline.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "ptzcov/daemon/camera_factory.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::daemon {

class CameraLink {
 public:
  // Settling (drivers::settle): at rest when no axis reports MOVING and the position changes by
  // at most kSettleTolerance (native units) over kStablePolls polls.
  static constexpr double kSettleTolerance = 1e-4;
  static constexpr int kStablePolls = 2;

  CameraLink(CameraConfig config, const CameraFactory& factory);

  const CameraConfig& config() const noexcept { return config_; }
  bool online() const noexcept { return online_; }
  const std::string& last_error() const noexcept { return last_error_; }
  const std::optional<drivers::PtzReading>& reading() const noexcept { return reading_; }
  std::int64_t io_errors() const noexcept { return io_errors_; }  // failed calls so far

  // Whether `other` reaches the same device the same way (a new calibration or sensing
  // override does not need a new connection).
  bool same_connection(const CameraConfig& other) const;
  void update_config(CameraConfig config);  // only when same_connection(config)

  // Reads the pose; an offline camera whose retry time has come is reconnected first. A
  // failure marks it offline and schedules the next retry (doubling from retry_min_s up to
  // retry_max_s). Returns whether the camera is online with a fresh reading.
  bool refresh(const LoopConfig& loop, drivers::Clock::time_point now);

  // Sends the move and polls until the camera is at rest, the settle deadline passes (it stays
  // online, last_error says so), or `cancel` is set (shutdown must not wait for a slow camera).
  // False when a call failed (the camera is then offline).
  bool move_and_settle(const drivers::MoveRequest& move, const LoopConfig& loop,
                       const std::atomic<bool>& cancel);

 private:
  void fail(const drivers::Status& status, const LoopConfig& loop, drivers::Clock::time_point now);

  CameraConfig config_;
  std::unique_ptr<drivers::PtzCamera> driver_;
  bool connected_ = false;
  bool online_ = false;
  std::string last_error_;
  std::optional<drivers::PtzReading> reading_;
  drivers::Clock::time_point retry_at_{};
  double backoff_s_ = 0.0;
  std::int64_t io_errors_ = 0;
};

}  // namespace ptzcov::daemon
