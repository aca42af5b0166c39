// CameraLink on the fake driver: connect, refresh, offline backoff and rejoin, moves and the
// per-camera settle rule, the calibration cut to the advertised ranges. No processes, no sleeps
// longer than a poll: the fake moves on a stepping clock, the backoff is driven by `now`.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <numbers>

#include <nlohmann/json.hpp>

#include "log_capture.hpp"
#include "ptzcov/daemon/camera_link.hpp"
#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/fake/fake_camera.hpp"
#include "ptzcov/fake/fake_options.hpp"

namespace ptzcov {
namespace {

using drivers::Clock;
using fake::FakeCamera;

// One fake camera of the demo room's kind, and the link to it; `cam` is owned by the link.
struct Rig {
  explicit Rig(fake::Options options = {}, double step_s = 0.05) {
    config.id = "cam1";
    config.driver = "fake";
    config.calibration = drivers::calibration_from_json(nlohmann::json::parse(R"({
      "mount": {"yaw_deg": 0},
      "pan": {"native": [-1, 1], "angle_deg": [-180, 180]},
      "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
      "zoom": {"table": [[0, 14], [0.5, 3], [1, 1.25]]}})"),
                                                        {0.15, 1.0, 3.85}, "calibration");
    config.fake = std::move(options);
    loop.io_timeout_s = 1.0;
    loop.settle_poll_s = 0.001;
    loop.settle_timeout_s = 0.2;
    loop.retry_min_s = 1.0;
    loop.retry_max_s = 4.0;
    // The fake's time: `step_s` per call, plus whatever a test adds to `jump`.
    clock = [jump = jump, step = step_s, t = std::make_shared<std::atomic<double>>(0.0)] {
      return t->fetch_add(step) + jump->load();
    };
    link = std::make_unique<daemon::CameraLink>(config, [this](const daemon::CameraConfig& c) {
      auto made =
          std::make_unique<FakeCamera>(fake::resolve(c.fake, c.calibration, c.id, "fake"), clock);
      cam = made.get();
      return made;
    });
  }

  bool refresh(Clock::time_point now = Clock::now()) { return link->refresh(loop, now); }
  bool move(const drivers::MoveRequest& m) { return link->move_and_settle(m, loop, cancel); }
  std::int64_t reads() const { return cam->calls().reads; }

