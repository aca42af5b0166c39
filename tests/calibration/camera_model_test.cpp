// A calibrated camera as the coverage core sees it: the core's limits allow exactly what the
// calibration reaches, and the core's clamp lands as near the target as the driver's move.
#include <cmath>
#include <numbers>
#include <random>
#include <variant>

#include <gtest/gtest.h>

#include "ptzcov/coverage/limits.hpp"
#include "ptzcov/drivers/camera_model.hpp"
#include "random_calibration.hpp"

namespace {

namespace drivers = ptzcov::drivers;
namespace coverage = ptzcov::coverage;
using ptzcov::calibration_test::random_calibration;
using ptzcov::calibration_test::random_inside;
using ptzcov::calibration_test::random_unit;

constexpr double kDeg = std::numbers::pi / 180.0;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(CameraModel, LimitsAllowEveryReachablePose) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 1000; ++i) {
    const auto c = random_calibration(rng);
    const auto limits = drivers::limits_of(c);
    const auto m = drivers::to_model(c, random_inside(c, rng));
    const Eigen::VectorXd clamped = coverage::clamp_direction(limits.direction, m.v);
    ASSERT_LT(angle_between(clamped, m.v), 1e-9) << "case " << i;
    ASSERT_EQ(coverage::clamp_half_angle(limits, m.alpha), m.alpha) << "case " << i;
    const double at_min = c.zoom.to_alpha(c.zoom.native_min());
    const double at_max = c.zoom.to_alpha(c.zoom.native_max());
    ASSERT_EQ(limits.alpha_min, std::min(at_min, at_max));
    ASSERT_EQ(limits.alpha_max, std::max(at_min, at_max));
  }
}

// Whatever the target, the core clamps it to a direction the camera can take, and to one as
// near the target as the pose the driver would move to (the nearest reachable one).
TEST(CameraModel, TheCoresClampIsAsNearAsTheDriversMove) {
  std::mt19937_64 rng(12);
  int clamped = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto c = random_calibration(rng);
    const Eigen::Vector3d target = random_unit(rng);
    const Eigen::Vector3d core = coverage::clamp_direction(drivers::limits_of(c).direction, target);
    const auto moved = drivers::to_native(c, target, 0.1);
    const Eigen::Vector3d driver = drivers::direction(c, moved.pan, moved.tilt);
    ASSERT_NEAR(angle_between(core, target), angle_between(driver, target), 1e-9) << "case " << i;
    const auto back = drivers::to_native(c, core, 0.1);
    ASSERT_LT(angle_between(drivers::direction(c, back.pan, back.tilt), core), 1e-9)
        << "case " << i << ": the core's direction is out of the camera's reach";
    clamped += angle_between(core, target) > 1e-6;
  }
  EXPECT_GT(clamped, 300);  // the set-up really exercises clamping
}

