// Properties of the native <-> (v, alpha) maps over seeded random mounts, ranges and poses.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "ptzcov/drivers/calibration.hpp"
#include "random_calibration.hpp"

namespace {

using ptzcov::calibration_test::random_calibration;
using ptzcov::calibration_test::random_inside;
using ptzcov::calibration_test::random_unit;
using ptzcov::drivers::AxisMap;
using ptzcov::drivers::Calibration;
using ptzcov::drivers::NativePose;

constexpr double kDeg = std::numbers::pi / 180.0;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

bool reachable(const Calibration& c, const NativePose& p) {
  return p.pan >= c.pan.native_min && p.pan <= c.pan.native_max && p.tilt >= c.tilt.native_min &&
         p.tilt <= c.tilt.native_max && p.zoom >= c.zoom.native_min() &&
         p.zoom <= c.zoom.native_max();
}

TEST(Calibration, RandomCalibrationsAreValid) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 200; ++i) {
    const auto c = random_calibration(rng);
    EXPECT_FALSE(validate(c).has_value()) << *validate(c);
  }
}

TEST(Calibration, NativeToModelToNativeIsExactInsideTheRanges) {
  std::mt19937_64 rng(42);
  for (int i = 0; i < 2000; ++i) {
    const auto c = random_calibration(rng);
    const NativePose n = random_inside(c, rng);
    const auto m = ptzcov::drivers::to_model(c, n);
    EXPECT_NEAR(m.v.norm(), 1.0, 1e-12);
    const NativePose back = ptzcov::drivers::to_native(c, m.v, m.alpha);
    const double pan_scale = c.pan.native_max - c.pan.native_min;
    ASSERT_NEAR(back.pan, n.pan, 1e-9 * std::max(1.0, pan_scale)) << "case " << i;
    ASSERT_NEAR(back.tilt, n.tilt, 1e-9 * std::max(1.0, c.tilt.native_max - c.tilt.native_min));
    ASSERT_NEAR(back.zoom, n.zoom, 1e-9 * std::max(1.0, c.zoom.native_max()));
  }
}

TEST(Calibration, ModelToNativeToModelIsExactForReachableTargets) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const auto c = random_calibration(rng);
    const auto target = ptzcov::drivers::to_model(c, random_inside(c, rng));
    const auto m =
        ptzcov::drivers::to_model(c, ptzcov::drivers::to_native(c, target.v, target.alpha));
    ASSERT_LT(angle_between(m.v, target.v), 1e-9) << "case " << i;
    ASSERT_NEAR(m.alpha, target.alpha, 1e-9);
  }
}

TEST(Calibration, UnreachableTargetsClampToTheNearestReachableDirection) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int clamped = 0;
  for (int i = 0; i < 300; ++i) {
    const auto c = random_calibration(rng);
    const Eigen::Vector3d target = random_unit(rng);
    const double alpha = (0.1 + 80.0 * u(rng)) * kDeg;
    const NativePose n = ptzcov::drivers::to_native(c, target, alpha);
    ASSERT_TRUE(reachable(c, n));
    const double got = angle_between(ptzcov::drivers::direction(c, n.pan, n.tilt), target);
    if (got > 1e-6) ++clamped;
    // Brute force over a dense grid of reachable poses: none may be nearer.
    double best = 10.0;
    constexpr int kSteps = 200;
    for (int a = 0; a <= kSteps; ++a) {
      for (int b = 0; b <= kSteps; ++b) {
        const double pan = c.pan.native_min + (c.pan.native_max - c.pan.native_min) * a / kSteps;
        const double tilt =
            c.tilt.native_min + (c.tilt.native_max - c.tilt.native_min) * b / kSteps;
        best = std::min(best, angle_between(ptzcov::drivers::direction(c, pan, tilt), target));
      }
    }
    ASSERT_LE(got, best + 1e-9) << "case " << i;
    // alpha clamps to the table's ends.
    const double a = c.zoom.to_alpha(n.zoom);
    ASSERT_NEAR(a, std::clamp(alpha, c.zoom.alpha_lo(), c.zoom.alpha_hi()), 1e-12);
  }
  EXPECT_GT(clamped, 100);  // the set-up really exercises clamping
}

TEST(Calibration, DefaultZoomTableFollowsThePinholeLawForAConsistentLens) {
  const double wide = 28.0 * kDeg;
  const double ratio = 12.0;
  const double tele = 2.0 * std::atan(std::tan(wide / 2) / ratio);
  const auto t = ptzcov::drivers::default_zoom_table({wide, tele, ratio}, 0.0, 1.0, 5);
  ASSERT_EQ(t.points.size(), 5u);
  EXPECT_NEAR(t.to_alpha(0.0), 14.0 * kDeg, 1e-15);
  EXPECT_NEAR(t.to_alpha(1.0), tele / 2, 1e-15);
  // At the knot s = 0.5 focal length is 6.5 f_w.
  EXPECT_NEAR(t.to_alpha(0.5), std::atan(std::tan(14.0 * kDeg) / 6.5), 1e-14);
  EXPECT_GT(t.to_alpha(0.2), t.to_alpha(0.3));
}

TEST(Calibration, PoleKeepsTheHintedPan) {
  Calibration c;
  c.mount = ptzcov::drivers::rotation_ypr(0.3, 0.0, 0.0);
  c.pan = {-1.0, 1.0, -std::numbers::pi, std::numbers::pi};
  c.tilt = {-1.0, 1.0, -std::numbers::pi / 2, 0.0};
  c.zoom = ptzcov::drivers::default_zoom_table({28 * kDeg, 2.5 * kDeg, 12}, 0.0, 1.0);
  const auto n =
      ptzcov::drivers::to_native(c, -Eigen::Vector3d::UnitZ(), 0.1, NativePose{0.37, 0.0, 0.0});
  EXPECT_NEAR(n.pan, 0.37, 1e-12);
  EXPECT_NEAR(n.tilt, -1.0, 1e-12);
}

TEST(Calibration, OpticalFrameIsARotationLookingAlongV) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 200; ++i) {
    const auto c = random_calibration(rng);
    const auto n = random_inside(c, rng);
    const Eigen::Matrix3d r = ptzcov::drivers::optical_rotation(c, n);
    EXPECT_TRUE((r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    EXPECT_LT(angle_between(r.col(2), ptzcov::drivers::direction(c, n.pan, n.tilt)), 1e-12);
    // Image up (-y) points towards increasing tilt angle.
    const double dt = 1e-6 / c.tilt.native_per_radian();
    const Eigen::Vector3d ahead = ptzcov::drivers::direction(c, n.pan, n.tilt + dt);
    EXPECT_GT((ahead - r.col(2)).dot(-r.col(1)), 0.0);
  }
}

TEST(Calibration, ValidateNamesTheField) {
  Calibration c;
  c.pan = {-1, 1, -1, 1};
  c.tilt = {0, 1, 0, -2.0};  // beyond -90 degrees
  c.zoom.points = {{0, 0.2}, {1, 0.05}};
  auto e = validate(c);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->rfind("tilt.angle:", 0), 0u) << *e;
  c.tilt = {0, 1, 0, -1.0};
  c.zoom.points = {{0, 0.2}, {1, 0.3}, {2, 0.1}};
  e = validate(c);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->rfind("zoom.table[2]:", 0), 0u) << *e;
  c.zoom.points = {{0, 0.2}, {1, 0.1}};
  c.mount(0, 0) = 2.0;
  e = validate(c);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->rfind("mount:", 0), 0u) << *e;
}

}  // namespace
