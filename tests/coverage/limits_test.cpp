// Physical limits: clamped targets are reachable, nearest in angle, and keep H monotone.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/coverage/limits.hpp"
#include "random_scenarios.hpp"

namespace ptzcov {
namespace {

using coverage::PanTiltLimit;
constexpr double kDeg = std::numbers::pi / 180.0;

PanTiltLimit ceiling_mount() {
  PanTiltLimit l;
  l.frame = Eigen::Matrix3d::Identity();
  l.frame.col(2) = Eigen::Vector3d(0, 0, -1);  // up axis of the mount points down into the room
  l.frame.col(1) = Eigen::Vector3d(0, -1, 0);  // keeps the frame right-handed
  l.pan_min = -60 * kDeg;
  l.pan_max = 100 * kDeg;
  l.tilt_min = 10 * kDeg;
  l.tilt_max = 80 * kDeg;
  return l;
}

bool reachable(const PanTiltLimit& l, const Eigen::VectorXd& v) {
  const auto pt = coverage::to_pan_tilt(l, v);
  return pt.pan >= l.pan_min - 1e-9 && pt.pan <= l.pan_max + 1e-9 && pt.tilt >= l.tilt_min - 1e-9 &&
         pt.tilt <= l.tilt_max + 1e-9;
}

TEST(Limits, PanTiltClampIsReachableAndNearest) {
  const PanTiltLimit l = ceiling_mount();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d target = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
    const Eigen::VectorXd got = coverage::clamp_direction(l, target);
    ASSERT_NEAR(got.norm(), 1.0, 1e-12);
    ASSERT_TRUE(reachable(l, got)) << trial;
    if (reachable(l, target)) {
      ASSERT_LT((got - target).norm(), 1e-12);
    }
    // No reachable direction on a fine pan/tilt grid is closer (in angle) than the clamp.
    const double best = got.dot(target);
    for (double p = l.pan_min; p <= l.pan_max; p += 0.5 * kDeg) {
      for (double t = l.tilt_min; t <= l.tilt_max; t += 0.5 * kDeg) {
        ASSERT_LE(coverage::from_pan_tilt(l, {p, t}).dot(target), best + 1e-9) << trial;
      }
    }
  }
}

TEST(Limits, ConeClampIsReachableAndNearest) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 500; ++trial) {
    coverage::ConeLimit cone{Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized(),
                             (5 + trial % 120) * kDeg};
    const Eigen::Vector3d target = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
    const Eigen::VectorXd got = coverage::clamp_direction(cone, target);
    const double angle_to_axis = std::acos(std::clamp(got.dot(cone.axis), -1.0, 1.0));
    ASSERT_LE(angle_to_axis, cone.half_angle + 1e-9);
    const double angle_target = std::acos(std::clamp(target.dot(cone.axis), -1.0, 1.0));
    const double angle_moved = std::acos(std::clamp(got.dot(target), -1.0, 1.0));
    // On the sphere the nearest point of a cap lies on the great circle through the axis.
    // acos near 1 resolves angles only to ~2e-8 rad.
    ASSERT_NEAR(angle_moved, std::max(0.0, angle_target - cone.half_angle), 1e-7);
  }
}

TEST(Limits, TwoDimensionalPanRangeWrapsToNearestEnd) {
  PanTiltLimit l;
  l.frame = Eigen::Matrix2d::Identity();
  l.pan_min = 0;
  l.pan_max = 90 * kDeg;
  const auto angle = [](const Eigen::VectorXd& v) { return std::atan2(v[1], v[0]) / kDeg; };
  EXPECT_NEAR(angle(coverage::clamp_direction(l, Eigen::Vector2d(1, 1).normalized())), 45, 1e-9);
  EXPECT_NEAR(angle(coverage::clamp_direction(l, Eigen::Vector2d(1, -0.1).normalized())), 0, 1e-9);
  EXPECT_NEAR(angle(coverage::clamp_direction(l, Eigen::Vector2d(-0.1, 1).normalized())), 90, 1e-9);
  // 225 degrees is 135 past the end and 135 before the start: ties go to the max end.
  EXPECT_NEAR(angle(coverage::clamp_direction(l, Eigen::Vector2d(-1, -1).normalized())), 90, 1e-9);
  EXPECT_NEAR(angle(coverage::clamp_direction(l, Eigen::Vector2d(0.2, -1).normalized())), 0, 1e-9);
}

// Clamping to the nearest reachable target is the best reachable target on a fixed cell (the
// cell integrals are linear in v and unimodal in alpha), so Theorem 4 survives the limits.
TEST(Limits, DiscreteLawStaysMonotoneAndWithinLimits) {
  coverage::Engine engine;
  for (std::uint64_t seed = 500; seed < 506; ++seed) {
    auto s = test::random_scenario(seed, {.dim = 2, .resolution = 120, .cameras = 3});
    for (auto& c : s.cameras) {
      c.limits.alpha_min = 12 * kDeg;
      c.limits.alpha_max = 30 * kDeg;
      c.half_angle = std::clamp(c.half_angle, c.limits.alpha_min, c.limits.alpha_max);
      c.limits.direction = coverage::ConeLimit{c.direction, 10 * kDeg};
    }
    const auto traj = coverage::simulate(engine, s.site, s.model, s.cameras, {.iterations = 20});
    for (std::size_t k = 1; k < traj.size(); ++k) {
      EXPECT_GE(traj[k].H, traj[k - 1].H - 1e-12 * std::abs(traj[k - 1].H)) << seed << " " << k;
      for (std::size_t i = 0; i < s.cameras.size(); ++i) {
        const auto& c = traj[k].cameras[i];
        EXPECT_GE(c.half_angle, 12 * kDeg - 1e-12);
        EXPECT_LE(c.half_angle, 30 * kDeg + 1e-12);
        EXPECT_LE(std::acos(std::min(1.0, c.direction.dot(s.cameras[i].direction))),
                  10 * kDeg + 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace ptzcov