// A level-mounted camera turned to face -x (yaw 180) with a half pan range and a tilt that
// stops 10 degrees below the horizon.
TEST(CameraModel, LimitsOfAPartialRangeCamera) {
  drivers::Calibration cal;
  cal.mount = drivers::rotation_ypr(std::numbers::pi, 0.0, 0.0);
  cal.pan = {0.0, 1.0, -90 * kDeg, 90 * kDeg};
  cal.tilt = {0.0, 1.0, -90 * kDeg, -10 * kDeg};
  cal.zoom.points = {{0.0, 25 * kDeg}, {1.0, 2.5 * kDeg}};
  ASSERT_FALSE(drivers::validate(cal).has_value());
  const auto limits = drivers::limits_of(cal);
  EXPECT_NEAR(limits.alpha_min, 2.5 * kDeg, 1e-15);
  EXPECT_NEAR(limits.alpha_max, 25 * kDeg, 1e-15);
  for (double pan = 0.0; pan <= 1.0; pan += 0.125) {
    for (double tilt = 0.0; tilt <= 1.0; tilt += 0.125) {
      const Eigen::Vector3d v = drivers::direction(cal, pan, tilt);
      EXPECT_LT((coverage::clamp_direction(limits.direction, v) - v).norm(), 1e-9)
          << pan << " " << tilt;
    }
  }
  // Straight up is out of reach: the clamp lands on the tilt limit.
  const auto& pt = std::get<coverage::PanTiltLimit>(limits.direction);
  const auto up = coverage::to_pan_tilt(
      pt, coverage::clamp_direction(limits.direction, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(up.tilt, -10 * kDeg, 1e-9);
  // Behind the camera's half turn (+x in the site): the clamp lands on a pan end.
  const auto behind = coverage::to_pan_tilt(
      pt,
      coverage::clamp_direction(limits.direction, Eigen::Vector3d(1.0, 0.1, -1.0).normalized()));
  EXPECT_NEAR(std::abs(behind.pan), 90 * kDeg, 1e-9);
}

TEST(CameraModel, ModelCameraIsThePoseWithTheCalibrationsLimits) {
  std::mt19937_64 rng(13);
  const coverage::SensingParams params{.R = 4.0, .kappa = 15.0, .sigma = 1.2, .lambda = 2.0};
  for (int i = 0; i < 200; ++i) {
    const auto c = random_calibration(rng);
    const auto pose = drivers::to_model(c, random_inside(c, rng));
    const coverage::Camera cam = drivers::model_camera(c, pose, params);
    ASSERT_NO_THROW(coverage::validate(cam, 3)) << "case " << i;
    EXPECT_EQ(cam.position, c.position);
    EXPECT_LT(angle_between(cam.direction, pose.v), 1e-15);
    EXPECT_NEAR(cam.direction.norm(), 1.0, 1e-15);
    EXPECT_EQ(cam.half_angle, pose.alpha);
    EXPECT_EQ(cam.params.kappa, 15.0);
    EXPECT_EQ(cam.limits.alpha_min, c.zoom.alpha_lo());
    EXPECT_EQ(cam.limits.alpha_max, c.zoom.alpha_hi());
  }
}

// A pose off the table (the core's open interval, or a wider measured view) is taken as it is,
// the limits widened to hold it, so the law never pulls the camera off where it stands.
TEST(CameraModel, APoseOutsideTheTableWidensTheLimitsToHoldIt) {
  std::mt19937_64 rng(14);
  const auto c = random_calibration(rng);
  const Eigen::Vector3d v = drivers::to_model(c, random_inside(c, rng)).v;
  const auto wide = drivers::model_camera(c, {v, c.zoom.alpha_hi() + 0.05}, {});
  EXPECT_EQ(wide.limits.alpha_max, c.zoom.alpha_hi() + 0.05);
  EXPECT_EQ(coverage::clamp_half_angle(wide.limits, wide.half_angle), wide.half_angle);
  const auto closed = drivers::model_camera(c, {v, 0.0}, {});
  EXPECT_EQ(closed.half_angle, 1e-6);
  EXPECT_EQ(closed.limits.alpha_min, 1e-6);
  EXPECT_NO_THROW(coverage::validate(closed, 3));
}

}  // namespace

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/laws.hpp"

namespace {

// Mixed networks (full PTZ, zoom-only, pan-only, fixed cameras) on seeded random calibrations
// and densities: along the discrete law H never falls (Theorem 4, each camera's step an ascent
// step on its own cell within the axes it has) and every pinned axis stays where it was.
TEST(CameraModel, OnMixedNetworksHNeverFallsAndPinnedAxesNeverMove) {
  namespace drivers = ptzcov::drivers;
  namespace coverage = ptzcov::coverage;
  std::mt19937_64 rng(20261219);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d lo(0, 0, 0), hi(5, 6, 4);
  const coverage::Grid grid(lo, hi, Eigen::Vector3i(15, 18, 12));
  coverage::Engine engine;
  const drivers::MovableAxes kinds[] = {
      {true, true, true}, {false, false, true}, {true, false, true}, {false, false, false}};
  for (const auto sensing : {coverage::Sensing::kUnlimited, coverage::Sensing::kLimited}) {
    const coverage::Model model{sensing, 0.01};
    for (int trial = 0; trial < 4; ++trial) {
      coverage::Density density;
      density.base = 0.2;
      for (int g = 0; g < 3; ++g) {
        density.gaussians.push_back(
            {Eigen::Vector3d(5 * u(rng), 6 * u(rng), 0.0), 0.5 + u(rng), 5.0 + 10.0 * u(rng)});
      }
      const coverage::Site site(grid, density);
      std::vector<coverage::Camera> cams;
      std::vector<drivers::MovableAxes> movable;
      for (int i = 0; i < 4; ++i) {
        drivers::Calibration cal = random_calibration(rng);
        cal.position = Eigen::Vector3d(0.2 + 4.6 * u(rng), 0.2 + 5.6 * u(rng), 3.8);
        const auto pose = drivers::to_model(cal, random_inside(cal, rng));
        movable.push_back(kinds[(i + trial) % 4]);
        cams.push_back(drivers::model_camera(cal, pose, {4.0, 3.0, 1.0, 2.0}, movable.back()));
      }
      const std::vector<coverage::Camera> first = cams;
      double previous = -1.0;
      for (int k = 0; k < 12; ++k) {
        const auto step = coverage::discrete_step(engine, site, model, cams);
        ASSERT_GE(step.start.H, previous - 1e-12 * std::abs(previous))
            << "trial " << trial << " iteration " << k;
        previous = step.start.H;
        for (std::size_t i = 0; i < cams.size(); ++i) {
          const auto& pt = std::get<coverage::PanTiltLimit>(first[i].limits.direction);
          const auto was = coverage::to_pan_tilt(pt, first[i].direction);
          const auto now = coverage::to_pan_tilt(pt, step.next[i].direction);
          if (!movable[i].pan) {
            ASSERT_NEAR(now.pan, was.pan, 1e-12) << "camera " << i;
          }
          if (!movable[i].tilt) {
            ASSERT_NEAR(now.tilt, was.tilt, 1e-12) << "camera " << i;
          }
          if (!movable[i].zoom) {
            ASSERT_EQ(step.next[i].half_angle, first[i].half_angle) << "camera " << i;
          }
        }
        cams = step.next;
      }
      // The full PTZ camera did move: the test is not passing on a network that stands still.
      const auto full = static_cast<std::size_t>((4 - trial) % 4);
      EXPECT_GT(angle_between(cams[full].direction, first[full].direction) +
                    std::abs(cams[full].half_angle - first[full].half_angle),
                1e-3)
          << "trial " << trial;
    }
  }
}

}  // namespace
