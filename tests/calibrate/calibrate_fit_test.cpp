// ptzcov calibrate's pieces on their own: focal lengths from two marks, the marks file, the lens
// law and zoom table, the pan/tilt fit on synthetic sightings, and the byte-keeping splice.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibrate.hpp"
#include "ptzcov/fields/field_error.hpp"
#include "ptzcov/fields/reader.hpp"

namespace {

using namespace ptzcov::calibrate;
using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;

// Pixel of a camera-frame point for a pinhole of focal f on a W x H image.
Eigen::Vector2d pixel(const Eigen::Vector3d& p, double f, int w, int h) {
  return {0.5 * w + f * p.x() / p.z(), 0.5 * h + f * p.y() / p.z()};
}

TEST(CalibrateMarks, TheFocalLengthPutsTheMarksAtTheirAngle) {
  // Marks 1 m apart, 5 m away, off-centre in the image, seen through f = 900 px.
  const double f = 900.0;
  const Eigen::Vector3d mid(0.8, -0.3, 5.0);
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.0, -mid.x() / mid.z()).normalized();
  const Eigen::Vector3d a = mid - 0.5 * dir, b = mid + 0.5 * dir;
  const auto got =
      focal_from_marks(pixel(a, f, 1280, 720), pixel(b, f, 1280, 720), 1280, 720, mid.norm(), 1.0);
  ASSERT_TRUE(got);
  // The marks' distance is to their midpoint, the pair square to the line of sight along x: the
  // angle they subtend is then 2 atan(0.5 / distance) up to the pair's small tilt out of the
  // square (here dir . mid / |mid| = 0): exact.
  EXPECT_NEAR(*got, f, 0.05);
  // Two pixels on one side of the centre, half a pixel apart, cannot subtend 176 degrees.
  EXPECT_FALSE(focal_from_marks({700, 360}, {700.5, 360}, 1280, 720, 1.0, 30.0).has_value());
}

TEST(CalibrateMarks, TheFileGivesTheZoomTableAndThePanMap) {
  // Symmetric marks: f = d_px * D / S exactly in the small angle's tangent form.
  const json doc = json::parse(R"({
    "image": [1920, 1080], "distance_m": 10, "separation_m": 2,
    "zoom": [{"native": 0, "a": [782, 540], "b": [1138, 540]},
             {"native": 1, "a": [604, 540], "b": [1316, 540], "separation_m": 0.2}],
    "pan": {"native_range": [-1, 1], "a": 0.0, "b": 0.0634, "bearing_deg_a": 35}})");
  const MarksResult r = read_marks(doc, "marks.json");
  ASSERT_EQ(r.zoom.size(), 2u);
  // 356 px for atan(0.1) either side: f = 178 / 0.1 = 1780 px; alpha = atan(540 / 1780).
  EXPECT_NEAR(r.zoom[0].alpha / kDeg, std::atan(540.0 / 1780.0) / kDeg, 1e-6);
  EXPECT_NEAR(r.zoom[1].alpha / kDeg, std::atan(540.0 / 35600.0) / kDeg, 1e-6);
  ASSERT_TRUE(r.pan);
  const double theta = 2.0 * std::atan(0.1);
  EXPECT_NEAR(r.pan->scale, -theta / 0.0634, 1e-12);  // A to B turns clockwise: negative
  EXPECT_NEAR(r.pan->at(0.0) / kDeg, 35.0, 1e-9);     // native 0 is where A was centred
}

TEST(CalibrateMarks, BadFieldsAreNamed) {
  const auto error_of = [](const std::string& text) {
    try {
      (void)read_marks(json::parse(text), "marks.json");
    } catch (const ptzcov::fields::FieldError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(R"({"image": [640, 360], "zoom": [{"native": 0, "a": [1, 2], "b": [3, 4]}]})")
                .find("marks.json.zoom[0].distance_m"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"image": [640], "zoom": []})").find("marks.json.image"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"image": [640, 360], "distance_m": 5, "separation_m": 1,
                         "zoom": [{"native": 0, "a": [1, 2], "b": [3, 4], "colour": 1}]})")
                .find("colour"),
            std::string::npos);
}

