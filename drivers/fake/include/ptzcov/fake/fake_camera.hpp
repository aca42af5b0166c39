// FakeCamera: the "fake" driver, an in-process PTZ camera that moves like a camsim camera, with
// scriptable faults and an injectable clock, so the daemon runs (and is tested) without camera
// processes.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ptzcov/drivers/motion.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::fake {

enum class Operation { kConnect, kRead, kMove, kStop, kSnapshot };

// Misbehaviour, as the daemon would see it from a real camera through its driver. The head
// keeps moving whatever the faults: they only change what the calls answer.
struct Faults {
  bool offline = false;       // every call fails kUnreachable (and the connection is lost)
  bool timeout = false;       // every call fails kTimeout at once (no real waiting)
  bool stuck_moving = false;  // reads report MOVING on every axis, forever
  bool no_position = false;   // reads get a status without a position: kBadResponse
  // These operations fail with this code (e.g. kSoapFault for a jammed motor on kMove).
  std::map<Operation, drivers::StatusCode> fail;
  // Calls of this operation never return, whatever their deadline, until the faults change: the
  // one failure no deadline bounds (a driver bug, a wedged socket), which the watchdog is for.
  std::optional<Operation> hang;
};

// The name an operation has in messages and in the "fake" configuration block ("connect",
// "read", "move", "stop", "snapshot"), and back (nullopt for an unknown name).
const char* operation_name(Operation op);
std::optional<Operation> operation_named(std::string_view name);

// A fake device, every field resolved (see fake_options.hpp for the defaults).
struct Setup {
  drivers::PtzRanges ranges;  // advertised; an axis whose range is not present() is missing
  drivers::NativePose initial;
  drivers::Motion::Speeds speeds;  // native units per second
  drivers::DeviceInfo device;
  Faults faults;  // from the start
  // What a snapshot shows at the head's pose at that instant (moving or not), e.g. camsim's
  // render, so that in-process tests can run tag detection; empty: snapshots are kUnsupported.
  std::function<std::vector<std::uint8_t>(const drivers::NativePose&)> snapshot;
};

// Calls made so far, failed ones included.
struct CallCounts {
  std::int64_t connects = 0;
  std::int64_t reads = 0;
  std::int64_t moves = 0;
  std::int64_t stops = 0;
  std::int64_t snapshots = 0;
};

class FakeCamera final : public drivers::PtzCamera {
 public:
  explicit FakeCamera(Setup setup, drivers::SimClock clock = drivers::real_time_clock());

  drivers::Status connect(drivers::Deadline deadline) override;
  drivers::Status read(drivers::PtzReading& out, drivers::Deadline deadline) override;
  drivers::Status absolute_move(const drivers::MoveRequest& move,
                                drivers::Deadline deadline) override;
  drivers::Status stop(drivers::Deadline deadline) override;
  // Setup::snapshot at the current position, or kUnsupported without one.
  drivers::Status snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline deadline) override;
  const drivers::DeviceInfo& device_info() const override { return setup_.device; }
  const drivers::PtzRanges& ranges() const override { return setup_.ranges; }

  // Any thread; they take effect at the next call (and release a hung one). set_faults({}) is a
  // recovery.
  void set_faults(Faults faults);
  Faults faults() const;
  CallCounts calls() const;
  // Where the head really is now (whatever the faults say).
  drivers::NativePose position() const;

 private:
  // The fault answer for `op`, counted; ok when the call may proceed. `lock` holds mutex_ (a hang
  // waits on it).
  drivers::Status enter(Operation op, std::int64_t& counter, std::unique_lock<std::mutex>& lock);

  Setup setup_;
  drivers::SimClock now_;
  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable faults_changed_;
  drivers::Motion motion_;
  Faults faults_;
  CallCounts calls_;
  bool connected_ = false;
};

// A clock that advances by `step_s` seconds each time it is read, starting at 0: a FakeCamera
// on it moves a little at every call, so tests see motion without real waiting.
drivers::SimClock stepping_clock(double step_s);

}  // namespace ptzcov::fake
