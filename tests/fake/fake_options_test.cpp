// The fake driver's options: defaults from the calibration, overrides, errors naming the field.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/fake/fake_options.hpp"

namespace ptzcov {
namespace {

using drivers::CalibrationJsonError;
using nlohmann::json;

// The demo room's calibration (camsim --print-config writes this one for each camera).
drivers::Calibration demo_calibration() {
  return drivers::calibration_from_json(json::parse(R"({
    "mount": {"yaw_deg": 0},
    "pan": {"native": [-1, 1], "angle_deg": [-180, 180]},
    "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
    "zoom": {"table": [[0, 14], [0.5, 3], [1, 1.25]]}})"),
                                        {0.15, 1.0, 3.85}, "calibration");
}

std::string error_of(const json& j) {
  try {
    (void)fake::resolve(fake::options_from_json(j, "cameras[2].fake"), demo_calibration(), "cam3",
                        "cameras[2].fake");
  } catch (const CalibrationJsonError& e) {
    return e.what();
  }
  return "";
}

TEST(FakeOptions, DefaultsAdvertiseTheCalibrationsRangesAndTurnAtNinetyDegreesPerSecond) {
  const fake::Setup s = fake::resolve({}, demo_calibration(), "cam1", "fake");
  EXPECT_DOUBLE_EQ(s.ranges.pan.min, -1.0);
  EXPECT_DOUBLE_EQ(s.ranges.pan.max, 1.0);
  EXPECT_DOUBLE_EQ(s.ranges.tilt.min, -1.0);
  EXPECT_DOUBLE_EQ(s.ranges.zoom.max, 1.0);
  EXPECT_DOUBLE_EQ(s.initial.pan, 0.0);
  EXPECT_DOUBLE_EQ(s.initial.zoom, 0.5);
  EXPECT_NEAR(s.speeds.pan, 0.5, 1e-12);   // 2 native over 360 degrees: 90 deg/s = 0.5/s
  EXPECT_NEAR(s.speeds.tilt, 2.0, 1e-12);  // 2 native over 90 degrees: all of it per second
  EXPECT_NEAR(s.speeds.zoom, 0.5, 1e-12);
  EXPECT_EQ(s.device.serial, "FAKE-cam1");
}

TEST(FakeOptions, OverridesAreKept) {
  const auto o = fake::options_from_json(json::parse(R"({"speed": {"pan": 2, "zoom": 0.1},
                      "initial": {"tilt": -0.25},
                      "ranges": {"pan": [-0.5, 0.5], "zoom": [0, 0]}})"),
                                         "fake");
  const fake::Setup s = fake::resolve(o, demo_calibration(), "cam1", "fake");
  EXPECT_DOUBLE_EQ(s.speeds.pan, 2.0);
  EXPECT_NEAR(s.speeds.tilt, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.speeds.zoom, 0.1);
  EXPECT_DOUBLE_EQ(s.initial.tilt, -0.25);
  EXPECT_DOUBLE_EQ(s.ranges.pan.max, 0.5);
  EXPECT_FALSE(s.ranges.zoom.present());
  EXPECT_TRUE(o == fake::options_from_json(json::parse(R"({"speed": {"zoom": 0.1, "pan": 2},
      "initial": {"tilt": -0.25}, "ranges": {"zoom": [0, 0], "pan": [-0.5, 0.5]}})"),
                                           "fake"));
}

TEST(FakeOptions, ErrorsNameTheField) {
  EXPECT_EQ(error_of(json::array()), "cameras[2].fake: expected an object, got array");
  EXPECT_EQ(error_of({{"speeds", 1}}).rfind("cameras[2].fake.speeds: unknown field", 0), 0u);
  EXPECT_EQ(error_of({{"speed", {{"pan", 0}}}}), "cameras[2].fake.speed.pan: must be > 0");
  EXPECT_EQ(
      error_of({{"speed", {{"roll", 1}}}}).rfind("cameras[2].fake.speed.roll: unknown field", 0),
      0u);
  EXPECT_NE(error_of({{"initial", {{"zoom", "wide"}}}}).find("cameras[2].fake.initial.zoom"),
            std::string::npos);
  EXPECT_EQ(error_of({{"initial", {{"pan", 1.5}}}}),
            "cameras[2].fake.initial.pan: must lie in the advertised range -1.000000..1.000000");
  EXPECT_EQ(error_of({{"ranges", {{"tilt", {-0.5, 0.5}}}}, {"initial", {{"tilt", -0.75}}}}),
            "cameras[2].fake.initial.tilt: must lie in the advertised range -0.500000..0.500000");
  EXPECT_NE(error_of({{"ranges", {{"pan", {1, -1}}}}}).find("cameras[2].fake.ranges.pan: must be"),
            std::string::npos);
  EXPECT_EQ(error_of({{"ranges", {{"pan", {0, 0}}, {"tilt", {0, 0}}, {"zoom", {1, 1}}}}}),
            "cameras[2].fake.ranges: advertise at least one axis (min < max)");
  EXPECT_EQ(error_of({{"hang", "reboot"}}),
            "cameras[2].fake.hang: unknown operation \"reboot\" (known: connect, read, move, "
            "stop, snapshot)");
  EXPECT_EQ(error_of({{"hang", 1}}), "cameras[2].fake.hang: expected a string, got number");
  EXPECT_EQ(error_of(json::object()), "");
}

TEST(FakeOptions, HangNamesTheOperationThatNeverReturns) {
  for (const auto op : {fake::Operation::kConnect, fake::Operation::kRead, fake::Operation::kMove,
                        fake::Operation::kStop, fake::Operation::kSnapshot}) {
    const json j = {{"hang", fake::operation_name(op)}};
    const auto o = fake::options_from_json(j, "fake");
    EXPECT_EQ(o.hang, op) << j;
    EXPECT_EQ(fake::resolve(o, demo_calibration(), "cam3", "fake").faults.hang, op) << j;
  }
  EXPECT_FALSE(fake::resolve({}, demo_calibration(), "cam3", "fake").faults.hang);
}

}  // namespace
}  // namespace ptzcov
