// CameraLink with a calibration left to the camera: completed at connect from what the driver
// reports (a fake camera speaking in degrees), and a camera that does not report what was left
// to it kept offline with the field named.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <numbers>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/camera_link.hpp"
#include "ptzcov/drivers/calibration_json.hpp"
#include "ptzcov/fake/fake_camera.hpp"
#include "ptzcov/fake/fake_options.hpp"

namespace ptzcov {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The fake device of a VAPIX-like camera (native pan/tilt in degrees, zoom 1..9999), reporting
// its own axes as a vendor driver does.
class ReportingCamera final : public drivers::PtzCamera {
 public:
  ReportingCamera(std::unique_ptr<drivers::PtzCamera> inner, drivers::DeviceAxes axes)
      : inner_(std::move(inner)), axes_(std::move(axes)) {}
  drivers::Status connect(drivers::Deadline d) override { return inner_->connect(d); }
  drivers::Status read(drivers::PtzReading& out, drivers::Deadline d) override {
    return inner_->read(out, d);
  }
  drivers::Status absolute_move(const drivers::MoveRequest& m, drivers::Deadline d) override {
    return inner_->absolute_move(m, d);
  }
  drivers::Status stop(drivers::Deadline d) override { return inner_->stop(d); }
  drivers::Status snapshot(std::vector<std::uint8_t>& jpeg, drivers::Deadline d) override {
    return inner_->snapshot(jpeg, d);
  }
  const drivers::DeviceInfo& device_info() const override { return inner_->device_info(); }
  const drivers::PtzRanges& ranges() const override { return inner_->ranges(); }
  drivers::DeviceAxes device_axes() const override { return axes_; }

 private:
  std::unique_ptr<drivers::PtzCamera> inner_;
  drivers::DeviceAxes axes_;
};

// The device itself: what the camera really is (the truth the link must recover).
drivers::Calibration truth() {
  return drivers::calibration_from_json(nlohmann::json::parse(R"({
    "mount": {"yaw_deg": 30},
    "pan": {"native": [-180, 180], "angle_deg": [-180, 180]},
    "tilt": {"native": [-90, 0], "angle_deg": [-90, 0]},
    "zoom": {"table": [[1, 14], [9999, 1.25]]}})"),
                                        {0.15, 1.0, 3.85}, "truth");
}

struct Rig {
  explicit Rig(drivers::DeviceAxes axes, const char* partial_json) {
    config.id = "v1";
    config.driver = "fake";
    const drivers::Calibration t = truth();
    config.calibration.position = t.position;
    config.calibration.mount = t.mount;
    config.partial = drivers::calibration_spec_from_json(nlohmann::json::parse(partial_json),
                                                         t.position, "calibration");
    loop.io_timeout_s = 1.0;
    link = std::make_unique<daemon::CameraLink>(
        config, [axes = std::move(axes), t](const daemon::CameraConfig& c) {
          auto inner = std::make_unique<fake::FakeCamera>(fake::resolve(c.fake, t, c.id, "fake"));
          return std::make_unique<ReportingCamera>(std::move(inner), axes);
        });
  }
  daemon::CameraConfig config;
  daemon::LoopConfig loop;
  std::unique_ptr<daemon::CameraLink> link;
};

drivers::DeviceAxes degrees_and_field_angles() {
  drivers::DeviceAxes a;
  a.pan = drivers::AxisMap{-180.0, 180.0, -std::numbers::pi, std::numbers::pi};
  a.tilt = drivers::AxisMap{-90.0, 0.0, -0.5 * std::numbers::pi, 0.0};
  // The truth's vertical ends, reported horizontal at 16:9 as VAPIX does.
  a.hfov_deg_at_zoom_min = 2.0 * std::atan(std::tan(14.0 * kDeg) * 16.0 / 9.0) / kDeg;
  a.hfov_deg_at_zoom_max = 2.0 * std::atan(std::tan(1.25 * kDeg) * 16.0 / 9.0) / kDeg;
  return a;
}

TEST(CameraLinkDevice, ACalibrationLeftToTheCameraIsCompletedAtConnect) {
  Rig rig(degrees_and_field_angles(), R"({"mount": {"yaw_deg": 30}})");
  // Before connecting, nothing but the position and mount is known.
  ASSERT_TRUE(rig.link->refresh(rig.loop, drivers::Clock::now())) << rig.link->last_error();
  const drivers::Calibration& cal = rig.link->calibration();
  const drivers::Calibration t = truth();
  EXPECT_EQ(cal.pan.native_min, -180.0);
  EXPECT_DOUBLE_EQ(cal.pan.to_angle(45.0), 45.0 * kDeg);
  EXPECT_DOUBLE_EQ(cal.tilt.to_angle(-30.0), -30.0 * kDeg);
  EXPECT_NEAR(cal.zoom.to_alpha(1.0), 14.0 * kDeg, 1e-14);
  EXPECT_NEAR(cal.zoom.to_alpha(9999.0), 1.25 * kDeg, 1e-14);
  // The same model pose as the truth at the camera's reading.
  const auto pose = rig.link->reading()->pose;
  const auto got = drivers::to_model(cal, pose);
  const auto want = drivers::to_model(t, pose);
  EXPECT_LT((got.v - want.v).norm(), 1e-14);
  EXPECT_TRUE(rig.link->range_mismatches().empty());
}

TEST(CameraLinkDevice, ACameraThatDoesNotReportWhatWasLeftToItStaysOfflineWithTheFieldNamed) {
  drivers::DeviceAxes no_angles = degrees_and_field_angles();
  no_angles.hfov_deg_at_zoom_min.reset();
  no_angles.hfov_deg_at_zoom_max.reset();
  Rig rig(no_angles, R"({})");
  EXPECT_FALSE(rig.link->refresh(rig.loop, drivers::Clock::now()));
  EXPECT_FALSE(rig.link->online());
  EXPECT_EQ(rig.link->last_error().rfind("unsupported: calibration.zoom: missing", 0), 0u)
      << rig.link->last_error();
  // Given the zoom, the same camera comes online.
  Rig mended(no_angles, R"({"zoom": {"table": [[1, 14], [9999, 1.25]]}})");
  EXPECT_TRUE(mended.link->refresh(mended.loop, drivers::Clock::now()))
      << mended.link->last_error();
}

}  // namespace
}  // namespace ptzcov
