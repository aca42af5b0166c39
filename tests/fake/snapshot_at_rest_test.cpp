// drivers::snapshot_at_rest() on the fake camera: the image's pose is known only when the head
// was at rest, at one pose, on both sides of it; failures pass through.
#include <gtest/gtest.h>

#include <cstring>

#include "ptzcov/drivers/snapshot_at_rest.hpp"
#include "ptzcov/fake/fake_camera.hpp"

namespace ptzcov {
namespace {

using drivers::Deadline;
using drivers::StatusCode;

// The "image" is the pose it was taken at, so a test can tell which instant it shows.
std::vector<std::uint8_t> pose_bytes(const drivers::NativePose& p) {
  std::vector<std::uint8_t> b(3 * sizeof(double));
  const double v[3] = {p.pan, p.tilt, p.zoom};
  std::memcpy(b.data(), v, sizeof v);
  return b;
}

fake::Setup setup(bool with_snapshot = true) {
  fake::Setup s;
  s.ranges.pan = {-1.0, 1.0};
  s.ranges.tilt = {-1.0, 1.0};
  s.ranges.zoom = {0.0, 1.0};
  s.initial = {0.1, -0.2, 0.3};
  s.speeds = {0.5, 0.5, 0.5};
  if (with_snapshot) s.snapshot = pose_bytes;
  return s;
}

struct Rig {
  explicit Rig(fake::Setup s = setup()) : cam(std::move(s), fake::stepping_clock(0.05)) {
    EXPECT_TRUE(cam.connect(Deadline::max()).ok());
  }
  void move_pan(double pan) {
    drivers::MoveRequest m;
    m.pan = pan;
    ASSERT_TRUE(cam.absolute_move(m, Deadline::max()).ok());
  }
  fake::FakeCamera cam;
};

TEST(SnapshotAtRest, AStillCameraGivesTheImageAndThePoseOnBothSidesOfIt) {
  Rig rig;
  const auto r = drivers::snapshot_at_rest(rig.cam, Deadline::max());
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_TRUE(r.at_rest) << r.not_at_rest;
  EXPECT_EQ(r.pose.pan, 0.1);
  EXPECT_EQ(r.pose.tilt, -0.2);
  EXPECT_EQ(r.jpeg, pose_bytes({0.1, -0.2, 0.3}));
  EXPECT_EQ(rig.cam.calls().reads, 2);
  EXPECT_EQ(rig.cam.calls().snapshots, 1);
}

TEST(SnapshotAtRest, AMovingHeadGivesNoPose) {
  Rig rig;
  rig.move_pan(0.9);
  const auto r = drivers::snapshot_at_rest(rig.cam, Deadline::max());
  ASSERT_TRUE(r.status.ok());
  EXPECT_FALSE(r.at_rest);
  EXPECT_EQ(r.not_at_rest, "moving before the snapshot");
  EXPECT_EQ(rig.cam.calls().snapshots, 0);  // not even taken
}

TEST(SnapshotAtRest, APositionChangingAcrossTheImageGivesNoPoseWhenMoveStatusIsNotTrusted) {
  Rig rig;
  rig.move_pan(0.9);
  const auto r = drivers::snapshot_at_rest(rig.cam, Deadline::max(), 1e-4, false);
  ASSERT_TRUE(r.status.ok());
  EXPECT_FALSE(r.at_rest);
  EXPECT_NE(r.not_at_rest.find("during the snapshot"), std::string::npos) << r.not_at_rest;
}

TEST(SnapshotAtRest, AStuckMoveStatusIsAtRestOnlyWhenNotTrusted) {
  fake::Setup s = setup();
  s.faults.stuck_moving = true;
  Rig rig(s);
  EXPECT_FALSE(drivers::snapshot_at_rest(rig.cam, Deadline::max()).at_rest);
  EXPECT_TRUE(drivers::snapshot_at_rest(rig.cam, Deadline::max(), 1e-4, false).at_rest);
}

TEST(SnapshotAtRest, FailuresPassThrough) {
  Rig none(setup(false));
  EXPECT_EQ(drivers::snapshot_at_rest(none.cam, Deadline::max()).status.code,
            StatusCode::kUnsupported);
  fake::Setup s = setup();
  s.faults.fail[fake::Operation::kSnapshot] = StatusCode::kBadResponse;
  Rig bad(s);
  const auto r = drivers::snapshot_at_rest(bad.cam, Deadline::max());
  EXPECT_EQ(r.status.code, StatusCode::kBadResponse);
  EXPECT_FALSE(r.at_rest);
}

}  // namespace
}  // namespace ptzcov
