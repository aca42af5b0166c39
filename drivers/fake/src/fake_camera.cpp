// FakeCamera: the drivers' move check (drivers::check_move), then camsim's motion model in sim
// time.
#include "ptzcov/fake/fake_camera.hpp"

#include <atomic>
#include <cmath>
#include <memory>

#include "ptzcov/drivers/move_check.hpp"

namespace ptzcov::fake {
using drivers::Status;
using drivers::StatusCode;

namespace {

Status make(StatusCode code, std::string message) {
  Status s;
  s.code = code;
  s.message = std::move(message);
  return s;
}

constexpr std::pair<Operation, const char*> kOperations[] = {{Operation::kConnect, "connect"},
                                                             {Operation::kRead, "read"},
                                                             {Operation::kMove, "move"},
                                                             {Operation::kStop, "stop"},
                                                             {Operation::kSnapshot, "snapshot"}};

}  // namespace

const char* operation_name(Operation op) {
  for (const auto& [o, n] : kOperations)
    if (o == op) return n;
  return "call";
}

std::optional<Operation> operation_named(std::string_view name) {
  for (const auto& [o, n] : kOperations)
    if (name == n) return o;
  return std::nullopt;
}

FakeCamera::FakeCamera(Setup setup, drivers::SimClock clock)
    : setup_(std::move(setup)),
      now_(std::move(clock)),
      motion_(setup_.initial, setup_.speeds),
      faults_(setup_.faults) {}

Status FakeCamera::enter(Operation op, std::int64_t& counter, std::unique_lock<std::mutex>& lock) {
  ++counter;
  faults_changed_.wait(lock, [&] { return faults_.hang != op; });
  const std::string what = std::string("fake ") + operation_name(op) + ": ";
  if (faults_.offline) {
    connected_ = false;
    return make(StatusCode::kUnreachable, what + "connection refused (injected)");
  }
  if (faults_.timeout) return make(StatusCode::kTimeout, what + "no answer (injected)");
  if (const auto it = faults_.fail.find(op); it != faults_.fail.end()) {
    Status s = make(it->second, what + "injected " + drivers::to_string(it->second));
    if (it->second == StatusCode::kSoapFault) {
      s.fault_code = "env:Receiver";
      s.fault_subcode = "ter:Action";
    }
    return s;
  }
  if (op != Operation::kConnect && op != Operation::kSnapshot && !connected_) {
    return make(StatusCode::kUnsupported, what + "not connected");
  }
  return Status::Ok();
}

Status FakeCamera::connect(drivers::Deadline) {
  std::unique_lock lock(mutex_);
  connected_ = false;
  if (Status s = enter(Operation::kConnect, calls_.connects, lock); !s.ok()) return s;
  connected_ = true;
  return Status::Ok();
}

Status FakeCamera::read(drivers::PtzReading& out, drivers::Deadline) {
  std::unique_lock lock(mutex_);
  if (Status s = enter(Operation::kRead, calls_.reads, lock); !s.ok()) return s;
  if (faults_.no_position) {
    return make(StatusCode::kBadResponse, "fake read: the status holds no Position (injected)");
  }
  const double t = now_();
  out.pose = motion_.position(t);
  out.moving = faults_.stuck_moving || motion_.pan_tilt_moving(t) || motion_.zoom_moving(t);
  return Status::Ok();
}

Status FakeCamera::absolute_move(const drivers::MoveRequest& move, drivers::Deadline) {
  std::unique_lock lock(mutex_);
  if (Status s = enter(Operation::kMove, calls_.moves, lock); !s.ok()) return s;
  if (Status s = drivers::check_move(move, setup_.ranges, "fake move"); !s.ok()) return s;
  motion_.move_to(move, now_());
  return Status::Ok();
}

Status FakeCamera::stop(drivers::Deadline) {
  std::unique_lock lock(mutex_);
  if (Status s = enter(Operation::kStop, calls_.stops, lock); !s.ok()) return s;
  motion_.stop(now_(), true, true);
  return Status::Ok();
}

Status FakeCamera::snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline) {
  std::unique_lock lock(mutex_);
  if (Status s = enter(Operation::kSnapshot, calls_.snapshots, lock); !s.ok()) return s;
  if (!setup_.snapshot) {
    return make(StatusCode::kUnsupported, "fake snapshot: this fake camera renders no images");
  }
  const drivers::NativePose at = motion_.position(now_());
  lock.unlock();  // rendering takes a while; the head goes on moving meanwhile
  jpeg = setup_.snapshot(at);
  return Status::Ok();
}

void FakeCamera::set_faults(Faults faults) {
  {
    std::lock_guard lock(mutex_);
    faults_ = std::move(faults);
  }
  faults_changed_.notify_all();
}

Faults FakeCamera::faults() const {
  std::lock_guard lock(mutex_);
  return faults_;
}

CallCounts FakeCamera::calls() const {
  std::lock_guard lock(mutex_);
  return calls_;
}

drivers::NativePose FakeCamera::position() const {
  std::lock_guard lock(mutex_);
  return motion_.position(now_());
}

drivers::SimClock stepping_clock(double step_s) {
  // Shared by the copies std::function makes of the clock (one timeline), atomic so that
  // cameras on different threads may share it.
  auto t = std::make_shared<std::atomic<double>>(0.0);
  return [t, step_s] { return t->fetch_add(step_s); };
}

}  // namespace ptzcov::fake
