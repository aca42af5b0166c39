// CalibrationSpec: a config that leaves axes to the camera, completed from the camera's report;
// the field-angle zoom follows the pinhole law exactly; every gap names the missing field.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ptzcov/drivers/calibration_fit.hpp"
#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/drivers/calibration_spec.hpp"

namespace {

using namespace ptzcov::drivers;
constexpr double kDeg = std::numbers::pi / 180.0;

PtzRanges vapix_ranges() {
  PtzRanges r;
  r.pan = {-180.0, 180.0};
  r.tilt = {-90.0, 0.0};
  r.zoom = {1.0, 9999.0};
  return r;
}

DeviceAxes vapix_axes(double wide_hfov, double tele_hfov) {
  DeviceAxes d;
  d.pan = AxisMap{-180.0, 180.0, -std::numbers::pi, std::numbers::pi};
  d.tilt = AxisMap{-90.0, 0.0, -0.5 * std::numbers::pi, 0.0};
  d.hfov_deg_at_zoom_min = wide_hfov;
  d.hfov_deg_at_zoom_max = tele_hfov;
  return d;
}

TEST(CalibrationSpec, MountOnlyIsCompletedFromDegreesAndFieldAngles) {
  const CalibrationSpec spec = calibration_spec_from_json(
      nlohmann::json::parse(R"({"mount": {"yaw_deg": 30}})"), {1, 2, 3}, "calibration");
  EXPECT_FALSE(spec.complete());
  std::string error;
  const auto cal = resolve_calibration(spec, vapix_axes(48.0, 2.0), vapix_ranges(), error);
  ASSERT_TRUE(cal) << error;
  EXPECT_EQ(cal->position, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(cal->mount.isApprox(rotation_ypr(30 * kDeg, 0, 0), 1e-15));
  EXPECT_DOUBLE_EQ(cal->pan.to_angle(90.0), 0.5 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(cal->tilt.to_angle(-45.0), -0.25 * std::numbers::pi);
  // The ends are the reported angles made vertical at 16:9: tan(v/2) = tan(h/2) * 9/16.
  const double wide = std::atan(std::tan(24.0 * kDeg) * 9.0 / 16.0);
  const double tele = std::atan(std::tan(1.0 * kDeg) * 9.0 / 16.0);
  EXPECT_NEAR(cal->zoom.to_alpha(1.0), wide, 1e-15);
  EXPECT_NEAR(cal->zoom.to_alpha(9999.0), tele, 1e-15);
  // Between them, the pinhole law: tan(alpha) proportional to 1/f, f linear in native zoom.
  const double ratio = std::tan(wide) / std::tan(tele);
  for (const double z : {1250.875, 5000.0, 7500.25}) {
    const double s = (z - 1.0) / 9998.0;
    const double expected = std::atan(std::tan(wide) / (1.0 + (ratio - 1.0) * s));
    // The table samples the law; in between it is linear in native zoom.
    EXPECT_NEAR(cal->zoom.to_alpha(z), expected, 2e-3) << z;
  }
  for (const auto& [z, a] : cal->zoom.points) {
    const double s = (z - 1.0) / 9998.0;
    EXPECT_NEAR(std::tan(a), std::tan(wide) / (1.0 + (ratio - 1.0) * s), 1e-14) << z;
  }
}

TEST(CalibrationSpec, TheImageAspectTheCameraReportsIsUsed) {
  DeviceAxes d = vapix_axes(60.0, 5.0);
  d.image_aspect = 4.0 / 3.0;
  std::string error;
  const auto cal = resolve_calibration(CalibrationSpec{}, d, vapix_ranges(), error);
  ASSERT_TRUE(cal) << error;
  EXPECT_NEAR(std::tan(cal->zoom.to_alpha(1.0)), std::tan(30.0 * kDeg) * 0.75, 1e-15);
}

TEST(CalibrationSpec, ConfiguredPartsOverrideTheCamerasReport) {
  const CalibrationSpec spec = calibration_spec_from_json(nlohmann::json::parse(R"({
    "pan": {"native": [-180, 180], "angle_deg": [180, -180]},
    "zoom": {"table": [[1, 20], [9999, 1]]}})"),
                                                          {0, 0, 3}, "calibration");
  std::string error;
  const auto cal = resolve_calibration(spec, vapix_axes(48.0, 2.0), vapix_ranges(), error);
  ASSERT_TRUE(cal) << error;
  EXPECT_DOUBLE_EQ(cal->pan.to_angle(90.0), -0.5 * std::numbers::pi);    // the config's reversal
  EXPECT_DOUBLE_EQ(cal->tilt.to_angle(-90.0), -0.5 * std::numbers::pi);  // the camera's
  EXPECT_DOUBLE_EQ(cal->zoom.to_alpha(1.0), 20.0 * kDeg);                // the config's table
}

TEST(CalibrationSpec, ALensIsLaidOverTheAdvertisedZoomRange) {
  const CalibrationSpec spec = calibration_spec_from_json(nlohmann::json::parse(R"({
    "zoom": {"lens": {"wide_vfov_deg": 30, "tele_vfov_deg": 2.5, "zoom_ratio": 12}}})"),
                                                          {0, 0, 3}, "calibration");
  PtzRanges isapi;
  isapi.pan = {0.0, 3600.0};
  isapi.tilt = {-900.0, 0.0};
  isapi.zoom = {10.0, 120.0};
  DeviceAxes d;
  d.pan = AxisMap{0.0, 3600.0, 0.0, -2.0 * std::numbers::pi};
  d.tilt = AxisMap{-900.0, 0.0, -0.5 * std::numbers::pi, 0.0};
  std::string error;
  const auto cal = resolve_calibration(spec, d, isapi, error);
  ASSERT_TRUE(cal) << error;
  const ZoomTable expected = default_zoom_table({30 * kDeg, 2.5 * kDeg, 12.0}, 10.0, 120.0);
  EXPECT_EQ(cal->zoom.points, expected.points);
}

TEST(CalibrationSpec, EachGapNamesTheMissingField) {
  std::string error;
  DeviceAxes none;
  EXPECT_FALSE(resolve_calibration(CalibrationSpec{}, none, vapix_ranges(), error));
  EXPECT_EQ(error.rfind("pan: missing", 0), 0u) << error;
  DeviceAxes angles_only = vapix_axes(48.0, 2.0);
  angles_only.hfov_deg_at_zoom_min.reset();
  angles_only.hfov_deg_at_zoom_max.reset();
  EXPECT_FALSE(resolve_calibration(CalibrationSpec{}, angles_only, vapix_ranges(), error));
  EXPECT_EQ(error.rfind("zoom: missing", 0), 0u) << error;
  // Field angles the wrong way round, or a zoom range the camera does not advertise.
  EXPECT_FALSE(
      resolve_calibration(CalibrationSpec{}, vapix_axes(2.0, 48.0), vapix_ranges(), error));
  EXPECT_NE(error.find("not 0 < tele < wide < 180"), std::string::npos) << error;
  PtzRanges no_zoom = vapix_ranges();
  no_zoom.zoom = {};
  EXPECT_FALSE(resolve_calibration(CalibrationSpec{}, vapix_axes(48.0, 2.0), no_zoom, error));
  EXPECT_NE(error.find("no absolute zoom range"), std::string::npos) << error;
  // A device map that breaks the conventions is refused, not trusted.
  DeviceAxes bad_tilt = vapix_axes(48.0, 2.0);
  bad_tilt.tilt = AxisMap{-90.0, 90.0, -std::numbers::pi, std::numbers::pi};
  EXPECT_FALSE(resolve_calibration(CalibrationSpec{}, bad_tilt, vapix_ranges(), error));
  EXPECT_NE(error.find("from what the camera reports"), std::string::npos) << error;
}

TEST(CalibrationSpec, WhatIsGivenIsValidatedWithTheFieldNamed) {
  const auto refused = [](const char* text) {
    try {
      (void)calibration_spec_from_json(nlohmann::json::parse(text), {0, 0, 0},
                                       "cameras[0].calibration");
    } catch (const CalibrationJsonError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refused(R"({"tilt": {"native": [0, 1], "angle_deg": [-100, 0]}})").find("tilt.angle"),
            std::string::npos);
  EXPECT_NE(refused(R"({"zoom": {"lens": {"wide_vfov_deg": 2, "tele_vfov_deg": 20,
                                        "zoom_ratio": 12}}})")
                .find("cameras[0].calibration.zoom.lens.tele_vfov_deg"),
            std::string::npos);
  EXPECT_NE(refused(R"({"pan": {"native": [1, 1], "angle_deg": [0, 90]}})").find("pan.native"),
            std::string::npos);
  EXPECT_NE(refused(R"({"colour": "red"})").find("colour"), std::string::npos);
  EXPECT_EQ(refused(R"({})"), "accepted");
}

}  // namespace

