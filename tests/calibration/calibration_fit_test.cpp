// fit_calibration: a calibration cut to the camera's advertised ranges keeps the same native <->
// model map on the overlap, gives the model the camera's limits, and names every mismatch.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "ptzcov/drivers/calibration_fit.hpp"
#include "ptzcov/drivers/calibration_json.hpp"

namespace {

using namespace ptzcov::drivers;
constexpr double kDeg = std::numbers::pi / 180.0;

Calibration demo() {
  return calibration_from_json(nlohmann::json::parse(R"({
    "mount": {"yaw_deg": 30},
    "pan": {"native": [-1, 1], "angle_deg": [-180, 180]},
    "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
    "zoom": {"table": [[0, 14], [0.5, 3], [1, 1.25]]}})"),
                               {0.15, 1.0, 3.85}, "calibration");
}

PtzRanges advertised(Range pan, Range tilt, Range zoom) {
  PtzRanges r;
  r.pan = pan;
  r.tilt = tilt;
  r.zoom = zoom;
  return r;
}

TEST(CalibrationFit, MatchingRangesChangeNothing) {
  const Calibration cal = demo();
  // The ends as a camera prints them back: equal to the last digits.
  const auto fit = fit_calibration(cal, advertised({-1, 1 + 1e-12}, {-1, 1}, {-1e-12, 1}));
  EXPECT_TRUE(fit.mismatches.empty());
  EXPECT_EQ(fit.calibration.pan.native_max, 1.0);
  EXPECT_EQ(fit.calibration.zoom.points, cal.zoom.points);
  EXPECT_DOUBLE_EQ(fit.pan.max, 1.0);
}

TEST(CalibrationFit, NarrowerRangesCutTheSameMapAndAreNamed) {
  const Calibration cal = demo();
  const auto fit = fit_calibration(cal, advertised({-0.5, 0.5}, {-2, 2}, {0.25, 1}));
  ASSERT_EQ(fit.mismatches.size(), 2u);
  EXPECT_EQ(fit.mismatches[0],
            "pan: calibrated native -1..1 exceeds the advertised -0.5..0.5: targets kept within "
            "-0.5..0.5");
  EXPECT_EQ(
      fit.mismatches[1].rfind("zoom: calibrated native 0..1 exceeds the advertised 0.25..1", 0), 0u)
      << fit.mismatches[1];
  const Calibration& c = fit.calibration;
  EXPECT_DOUBLE_EQ(c.pan.angle_lo(), -90 * kDeg);
  EXPECT_DOUBLE_EQ(c.pan.angle_hi(), 90 * kDeg);
  EXPECT_EQ(c.tilt.native_min, -1.0);  // the camera allows more: the calibration stays
  EXPECT_TRUE(!validate(c));
  // Same map on the overlap.
  for (const double p : {-0.5, -0.1, 0.3, 0.5}) {
    EXPECT_NEAR(c.pan.to_angle(p), cal.pan.to_angle(p), 1e-15);
  }
  for (const double z : {0.25, 0.4, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(c.zoom.to_alpha(z), cal.zoom.to_alpha(z), 1e-15) << z;
  }
  EXPECT_DOUBLE_EQ(c.zoom.native_min(), 0.25);
  EXPECT_NEAR(c.zoom.alpha_hi(), cal.zoom.to_alpha(0.25), 1e-15);
  // A target the model computes from the cut calibration stays inside what the camera allows.
  const NativePose target =
      to_native(c, c.mount * Eigen::Vector3d(-1, 0, -1).normalized(), 20 * kDeg);
  EXPECT_LE(std::abs(target.pan), 0.5);
  EXPECT_DOUBLE_EQ(target.zoom, 0.25);
}

TEST(CalibrationFit, ClampKeepsMovesInsideAndDropsAxesThatCannotMove) {
  const auto fit = fit_calibration(demo(), advertised({-0.5, 0.5}, {0.5, 2}, {0, 0}));
  ASSERT_EQ(fit.mismatches.size(), 3u);
  EXPECT_EQ(fit.mismatches[0].rfind("pan: calibrated native -1..1 exceeds", 0), 0u);
  EXPECT_EQ(fit.mismatches[1].rfind("tilt: calibrated native -1..1 exceeds", 0), 0u);
  EXPECT_EQ(
      fit.mismatches[2],
      "zoom: calibrated native 0..1, but the camera advertises no zoom axis: it is not moved");
  const MoveRequest m = fit.clamp({0.9, -0.2, 0.5});
  EXPECT_EQ(m.pan, 0.5);
  EXPECT_EQ(m.tilt, 0.5);
  EXPECT_FALSE(m.zoom.has_value());
  EXPECT_FALSE(fit.clamp({std::nullopt, std::nullopt, 0.5}).zoom.has_value());

  const auto apart = fit_calibration(demo(), advertised({2, 3}, {-1, 1}, {0, 1}));
  ASSERT_EQ(apart.mismatches.size(), 1u);
  EXPECT_EQ(apart.mismatches[0],
            "pan: calibrated native -1..1 does not overlap the advertised 2..3: pan is not moved");
  EXPECT_FALSE(apart.pan.present());
  EXPECT_EQ(apart.calibration.pan.native_min, -1.0);
}

}  // namespace

