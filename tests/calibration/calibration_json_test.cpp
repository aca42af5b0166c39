// The calibration's JSON form: exact round trip and field-naming errors.
#include <numbers>

#include <gtest/gtest.h>

#include "ptzcov/drivers/calibration_json.hpp"

namespace {

using ptzcov::drivers::CalibrationJsonError;

nlohmann::json sample() {
  return nlohmann::json::parse(R"({
    "mount": {"yaw_deg": 90, "pitch_deg": 0, "roll_deg": 0},
    "pan": {"native": [-1, 1], "angle_deg": [-180, 180]},
    "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
    "zoom": {"table": [[0, 14], [0.5, 3], [1, 1.25]]}})");
}

TEST(CalibrationJson, ParsesDegreesAndRoundTripsExactly) {
  const auto c = ptzcov::drivers::calibration_from_json(sample(), {1, 2, 3}, "cal");
  EXPECT_NEAR(c.mount(1, 0), 1.0, 1e-15);  // yaw 90: mount x -> site y
  EXPECT_NEAR(c.tilt.angle_at_min, -std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(c.zoom.to_alpha(0.25), (14.0 + 3.0) / 2 * std::numbers::pi / 180, 1e-15);
  const auto again = ptzcov::drivers::calibration_from_json(ptzcov::drivers::calibration_to_json(c),
                                                            c.position, "cal");
  EXPECT_EQ(again.mount, c.mount);
  EXPECT_EQ(again.pan.angle_at_max, c.pan.angle_at_max);
  ASSERT_EQ(again.zoom.points.size(), 3u);
  EXPECT_NEAR(again.zoom.points[1].second, c.zoom.points[1].second, 1e-16);
}

std::string error_of(const nlohmann::json& j) {
  try {
    (void)ptzcov::drivers::calibration_from_json(j, {0, 0, 0}, "cameras[0].calibration");
  } catch (const CalibrationJsonError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationJson, ErrorsNameTheFieldAndReason) {
  auto j = sample();
  j["pan"].erase("native");
  EXPECT_EQ(error_of(j), "cameras[0].calibration.pan.native: missing");
  j = sample();
  j["tilt"]["angle_deg"] = {0, "x"};
  EXPECT_EQ(error_of(j), "cameras[0].calibration.tilt.angle_deg[1]: expected a number, got string");
  j = sample();
  j["pan"]["nativ"] = {-1, 1};  // a typo is refused, not ignored
  EXPECT_EQ(error_of(j).rfind("cameras[0].calibration.pan.nativ: unknown field", 0), 0u)
      << error_of(j);
  j = sample();
  j["zoom"]["table"] = {{0, 14}, {0, 3}};
  EXPECT_EQ(error_of(j), "cameras[0].calibration: zoom.table[1]: native zoom must rise strictly");
  j = sample();
  j["mount"] = {{"matrix", {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}}};
  EXPECT_EQ(
      error_of(j),
      "cameras[0].calibration.mount.matrix: must be a rotation (orthonormal, determinant +1)");
}

}  // namespace
