// FakeCamera: camsim's motion on a stepping clock, the ONVIF driver's range checks, each fault
// and the recovery from it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "ptzcov/fake/fake_camera.hpp"

namespace ptzcov {
namespace {

using drivers::StatusCode;
using fake::FakeCamera;

constexpr drivers::Deadline kNoDeadline = drivers::Deadline::max();

fake::Setup setup() {
  fake::Setup s;
  s.ranges.pan = {-1.0, 1.0};
  s.ranges.tilt = {-1.0, 0.0};
  s.ranges.zoom = {0.0, 1.0};
  s.initial = {0.0, -0.5, 0.25};
  s.speeds = {0.5, 0.25, 1.0};
  s.device = {"ptzcov", "fake PTZ", "fake", "FAKE-cam1"};
  return s;
}

drivers::PtzReading read_ok(FakeCamera& cam) {
  drivers::PtzReading r;
  const auto s = cam.read(r, kNoDeadline);
  EXPECT_TRUE(s.ok()) << s.message;
  return r;
}

// Each clock read advances 0.1 s: the move is stamped at t = 0, the reads at 0.1, 0.2, ...
TEST(FakeCamera, MovesEachAxisAtItsSpeedOnTheInjectedClock) {
  FakeCamera cam(setup(), fake::stepping_clock(0.1));
  ASSERT_TRUE(cam.connect(kNoDeadline).ok());
  drivers::MoveRequest m;
  m.pan = 0.2;
  m.zoom = 0.45;
  ASSERT_TRUE(cam.absolute_move(m, kNoDeadline).ok());
  auto r = read_ok(cam);  // t = 0.1
  EXPECT_NEAR(r.pose.pan, 0.05, 1e-12);
  EXPECT_NEAR(r.pose.zoom, 0.35, 1e-12);
  EXPECT_DOUBLE_EQ(r.pose.tilt, -0.5);  // not asked to move
  EXPECT_TRUE(r.moving);
  r = read_ok(cam);  // t = 0.2: zoom has arrived, pan has not
  EXPECT_NEAR(r.pose.pan, 0.10, 1e-12);
  EXPECT_DOUBLE_EQ(r.pose.zoom, 0.45);
  EXPECT_TRUE(r.moving);
  for (int i = 0; i < 2; ++i) r = read_ok(cam);  // t = 0.4: pan arrives exactly
  EXPECT_DOUBLE_EQ(r.pose.pan, 0.2);
  EXPECT_FALSE(r.moving);
  EXPECT_EQ(cam.calls().reads, 4);
  EXPECT_EQ(cam.calls().moves, 1);
  EXPECT_EQ(cam.device_info().serial, "FAKE-cam1");
}

TEST(FakeCamera, StopHaltsWhereTheHeadIs) {
  FakeCamera cam(setup(), fake::stepping_clock(0.1));
  ASSERT_TRUE(cam.connect(kNoDeadline).ok());
  drivers::MoveRequest m;
  m.pan = 1.0;
  ASSERT_TRUE(cam.absolute_move(m, kNoDeadline).ok());  // t = 0
  ASSERT_TRUE(cam.stop(kNoDeadline).ok());              // t = 0.1: pan 0.05
  const auto r = read_ok(cam);
  EXPECT_NEAR(r.pose.pan, 0.05, 1e-12);
  EXPECT_FALSE(r.moving);
}

TEST(FakeCamera, RefusesWhatTheOnvifDriverRefuses) {
  fake::Setup s = setup();
  s.ranges.zoom = {0.0, 0.0};  // no zoom axis
  FakeCamera cam(s, fake::stepping_clock(0.1));
  drivers::PtzReading r;
  EXPECT_EQ(cam.read(r, kNoDeadline).code, StatusCode::kUnsupported);  // not connected yet
  ASSERT_TRUE(cam.connect(kNoDeadline).ok());
  drivers::MoveRequest m;
  m.pan = 1.5;
  auto st = cam.absolute_move(m, kNoDeadline);
  EXPECT_EQ(st.code, StatusCode::kInvalidArgument);
  EXPECT_NE(st.message.find("pan 1.5"), std::string::npos) << st.message;
  m.pan = 1.0 + 1e-10;  // within the slack of a value printed back
  EXPECT_TRUE(cam.absolute_move(m, kNoDeadline).ok());
  m.pan = std::nan("");
  EXPECT_EQ(cam.absolute_move(m, kNoDeadline).code, StatusCode::kInvalidArgument);
  m = {};
  m.zoom = 0.5;
  st = cam.absolute_move(m, kNoDeadline);
  EXPECT_EQ(st.code, StatusCode::kUnsupported);
  EXPECT_NE(st.message.find("no zoom axis"), std::string::npos) << st.message;
  std::vector<std::uint8_t> jpeg;
  EXPECT_EQ(cam.snapshot(jpeg, kNoDeadline).code, StatusCode::kUnsupported);
}

TEST(FakeCamera, EachFaultAndTheRecovery) {
  double t = 0.0;
  FakeCamera cam(setup(), [&t] { return t; });
  ASSERT_TRUE(cam.connect(kNoDeadline).ok());
  drivers::MoveRequest m;
  m.pan = 0.5;
  ASSERT_TRUE(cam.absolute_move(m, kNoDeadline).ok());
  drivers::PtzReading r;

  cam.set_faults({.offline = true});
  t = 5.0;
  EXPECT_EQ(cam.read(r, kNoDeadline).code, StatusCode::kUnreachable);
  EXPECT_EQ(cam.connect(kNoDeadline).code, StatusCode::kUnreachable);
  cam.set_faults({});
  EXPECT_EQ(cam.read(r, kNoDeadline).code, StatusCode::kUnsupported);  // the connection was lost
  ASSERT_TRUE(cam.connect(kNoDeadline).ok());
  EXPECT_DOUBLE_EQ(read_ok(cam).pose.pan, 0.5);  // the head went on moving meanwhile

  cam.set_faults({.timeout = true});
  EXPECT_EQ(cam.absolute_move(m, kNoDeadline).code, StatusCode::kTimeout);
  EXPECT_EQ(cam.stop(kNoDeadline).code, StatusCode::kTimeout);

  cam.set_faults({.stuck_moving = true});
  EXPECT_TRUE(read_ok(cam).moving);
  EXPECT_TRUE(read_ok(cam).moving);

  cam.set_faults({.no_position = true});
  const auto st = cam.read(r, kNoDeadline);
  EXPECT_EQ(st.code, StatusCode::kBadResponse);
  EXPECT_NE(st.message.find("no Position"), std::string::npos) << st.message;

  cam.set_faults({.fail = {{fake::Operation::kMove, StatusCode::kSoapFault}}});
  const auto jammed = cam.absolute_move(m, kNoDeadline);
  EXPECT_EQ(jammed.code, StatusCode::kSoapFault);
  EXPECT_FALSE(jammed.fault_code.empty());
  EXPECT_FALSE(read_ok(cam).moving);  // only moves were faulted

  cam.set_faults({});
  m.pan = -0.5;
  EXPECT_TRUE(cam.absolute_move(m, kNoDeadline).ok());
  EXPECT_TRUE(read_ok(cam).moving);
  const auto calls = cam.calls();
  EXPECT_EQ(calls.connects, 3);
  EXPECT_EQ(calls.moves, 4);
}

// A hung operation ignores its deadline and every other call stays answerable meanwhile (the
// hang holds no lock); changing the faults releases it.
TEST(FakeCamera, AHungCallIgnoresItsDeadlineUntilTheFaultsChange) {
  fake::Setup s = setup();
  s.faults.hang = fake::Operation::kRead;
  FakeCamera cam(s, fake::stepping_clock(0.1));
  ASSERT_TRUE(cam.connect(kNoDeadline).ok());
  std::atomic<bool> returned{false};
  drivers::Status status;
  std::thread reader([&] {
    drivers::PtzReading r;
    status = cam.read(r, drivers::Clock::now() + std::chrono::milliseconds(10));
    returned = true;
  });
  while (cam.calls().reads == 0) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // ten times its deadline
  EXPECT_FALSE(returned.load());
  drivers::MoveRequest m;
  m.pan = 0.5;
  EXPECT_TRUE(cam.absolute_move(m, kNoDeadline).ok());
  EXPECT_EQ(cam.faults().hang, fake::Operation::kRead);
  cam.set_faults({});
  reader.join();
  EXPECT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(cam.calls().reads, 1);
}

TEST(FakeCamera, SteppingClockIsOneTimelineForItsCopies) {
  auto a = fake::stepping_clock(0.5);
  auto b = a;
  EXPECT_DOUBLE_EQ(a(), 0.0);
  EXPECT_DOUBLE_EQ(b(), 0.5);
  EXPECT_DOUBLE_EQ(a(), 1.0);
}

}  // namespace
}  // namespace ptzcov