TEST(CalibrateZoom, TheLensLawIsExactForAPinholeZoomAndExtendsTheTable) {
  // f linear in zoom: 1 / tan(alpha) = 4 + 30 z.
  std::vector<ZoomSample> s;
  for (double z : {0.1, 0.3, 0.5}) s.push_back({z, std::atan(1.0 / (4.0 + 30.0 * z))});
  const auto law = fit_lens(s);
  ASSERT_TRUE(law);
  EXPECT_NEAR(law->c0, 4.0, 1e-9);
  EXPECT_NEAR(law->c1, 30.0, 1e-9);
  std::vector<std::string> notes;
  const auto t = zoom_table(s, law, 0.0, 1.0, notes);
  ASSERT_EQ(t.points.size(), 5u);
  EXPECT_EQ(t.points.front().first, 0.0);
  EXPECT_NEAR(t.points.front().second, std::atan(1.0 / 4.0), 1e-12);
  EXPECT_NEAR(t.points.back().second, std::atan(1.0 / 34.0), 1e-12);
  EXPECT_EQ(notes.size(), 2u);  // both ends extrapolated, and said so
}

TEST(CalibrateZoom, SamplesOutOfOrderFallBackOnTheLaw) {
  std::vector<ZoomSample> s = {{0.0, 0.20}, {0.5, 0.21}, {1.0, 0.05}};
  const auto law = fit_lens(s);
  std::vector<std::string> notes;
  const auto t = zoom_table(s, law, 0.0, 1.0, notes);
  ASSERT_EQ(t.points.size(), 3u);
  EXPECT_GT(t.points[0].second, t.points[1].second);
  EXPECT_GT(t.points[1].second, t.points[2].second);
  EXPECT_FALSE(notes.empty());
}

TEST(CalibratePanTilt, TheFitRecoversSignScaleAndOffset) {
  // A level camera whose pan turns clockwise at 0.5 rad per native unit, offset 0.4 rad, tilt
  // 0.7 rad per unit from -0.8 rad; sightings of three points at several poses.
  const Eigen::Vector3d pos(0, 0, 3);
  const Eigen::Matrix3d mount = Eigen::Matrix3d::Identity();
  const LinearAxis pan{-0.5, 0.4}, tilt{0.7, -0.8};
  std::vector<Observation> obs;
  const std::vector<Eigen::Vector3d> points = {{3, 1, 0}, {3.5, 1.8, 0}, {2.5, 0.5, 0.3}};
  for (double p : {0.3, 0.35, 0.4}) {
    for (double t : {0.1, 0.15}) {
      for (const auto& x : points) {
        const ptzcov::drivers::NativePose pose{p, t, 0};
        const auto px = project(pos, mount, pan, tilt, pose, 700.0, 640, 360, x);
        if (!px || px->x() < 0 || px->x() > 640 || px->y() < 0 || px->y() > 360) continue;
        obs.push_back({pose, 700.0, *px, x, 0});
      }
    }
  }
  ASSERT_GE(obs.size(), 6u);
  // Start from the guesses as the command makes them: the rates from two neighbouring poses.
  const auto& base = obs.front();
  const ptzcov::drivers::NativePose dp{base.pose.pan + 0.05, base.pose.tilt, 0};
  const ptzcov::drivers::NativePose dt{base.pose.pan, base.pose.tilt + 0.05, 0};
  const double du =
      (project(pos, mount, pan, tilt, dp, 700, 640, 360, base.target)->x() - base.pixel.x()) / 0.05;
  const double dv =
      (project(pos, mount, pan, tilt, dt, 700, 640, 360, base.target)->y() - base.pixel.y()) / 0.05;
  PanTiltFit best;
  best.rms_px = 1e300;
  for (const auto& g : initial_guesses(base, du, dv, pos, mount, 640, 360)) {
    const auto fit = fit_pan_tilt(obs, pos, mount, 640, 360, g);
    if (fit.rms_px < best.rms_px) best = fit;
  }
  EXPECT_LT(best.rms_px, 1e-4);
  EXPECT_NEAR(best.pan.scale, -0.5, 1e-6);
  EXPECT_NEAR(best.pan.offset, 0.4, 1e-6);
  EXPECT_NEAR(best.tilt.scale, 0.7, 1e-6);
  EXPECT_NEAR(best.tilt.offset, -0.8, 1e-6);
}

