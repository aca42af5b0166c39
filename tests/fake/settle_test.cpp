// drivers::settle() on the fake camera: rest needs both a still position and no MOVING, a stuck
// MoveStatus and a head still moving end in a timeout that says which, failures pass through.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include "ptzcov/drivers/settle.hpp"
#include "ptzcov/fake/fake_camera.hpp"

namespace ptzcov {
namespace {

using namespace std::chrono_literals;
using drivers::Clock;
using drivers::StatusCode;
using fake::FakeCamera;

fake::Setup setup(double pan_speed = 0.5) {
  fake::Setup s;
  s.ranges.pan = {-1.0, 1.0};
  s.ranges.tilt = {-1.0, 1.0};
  s.ranges.zoom = {0.0, 1.0};
  s.speeds = {pan_speed, 1.0, 1.0};
  return s;
}

drivers::SettleOptions fast() {
  drivers::SettleOptions o;
  o.poll_interval = 1ms;
  return o;
}

// 0.05 s of fake time per call: a move of pan 0.2 at 0.5/s takes 8 reads.
struct Rig {
  explicit Rig(double pan_speed = 0.5) : cam(setup(pan_speed), fake::stepping_clock(0.05)) {
    EXPECT_TRUE(cam.connect(drivers::Deadline::max()).ok());
  }
  void move_pan(double pan) {
    drivers::MoveRequest m;
    m.pan = pan;
    ASSERT_TRUE(cam.absolute_move(m, drivers::Deadline::max()).ok());
  }
  FakeCamera cam;
};

TEST(Settle, WaitsForAStillPositionWithNoAxisMoving) {
  Rig rig;
  rig.move_pan(0.2);
  const auto r = drivers::settle(rig.cam, Clock::now() + 10s, fast());
  ASSERT_TRUE(r.settled()) << r.status.message;
  EXPECT_DOUBLE_EQ(r.reading.pose.pan, 0.2);
  EXPECT_FALSE(r.reading.moving);
  // Arrived at the 8th or 9th read (the fake clock's sums round), then two polls in a row still.
  EXPECT_GE(r.polls, 8 + 2);
  EXPECT_LE(r.polls, 9 + 2);
  EXPECT_EQ(r.polls, rig.cam.calls().reads);
}

TEST(Settle, StableButStillMovingTimesOutSayingSo) {
  Rig rig;
  rig.cam.set_faults({.stuck_moving = true});
  const auto r = drivers::settle(rig.cam, Clock::now() + 50ms, fast());
  EXPECT_EQ(r.status.code, StatusCode::kTimeout);
  EXPECT_TRUE(r.stuck_moving);
  EXPECT_NE(r.status.message.find("still reports MOVING"), std::string::npos) << r.status.message;
  EXPECT_TRUE(r.have_reading);
  EXPECT_TRUE(r.reading.moving);

  drivers::SettleOptions position_only = fast();
  position_only.trust_move_status = false;
  rig.move_pan(0.2);
  const auto again = drivers::settle(rig.cam, Clock::now() + 10s, position_only);
  ASSERT_TRUE(again.settled()) << again.status.message;
  EXPECT_DOUBLE_EQ(again.reading.pose.pan, 0.2);
  EXPECT_LE(again.polls, 9 + 2);
}

TEST(Settle, StillMovingAtTheDeadlineTimesOutSayingSo) {
  Rig rig(0.01);  // 5e-4 per read, five times the tolerance: 2000 reads to go
  rig.move_pan(1.0);
  const auto r = drivers::settle(rig.cam, Clock::now() + 50ms, fast());
  EXPECT_EQ(r.status.code, StatusCode::kTimeout);
  EXPECT_FALSE(r.stuck_moving);
  EXPECT_NE(r.status.message.find("still changing"), std::string::npos) << r.status.message;
  EXPECT_GT(r.reading.pose.pan, 0.0);
  EXPECT_LT(r.reading.pose.pan, 1.0);
}

TEST(Settle, AFailedReadIsTheResult) {
  Rig rig;
  rig.move_pan(0.2);
  rig.cam.set_faults({.offline = true});
  const auto r = drivers::settle(rig.cam, Clock::now() + 10s, fast());
  EXPECT_EQ(r.status.code, StatusCode::kUnreachable);
  EXPECT_FALSE(r.have_reading);
  EXPECT_EQ(r.polls, 1);
}

TEST(Settle, CancelStopsBeforeTheNextRead) {
  Rig rig;
  rig.move_pan(0.2);
  const std::atomic<bool> cancel{true};
  const auto r = drivers::settle(rig.cam, Clock::now() + 10s, fast(), &cancel);
  EXPECT_TRUE(r.status.ok());
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.settled());
  EXPECT_EQ(r.polls, 0);
}

// A camera that answers the first poll, then lets the settle deadline cut its next read: a
// settle timeout (the caller learns the camera's state), not a failed camera.
class CutShortBySettleDeadline final : public drivers::PtzCamera {
 public:
  CutShortBySettleDeadline(FakeCamera& inner, drivers::Deadline settle_by)
      : inner_(inner), settle_by_(settle_by) {}
  drivers::Status connect(drivers::Deadline d) override { return inner_.connect(d); }
  drivers::Status read(drivers::PtzReading& out, drivers::Deadline d) override {
    if (++reads_ > 1 && d == settle_by_) {
      drivers::Status s;
      s.code = StatusCode::kTimeout;
      s.message = "no answer before the deadline";
      return s;
    }
    return inner_.read(out, d);
  }
  drivers::Status absolute_move(const drivers::MoveRequest& m, drivers::Deadline d) override {
    return inner_.absolute_move(m, d);
  }
  drivers::Status stop(drivers::Deadline d) override { return inner_.stop(d); }
  drivers::Status snapshot(std::vector<std::uint8_t>& j, drivers::Deadline d) override {
    return inner_.snapshot(j, d);
  }
  const drivers::DeviceInfo& device_info() const override { return inner_.device_info(); }
  const drivers::PtzRanges& ranges() const override { return inner_.ranges(); }

 private:
  FakeCamera& inner_;
  drivers::Deadline settle_by_;
  int reads_ = 0;
};

TEST(Settle, AReadCutShortByTheSettleDeadlineIsASettleTimeout) {
  Rig rig;
  rig.move_pan(0.2);
  const auto settle_by = Clock::now() + 10s;
  CutShortBySettleDeadline cam(rig.cam, settle_by);
  drivers::SettleOptions o = fast();
  o.read_timeout = 60s;  // so that every read's deadline is the settle deadline
  const auto r = drivers::settle(cam, settle_by, o);
  EXPECT_EQ(r.status.code, StatusCode::kTimeout);
  EXPECT_NE(r.status.message.find("settle: position still changing"), std::string::npos)
      << r.status.message;
  EXPECT_NE(r.status.message.find("no answer before the deadline"), std::string::npos);
  EXPECT_EQ(r.polls, 2);
}

}  // namespace
}  // namespace ptzcov