namespace {

// A zoom-only unit: pan and tilt neither configured, reported nor advertised. They are fixed
// where the mount points, and the fit does not report them as missing.
TEST(CalibrationSpec, AnAxisTheCameraCannotMoveIsFixedWhereTheMountPoints) {
  PtzRanges zoom_only = vapix_ranges();
  zoom_only.pan = {};
  zoom_only.tilt = {};
  DeviceAxes d = vapix_axes(48.0, 2.0);
  d.pan.reset();
  d.tilt.reset();
  CalibrationSpec spec;
  spec.mount = rotation_ypr(30 * kDeg, 40 * kDeg, 0.0);
  std::string error;
  const auto cal = resolve_calibration(spec, d, zoom_only, error);
  ASSERT_TRUE(cal) << error;
  EXPECT_TRUE(is_fixed_axis(cal->pan));
  EXPECT_TRUE(is_fixed_axis(cal->tilt));
  // Read as native 0, it looks along the mount's x axis.
  EXPECT_LT((direction(*cal, 0.0, 0.0) - spec.mount.col(0)).norm(), 1e-15);
  const CalibrationFit fit = fit_calibration(*cal, zoom_only);
  EXPECT_TRUE(fit.mismatches.empty()) << fit.mismatches.front();
  EXPECT_FALSE(fit.pan.present());
  EXPECT_TRUE(fit.zoom.present());
  // An axis the camera advertises but does not report in degrees is still missing.
  PtzRanges pans = zoom_only;
  pans.pan = {-1.0, 1.0};
  EXPECT_FALSE(resolve_calibration(spec, d, pans, error));
  EXPECT_EQ(error.rfind("pan: missing", 0), 0u) << error;
}

}  // namespace