TEST(CalibrateBlock, APanNearAFullTurnWrapsAndTiltEndsStayWithinTheirRange) {
  std::vector<std::string> notes;
  // -179.9 degrees per unit over [-1, 1]: made a full turn, the angle at native 0.2 kept.
  const LinearAxis p{-179.9 * kDeg, 30.0 * kDeg};
  const json pan = axis_block(p, -1, 1, true, 0.2, notes);
  const double lo = pan["angle_deg"][0].get<double>(), hi = pan["angle_deg"][1].get<double>();
  EXPECT_DOUBLE_EQ(lo - hi, 360.0);
  EXPECT_NEAR(lo + (hi - lo) * (0.2 + 1.0) / 2.0, p.at(0.2) / kDeg, 0.001);
  // 45.2 degrees per unit from -45: -90.2 at native -1, so the range starts where it is -90.
  const json tilt = axis_block({45.2 * kDeg, -45.0 * kDeg}, -1, 1, false, 0.0, notes);
  EXPECT_EQ(tilt["angle_deg"][0], -90.0);
  EXPECT_NEAR(tilt["native"][0].get<double>(), -45.0 / 45.2, 2e-6);
  EXPECT_NEAR(tilt["angle_deg"][1].get<double>(), 0.2, 1e-9);
  EXPECT_EQ(tilt["native"][1], 1.0);
  EXPECT_EQ(notes.size(), 2u);
}

const char* kConfig = R"(// The site's configuration
{
  "environment": {"min": [0, 0, 0], "max": [5, 6.5, 4], "resolution": [5, 6, 4]},
  "cameras": [
    {
      "id": "cam1",   // the first
      "url": "http://127.0.0.1:8081/onvif/device_service",
      "calibration": {
        // level
        "mount": {"yaw_deg": 0}
      }
    },
    {"id": "cam2", "url": "http://127.0.0.1:8082/onvif/device_service"}  /* no calibration yet */
  ]
}
)";

TEST(CalibrateSplice, OnlyThatCamerasBlockChanges) {
  const json block = {{"mount", {{"yaw_deg", 10}}}, {"zoom", {{"table", {{0, 14}, {1, 1.25}}}}}};
  const std::string out = splice_calibration(kConfig, "cam1", block, "ptzcovd.json");
  const std::string text = kConfig;
  // Everything before the block and after it is byte for byte the same.
  const std::size_t start = text.find("\"calibration\": ") + 15;
  EXPECT_EQ(out.substr(0, start), text.substr(0, start));
  const std::string tail = text.substr(text.find("\n    },\n    {\"id\": \"cam2\""));
  EXPECT_EQ(out.substr(out.size() - tail.size()), tail);
  const json doc = ptzcov::fields::parse(out, "out", true);
  EXPECT_EQ(doc["cameras"][0]["calibration"], block);
  EXPECT_FALSE(doc["cameras"][1].contains("calibration"));

  // A camera without a block gets one as its last member.
  const std::string added = splice_calibration(kConfig, "cam2", block, "ptzcovd.json");
  const json doc2 = ptzcov::fields::parse(added, "out", true);
  EXPECT_EQ(doc2["cameras"][1]["calibration"], block);
  EXPECT_NE(added.find("/* no calibration yet */"), std::string::npos);
  EXPECT_NE(added.find("// level"), std::string::npos);
}

TEST(CalibrateSplice, AMissingCameraIsNamed) {
  try {
    (void)splice_calibration(kConfig, "cam9", json::object(), "ptzcovd.json");
    FAIL() << "no error";
  } catch (const ptzcov::fields::FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("cam9"), std::string::npos);
  }
}

}  // namespace