  daemon::CameraConfig config;
  daemon::LoopConfig loop;
  std::shared_ptr<std::atomic<double>> jump = std::make_shared<std::atomic<double>>(0.0);
  drivers::SimClock clock;
  FakeCamera* cam = nullptr;
  std::unique_ptr<daemon::CameraLink> link;
  std::atomic<bool> cancel{false};
};

drivers::MoveRequest to(double pan, double tilt, double zoom) {
  return {pan, tilt, zoom};
}

TEST(CameraLink, ConnectsOnceThenReads) {
  Rig rig;
  ASSERT_TRUE(rig.refresh()) << rig.link->last_error();
  ASSERT_TRUE(rig.refresh());
  EXPECT_TRUE(rig.link->online());
  EXPECT_EQ(rig.cam->calls().connects, 1);
  EXPECT_EQ(rig.reads(), 2);
  ASSERT_TRUE(rig.link->reading().has_value());
  EXPECT_DOUBLE_EQ(rig.link->reading()->pose.zoom, 0.5);  // the fake's default: mid-range
  EXPECT_EQ(rig.link->io_errors(), 0);
}

// Offline: no call before the retry time; the wait doubles from retry_min_s to retry_max_s; a
// camera that answers again is online at once and its backoff starts over.
TEST(CameraLink, OfflineBacksOffAndRejoins) {
  Rig rig;
  const auto t0 = Clock::now();
  const auto at = [t0](double s) {
    return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  ASSERT_TRUE(rig.refresh(at(0)));
  rig.cam->set_faults({.offline = true});
  EXPECT_FALSE(rig.refresh(at(0)));  // read fails: offline, retry at +1
  EXPECT_FALSE(rig.link->online());
  EXPECT_NE(rig.link->last_error().find("unreachable"), std::string::npos);
  const auto attempts = [&] { return rig.cam->calls().connects; };
  EXPECT_FALSE(rig.refresh(at(0.9)));
  EXPECT_EQ(attempts(), 1);  // not yet
  EXPECT_FALSE(rig.refresh(at(1.0)));
  EXPECT_EQ(attempts(), 2);  // next at +2
  EXPECT_FALSE(rig.refresh(at(2.9)));
  EXPECT_EQ(attempts(), 2);
  EXPECT_FALSE(rig.refresh(at(3.0)));
  EXPECT_EQ(attempts(), 3);  // next at +4 (retry_max_s)
  EXPECT_FALSE(rig.refresh(at(7.0)));
  EXPECT_EQ(attempts(), 4);  // still +4
  EXPECT_FALSE(rig.refresh(at(10.9)));
  EXPECT_EQ(attempts(), 4);
  EXPECT_EQ(rig.link->io_errors(), 4);

  rig.cam->set_faults({});
  ASSERT_TRUE(rig.refresh(at(11.0)));
  EXPECT_TRUE(rig.link->online());
  EXPECT_EQ(attempts(), 5);
  EXPECT_TRUE(rig.link->last_error().empty()) << rig.link->last_error();
  rig.cam->set_faults({.timeout = true});
  EXPECT_FALSE(rig.refresh(at(11.0)));
  rig.cam->set_faults({});
  EXPECT_TRUE(rig.refresh(at(12.0)));  // the backoff started over at retry_min_s
}

TEST(CameraLink, MoveAndSettleFollowsTheHeadToRest) {
  Rig rig;
  ASSERT_TRUE(rig.refresh());
  ASSERT_TRUE(rig.move(to(0.2, -0.25, 0.7))) << rig.link->last_error();
  EXPECT_TRUE(rig.link->last_error().empty()) << rig.link->last_error();
  ASSERT_TRUE(rig.link->reading().has_value());
  EXPECT_DOUBLE_EQ(rig.link->reading()->pose.pan, 0.2);
  EXPECT_DOUBLE_EQ(rig.link->reading()->pose.tilt, -0.25);
  EXPECT_DOUBLE_EQ(rig.link->reading()->pose.zoom, 0.7);
  EXPECT_FALSE(rig.link->reading()->moving);
  // Pan 0.2 at 0.5/s, 0.05 s of fake time per call: 8 reads to arrive, then stable ones.
  EXPECT_GE(rig.reads(), 1 + 8);
  EXPECT_LE(rig.reads(), 1 + 8 + 3);
}

TEST(CameraLink, FailedMoveTakesTheCameraOffline) {
  Rig rig;
  ASSERT_TRUE(rig.refresh());
  rig.cam->set_faults({.fail = {{fake::Operation::kMove, drivers::StatusCode::kSoapFault}}});
  EXPECT_FALSE(rig.move(to(0.2, -0.25, 0.7)));
  EXPECT_FALSE(rig.link->online());
  EXPECT_NE(rig.link->last_error().find("soap_fault"), std::string::npos);
}

TEST(CameraLink, CancelEndsTheSettleWait) {
  Rig rig;
  ASSERT_TRUE(rig.refresh());
  rig.cancel = true;
  const auto before = rig.reads();
  EXPECT_TRUE(rig.move(to(1.0, -1.0, 1.0)));
  EXPECT_LE(rig.reads() - before, 1);
}

// A camera whose MoveStatus stays MOVING: the first settle runs to settle_timeout_s and says so;
// after that its rest is judged by position alone, so it costs no more than a healthy camera.
TEST(CameraLink, StuckMoveStatusIsJudgedByPositionAfterTheFirstTimeout) {
  Rig rig;
  ASSERT_TRUE(rig.refresh());
  rig.cam->set_faults({.stuck_moving = true});
  EXPECT_TRUE(rig.move(to(0.0, 0.0, 0.5)));  // where it is: only MoveStatus keeps it "moving"
  EXPECT_TRUE(rig.link->online());
  EXPECT_NE(rig.link->last_error().find("still reports MOVING"), std::string::npos)
      << rig.link->last_error();
  EXPECT_TRUE(rig.link->move_status_stuck());
  EXPECT_FALSE(rig.link->unsettled());

  const auto before = rig.reads();
  EXPECT_TRUE(rig.move(to(0.2, 0.0, 0.5)));
  // 8 reads to arrive (as above), then two stable ones: no wait for the timeout.
  EXPECT_LE(rig.reads() - before, 9 + 2);
  EXPECT_DOUBLE_EQ(rig.link->reading()->pose.pan, 0.2);
  EXPECT_TRUE(rig.link->online());

  // It reports rest again: MoveStatus is trusted again, the problem is gone.
  rig.cam->set_faults({});
  ASSERT_TRUE(rig.refresh());
  EXPECT_FALSE(rig.link->move_status_stuck());
  EXPECT_TRUE(rig.link->last_error().empty()) << rig.link->last_error();
}

// A camera still moving at settle_timeout_s is not waited for again until it is seen at rest.
TEST(CameraLink, CameraStillMovingAtTheTimeoutIsNotWaitedForUntilSeenAtRest) {
  fake::Options slow;
  slow.speed.pan = 0.01;  // 5e-4 native per call: far above the settle tolerance, 2000 calls to go
  Rig rig(slow);
  ASSERT_TRUE(rig.refresh());
  EXPECT_TRUE(rig.move(to(1.0, 0.0, 0.5)));
  EXPECT_TRUE(rig.link->online());
  EXPECT_NE(rig.link->last_error().find("still changing"), std::string::npos)
      << rig.link->last_error();
  EXPECT_TRUE(rig.link->unsettled());

  auto before = rig.reads();
  EXPECT_TRUE(rig.move(to(0.9, 0.0, 0.5)));
  EXPECT_EQ(rig.reads(), before);  // sent, not waited for
  EXPECT_EQ(rig.cam->calls().moves, 2);

  rig.jump->store(1000.0);  // it arrives
  ASSERT_TRUE(rig.refresh());
  EXPECT_TRUE(rig.link->unsettled());  // not yet: the last read was far from here
  ASSERT_TRUE(rig.refresh());          // same position twice, not moving: at rest
  EXPECT_FALSE(rig.link->unsettled());
  EXPECT_TRUE(rig.link->last_error().empty()) << rig.link->last_error();
  before = rig.reads();
  EXPECT_TRUE(rig.move(to(0.9 - 5e-3, 0.0, 0.5)));  // waited for again: 10 calls to arrive
  EXPECT_GE(rig.reads() - before, 10);
  EXPECT_DOUBLE_EQ(rig.link->reading()->pose.pan, 0.9 - 5e-3);
}

// The calibration asks for pan -1..1, the camera advertises -0.5..0.5: targets are clamped into
// the overlap instead of being refused (which took the camera offline at every move).
TEST(CameraLink, TargetsOutsideTheAdvertisedRangeAreClampedNotRefused) {
  fake::Options narrow;
  narrow.ranges.pan = std::array{-0.5, 0.5};
  Rig rig(narrow);
  ASSERT_TRUE(rig.refresh());
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(rig.move(to(0.9, -0.5, 0.5))) << rig.link->last_error();
    EXPECT_TRUE(rig.refresh()) << rig.link->last_error();
  }
  EXPECT_TRUE(rig.link->online());
  EXPECT_EQ(rig.link->io_errors(), 0);
  EXPECT_EQ(rig.cam->calls().connects, 1);
  EXPECT_DOUBLE_EQ(rig.cam->position().pan, 0.5);
  // Reported, and the calibration the loop computes with is the camera's.
  ASSERT_EQ(rig.link->range_mismatches().size(), 1u);
  EXPECT_EQ(rig.link->range_mismatches()[0].rfind("pan: calibrated native -1..1 exceeds", 0), 0u);
  EXPECT_EQ(rig.link->last_error(), rig.link->range_mismatches()[0]);
  EXPECT_DOUBLE_EQ(rig.link->calibration().pan.angle_hi(), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(rig.link->config().calibration.pan.angle_hi(), std::numbers::pi);
}

// A new calibration (same device) is cut again; reported once however often it reconnects.
TEST(CameraLink, RangeMismatchIsLoggedOnceAndRefitOnANewCalibration) {
  fake::Options narrow;
  narrow.ranges.zoom = std::array{0.0, 0.5};
  Rig rig(narrow);
  test::LogCapture log;
  const auto t0 = Clock::now();
  ASSERT_TRUE(rig.refresh(t0));
  for (int k = 1; k <= 3; ++k) {  // drop and reconnect
    rig.cam->set_faults({.offline = true});
    EXPECT_FALSE(rig.refresh(t0 + std::chrono::seconds(10 * k)));
    rig.cam->set_faults({});
    ASSERT_TRUE(rig.refresh(t0 + std::chrono::seconds(10 * k + 5)));
  }
  EXPECT_EQ(rig.cam->calls().connects, 4);
  EXPECT_EQ(log.count(daemon::LogLevel::kWarning, "cam1: ", "zoom: calibrated native 0..1"), 1);

  daemon::CameraConfig smaller = rig.config;
  smaller.calibration.zoom.points = {{0.0, 0.2}, {0.5, 0.05}};
  ASSERT_TRUE(rig.link->same_connection(smaller));
  rig.link->update_config(smaller);
  EXPECT_TRUE(rig.link->range_mismatches().empty());
  EXPECT_DOUBLE_EQ(rig.link->calibration().zoom.native_max(), 0.5);
}

TEST(CameraLink, ADifferentFakeDeviceIsADifferentConnection) {
  Rig rig;
  daemon::CameraConfig other = rig.config;
  other.fake.speed.pan = 3.0;
  EXPECT_FALSE(rig.link->same_connection(other));
  other = rig.config;
  other.params.R = 9.0;
  EXPECT_TRUE(rig.link->same_connection(other));
}

}  // namespace
}  // namespace ptzcov