namespace {

// A stepped device (ISAPI: whole tenths of a degree, the zoom ratio in tenths): targets land on
// its grid, inside the overlap, and reachable() is where a move really takes the camera.
TEST(CalibrationFit, ASteppedAxisGetsTargetsOnItsGridInsideTheOverlap) {
  const Calibration cal = calibration_from_json(nlohmann::json::parse(R"({
    "mount": {"yaw_deg": 0},
    "pan": {"native": [0, 3600], "angle_deg": [0, -360]},
    "tilt": {"native": [0.5, 899.5], "angle_deg": [-0.05, -89.95]},
    "zoom": {"table": [[10, 14], [120, 1.25]]}})"),
                                                {0, 0, 3}, "calibration");
  PtzRanges r = advertised({0, 3600}, {-50, 900}, {10, 120});
  r.pan.step = r.tilt.step = r.zoom.step = 1.0;
  const auto fit = fit_calibration(cal, r);
  // The calibrated tilt 0.5..899.5 rounds inward to the grid.
  EXPECT_EQ(fit.tilt.min, 1.0);
  EXPECT_EQ(fit.tilt.max, 899.0);
  const MoveRequest m = fit.clamp({1234.56, 899.4, 57.5});
  EXPECT_EQ(*m.pan, 1235.0);
  EXPECT_EQ(*m.tilt, 899.0);
  EXPECT_EQ(*m.zoom, 58.0);
  const NativePose p = fit.reachable({3599.7, 0.2, 10.4});
  EXPECT_EQ(p.pan, 3600.0);
  EXPECT_EQ(p.tilt, 1.0);
  EXPECT_EQ(p.zoom, 10.0);
  // A continuous axis is only clamped.
  PtzRanges smooth = advertised({0, 3600}, {-50, 900}, {10, 120});
  EXPECT_EQ(fit_calibration(cal, smooth).reachable({1234.56, 3.25, 57.5}).pan, 1234.56);
}

// An axis the camera does not advertise keeps the pose's value: reachable() says where the
// camera stays, not where it was asked to go.
TEST(CalibrationFit, ReachableLeavesAnAxisTheCameraCannotMoveAsItIs) {
  const Calibration cal = demo();
  const auto fit = fit_calibration(cal, advertised({}, {}, {0, 1}));
  const NativePose p = fit.reachable({0.3, -0.2, 1.7});
  EXPECT_EQ(p.pan, 0.3);
  EXPECT_EQ(p.tilt, -0.2);
  EXPECT_EQ(p.zoom, 1.0);
}

}  // namespace
