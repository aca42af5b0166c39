// CameraLink with the real ONVIF driver on a live `ptzcov camsim` (integration): what reaches the
// daemon from a camera's misbehaviour, injected through camsim's fault endpoint.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include <nlohmann/json.hpp>

#include "log_capture.hpp"
#include "ptzcov/daemon/camera_link.hpp"
#include "ptzcov/http/http_client.hpp"
#include "ptzcov/test/camsim_process.hpp"

namespace ptzcov {
namespace {

using namespace std::chrono_literals;

class CameraLinkCamsim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new test::CamsimProcess(PTZCOV_BIN, test::demo_scene_path(), "cam1");
    ASSERT_TRUE(sim_->ready());
    config_ = new daemon::DaemonConfig(
        daemon::parse_config(nlohmann::json::parse(sim_->print_config(/*find_tags=*/false))));
    config_->loop.io_timeout_s = 2.0;
  }
  static void TearDownTestSuite() {
    delete config_;
    delete sim_;
  }
  void TearDown() override { inject(nullptr); }

  // POST (or DELETE, for null) /camsim/fault on cam1's port.
  static void inject(const nlohmann::json& faults) {
    http::HttpClient http;
    http::HttpRequest r;
    r.method = faults.is_null() ? "DELETE" : "POST";
    r.host = "127.0.0.1";
    r.port = static_cast<std::uint16_t>(sim_->port_base());
    r.target = "/camsim/fault";
    if (!faults.is_null()) {
      r.body = faults.dump();
      r.headers.emplace_back("Content-Type", "application/json");
    }
    const auto result = http.send(r, drivers::Clock::now() + 2s);
    ASSERT_TRUE(result.ok()) << result.message;
    ASSERT_EQ(result.response.status, 200) << result.response.body;
  }

  static const daemon::CameraConfig& cam1() { return config_->cameras.at(0); }

  static inline test::CamsimProcess* sim_ = nullptr;
  static inline daemon::DaemonConfig* config_ = nullptr;
};

// The driver warns when the camera's clock cannot be read (it falls back to ours); that line
// must reach ptzcovd's log, prefixed with the camera's id.
TEST_F(CameraLinkCamsim, DriverWarningsReachTheDaemonLogWithTheCameraId) {
  inject({{"soap_fault", {{"operations", {"GetSystemDateAndTime"}}}}});
  test::LogCapture log;
  daemon::CameraLink link(cam1(), daemon::make_onvif_camera);
  ASSERT_TRUE(link.refresh(config_->loop, drivers::Clock::now())) << link.last_error();
  EXPECT_EQ(log.count(daemon::LogLevel::kWarning, "cam1: ", "no camera clock"), 1);
  EXPECT_EQ(log.count(daemon::LogLevel::kInfo, "cam1: ", "connected to"), 1);
}

// A GetStatus without a Position is a camera error, never the pose (0, 0, 0).
TEST_F(CameraLinkCamsim, StatusWithoutPositionIsAnErrorNotAPose) {
  daemon::CameraLink link(cam1(), daemon::make_onvif_camera);
  ASSERT_TRUE(link.refresh(config_->loop, drivers::Clock::now())) << link.last_error();
  const drivers::NativePose before = link.reading()->pose;
  inject({{"no_position", true}});
  EXPECT_FALSE(link.refresh(config_->loop, drivers::Clock::now()));
  EXPECT_FALSE(link.online());
  EXPECT_NE(link.last_error().find("bad_response"), std::string::npos) << link.last_error();
  EXPECT_NE(link.last_error().find("Position"), std::string::npos) << link.last_error();
  ASSERT_TRUE(link.reading().has_value());
  EXPECT_EQ(link.reading()->pose.pan, before.pan);  // the last good reading, not a made-up one
  EXPECT_EQ(link.reading()->pose.tilt, before.tilt);

  // Connecting anew fails the same way (the connect sequence ends with a status read).
  daemon::CameraLink fresh(cam1(), daemon::make_onvif_camera);
  EXPECT_FALSE(fresh.refresh(config_->loop, drivers::Clock::now()));
  EXPECT_FALSE(fresh.reading().has_value());
  EXPECT_NE(fresh.last_error().find("Position"), std::string::npos) << fresh.last_error();
}

// A calibration wider than what camsim advertises (pan -1.2..1.2 for the simulated -1..1, the same
// map extended): the link keeps targets inside instead of sending moves the camera refuses.
TEST_F(CameraLinkCamsim, CalibrationWiderThanTheAdvertisedRangeIsClampedNotRefused) {
  daemon::CameraConfig wide = cam1();
  drivers::AxisMap& pan = wide.calibration.pan;
  const double per_native =
      (pan.angle_at_max - pan.angle_at_min) / (pan.native_max - pan.native_min);
  pan = {-1.2, 1.2, pan.angle_at_min - 0.2 * per_native, pan.angle_at_max + 0.2 * per_native};
  daemon::CameraLink link(wide, daemon::make_onvif_camera);
  ASSERT_TRUE(link.refresh(config_->loop, drivers::Clock::now())) << link.last_error();
  ASSERT_EQ(link.range_mismatches().size(), 1u);
  EXPECT_EQ(link.range_mismatches()[0].rfind("pan: calibrated native -1.2..1.2 exceeds", 0), 0u)
      << link.range_mismatches()[0];
  drivers::MoveRequest m;
  m.pan = 1.1;
  m.tilt = -0.5;
  auto loop = config_->loop;
  loop.settle_poll_s = 0.05;
  loop.settle_timeout_s = 10.0;
  EXPECT_TRUE(link.move_and_settle(m, loop, std::atomic<bool>{false})) << link.last_error();
  EXPECT_TRUE(link.online());
  EXPECT_EQ(link.io_errors(), 0);
  ASSERT_TRUE(link.reading().has_value());
  EXPECT_NEAR(link.reading()->pose.pan, 1.0, 1e-6);
}

}  // namespace
}  // namespace ptzcov
