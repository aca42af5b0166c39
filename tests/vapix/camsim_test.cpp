// VapixCamera against camsim's VAPIX personality, served in-process on loopback ports
// (tests/vapix/vapix-scene.json): probe values, moves, the stale-position quirk, snapshots,
// authentication, a camera gone silent, a zoom-only unit; and the scene's VAPIX checks.
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "../camsim/http_client.hpp"
#include "ptzcov/camsim/server.hpp"
#include "ptzcov/drivers/settle.hpp"
#include "ptzcov/soap/crypto.hpp"
#include "ptzcov/vapix/vapix_camera.hpp"

namespace {

using namespace std::chrono_literals;
using ptzcov::drivers::Clock;
using ptzcov::drivers::MoveRequest;
using ptzcov::drivers::PtzReading;
using ptzcov::drivers::StatusCode;
using ptzcov::vapix::VapixCamera;
using ptzcov::vapix::VapixConfig;

constexpr const char* kScene = PTZCOV_SOURCE_DIR "/tests/vapix/vapix-scene.json";
constexpr double kDeg = std::numbers::pi / 180.0;

class VapixCamsim : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = ptzcov::camsim::load_scene(kScene);
    for (int attempt = 0; attempt < 5 && !server_; ++attempt) {
      base_ = camsim_test::free_port_base(3);
      try {
        server_ = std::make_unique<ptzcov::camsim::Server>(
            scene_, ptzcov::camsim::ServerOptions{"127.0.0.1", base_, {}, 2, {}});
      } catch (const std::runtime_error&) {
        server_.reset();
      }
    }
    ASSERT_TRUE(server_);
    server_->start();
  }
  void TearDown() override {
    if (server_) server_->stop();
  }

  VapixConfig config(int cam, const char* password = "ptzcov-demo") const {
    VapixConfig c;
    c.url = "http://127.0.0.1:" + std::to_string(base_ + cam);
    c.username = "admin";
    c.password = password;
    return c;
  }

  std::optional<camsim_test::Reply> fault(int cam, const std::string& json) {
    return camsim_test::request(base_ + cam, "POST", "/camsim/fault", json,
                                {{"Content-Type", "application/json"}});
  }

  static Clock::time_point in(std::chrono::duration<double> d) {
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(d);
  }

  ptzcov::camsim::Scene scene_;
  std::unique_ptr<ptzcov::camsim::Server> server_;
  int base_ = 0;
};

TEST_F(VapixCamsim, ConnectReportsWhatTheUnitLists) {
  VapixCamera cam(config(0));
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.failed_step(), "");
  EXPECT_EQ(cam.device_info().manufacturer, "AXIS");
  EXPECT_EQ(cam.device_info().model, "Q6075-E camsim");
  EXPECT_EQ(cam.device_info().firmware, "10.12.114");
  EXPECT_EQ(cam.device_info().serial, "ACCC00000001");
  EXPECT_EQ(cam.params().full_name, "AXIS Q6075-E camsim");
  EXPECT_EQ(cam.ranges().pan.min, -180);
  EXPECT_EQ(cam.ranges().pan.max, 180);
  EXPECT_EQ(cam.ranges().tilt.min, -90);
  EXPECT_EQ(cam.ranges().tilt.max, 0);
  EXPECT_EQ(cam.ranges().zoom.min, 1);
  EXPECT_EQ(cam.ranges().zoom.max, 9999);
  EXPECT_NE(cam.auth_in_use().find("SHA-256"), std::string::npos) << cam.auth_in_use();
  EXPECT_EQ(cam.snapshot_uri(),
            "http://127.0.0.1:" + std::to_string(base_) + "/axis-cgi/jpg/image.cgi?camera=1");
  // Field angles: the lens's 28 degrees vertical at the wide end, 640x360, in tenths.
  const auto axes = cam.device_axes();
  ASSERT_TRUE(axes.hfov_deg_at_zoom_min && axes.hfov_deg_at_zoom_max);
  const double wide = 2 * std::atan(std::tan(14 * kDeg) * 640 / 360) / kDeg;
  const double tele = 2 * std::atan(std::tan(1.25 * kDeg) * 640 / 360) / kDeg;
  EXPECT_NEAR(*axes.hfov_deg_at_zoom_min, wide, 0.051);
  EXPECT_NEAR(*axes.hfov_deg_at_zoom_max, tele, 0.051);
  // The sign convention end to end: the driver's own maps, no calibration, give camsim's view.
  ASSERT_TRUE(axes.pan && axes.tilt);
  EXPECT_NEAR(axes.pan->angle_at_min, std::numbers::pi, 1e-12);  // native -180
  EXPECT_NEAR(axes.tilt->angle_at_min, -std::numbers::pi / 2, 1e-12);
  PtzReading r;
  ASSERT_TRUE(cam.read(r, in(3s)).ok());
  EXPECT_FALSE(r.moving);
  ptzcov::drivers::Calibration cal = scene_.cameras[0].cal;
  cal.pan = *axes.pan;
  cal.tilt = *axes.tilt;
  const Eigen::Vector3d v = ptzcov::drivers::direction(cal, r.pose.pan, r.pose.tilt);
  const Eigen::Vector3d expected = scene_.cameras[0].direction.normalized();
  EXPECT_LT((v - expected).norm(), 1e-4) << v.transpose() << " vs " << expected.transpose();
  const auto truth = server_->device(0)->position();
  EXPECT_NEAR(r.pose.pan, truth.pan, 1e-4);
  EXPECT_NEAR(r.pose.tilt, truth.tilt, 1e-4);
  EXPECT_NEAR(r.pose.zoom, truth.zoom, 0.5);
}

TEST_F(VapixCamsim, MovesAndSettlesAtTheTarget) {
  VapixCamera cam(config(0));
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  MoveRequest m;
  m.pan = 45.0;
  m.tilt = -30.0;
  m.zoom = 5000.0;
  const auto s = cam.absolute_move(m, in(3s));
  ASSERT_TRUE(s.ok()) << s.message;
  ptzcov::drivers::SettleOptions opt;
  opt.poll_interval = std::chrono::duration<double>(0.05);
  const auto result = ptzcov::drivers::settle(cam, in(10s), opt);
  ASSERT_TRUE(result.settled()) << result.status.message;
  EXPECT_NEAR(result.reading.pose.pan, 45.0, 1e-3);
  EXPECT_NEAR(result.reading.pose.tilt, -30.0, 1e-3);
  EXPECT_EQ(result.reading.pose.zoom, 5000.0);
  const auto truth = server_->device(0)->position();
  EXPECT_NEAR(truth.pan, 45.0, 1e-9);
  EXPECT_NEAR(truth.zoom, 5000.0, 1e-9);
}

TEST_F(VapixCamsim, StalePositionIsNotTakenForArrival) {
  VapixCamera cam(config(0));
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  MoveRequest m;
  m.pan = 120.0;  // ~128 degrees from the initial pan: about a second at 120 degrees/s
  ASSERT_TRUE(cam.absolute_move(m, in(3s)).ok());
  PtzReading prev, r;
  bool have_prev = false;
  int stale_while_moving = 0, polls = 0;
  for (; polls < 200; ++polls) {
    ASSERT_TRUE(cam.read(r, in(3s)).ok());
    if (have_prev && r.pose.pan == prev.pose.pan && std::abs(r.pose.pan - 120.0) > 1.0) {
      // A repeated answer mid-move: the driver must still say moving.
      EXPECT_TRUE(r.moving) << "poll " << polls << " at pan " << r.pose.pan;
      ++stale_while_moving;
    }
    if (!r.moving) break;
    prev = r;
    have_prev = true;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GE(stale_while_moving, 2) << "the quirk did not show in " << polls << " polls";
  EXPECT_FALSE(r.moving);
  EXPECT_NEAR(r.pose.pan, 120.0, 1e-3);
}

TEST_F(VapixCamsim, SnapshotDecodes) {
  VapixCamera cam(config(0));
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  std::vector<std::uint8_t> jpeg;
  const auto s = cam.snapshot(jpeg, in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  const cv::Mat image = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 360);
  // An HTML page instead of the image is refused with the reason.
  ASSERT_TRUE(fault(0, R"({"snapshot": "html"})"));
  const auto bad = cam.snapshot(jpeg, in(5s));
  EXPECT_EQ(bad.code, StatusCode::kBadResponse);
  EXPECT_NE(bad.message.find("not a JPEG"), std::string::npos) << bad.message;
}

TEST_F(VapixCamsim, WrongPasswordIsAuthFailed) {
  VapixCamera cam(config(0, "wrong"));
  const auto s = cam.connect(in(5s));
  EXPECT_EQ(s.code, StatusCode::kAuthFailed) << s.message;
  EXPECT_EQ(s.http_status, 401);
  EXPECT_EQ(cam.failed_step(), "param.cgi");
}

TEST_F(VapixCamsim, BasicOnlyRefusedUnlessAllowed) {
  VapixCamera refused(config(2));
  const auto s = refused.connect(in(5s));
  EXPECT_EQ(s.code, StatusCode::kAuthFailed) << s.message;
  EXPECT_NE(s.message.find("Basic"), std::string::npos) << s.message;
  auto c = config(2);
  c.basic = ptzcov::http::BasicPolicy::kAllow;
  VapixCamera allowed(c);
  const auto ok = allowed.connect(in(5s));
  ASSERT_TRUE(ok.ok()) << ok.message;
  EXPECT_EQ(allowed.auth_in_use(), "Basic");
  EXPECT_EQ(allowed.device_info().manufacturer, "ptzcov");  // the scene's default identity
}

TEST_F(VapixCamsim, SilentMidMoveTimesOut) {
  VapixCamera cam(config(0));
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  MoveRequest m;
  m.pan = -150.0;
  ASSERT_TRUE(cam.absolute_move(m, in(3s)).ok());
  ASSERT_TRUE(fault(0, R"({"silent": true})"));
  const auto start = Clock::now();
  PtzReading r;
  const auto s = cam.read(r, in(1s));
  const double took = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(s.code, StatusCode::kTimeout) << s.message;
  EXPECT_LT(took, 3.0);
  EXPECT_NE(s.message.find("query=position"), std::string::npos) << s.message;
}

TEST_F(VapixCamsim, StuckMovingNeverSettles) {
  VapixCamera cam(config(0));
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  ASSERT_TRUE(fault(0, R"({"stuck_moving": true})"));
  ptzcov::drivers::SettleOptions opt;
  opt.poll_interval = std::chrono::duration<double>(0.05);
  const auto result = ptzcov::drivers::settle(cam, in(1.0s), opt);
  EXPECT_EQ(result.status.code, StatusCode::kTimeout) << result.status.message;
}

TEST_F(VapixCamsim, NoPositionIsABadResponse) {
  VapixCamera cam(config(0));
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  ASSERT_TRUE(fault(0, R"({"no_position": true})"));
  PtzReading r;
  const auto s = cam.read(r, in(3s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse);
  EXPECT_EQ(s.message, "query=position: an empty body (no key=value lines)");
}

TEST_F(VapixCamsim, ZoomOnlyUnit) {
  VapixCamera cam(config(1));
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_FALSE(cam.ranges().pan.present());
  EXPECT_FALSE(cam.ranges().tilt.present());
  EXPECT_TRUE(cam.ranges().zoom.present());
  const auto axes = cam.device_axes();
  EXPECT_FALSE(axes.pan);
  EXPECT_FALSE(axes.tilt);
  EXPECT_TRUE(axes.hfov_deg_at_zoom_min);
  MoveRequest pan;
  pan.pan = 10.0;
  const auto refused = cam.absolute_move(pan, in(3s));
  EXPECT_EQ(refused.code, StatusCode::kUnsupported) << refused.message;
  MoveRequest zoom;
  zoom.zoom = 3000.0;
  ASSERT_TRUE(cam.absolute_move(zoom, in(3s)).ok());
  ptzcov::drivers::SettleOptions opt;
  opt.poll_interval = std::chrono::duration<double>(0.05);
  const auto result = ptzcov::drivers::settle(cam, in(10s), opt);
  ASSERT_TRUE(result.settled()) << result.status.message;
  EXPECT_EQ(result.reading.pose.zoom, 3000.0);
}

// camsim's VAPIX answers as recorded units do: errors with HTTP 200 (the Basic-only camera
// takes a hand-made Authorization header).
TEST_F(VapixCamsim, CamsimErrorBodies) {
  const std::vector<std::pair<std::string, std::string>> auth = {
      {"Authorization", "Basic " + ptzcov::soap::base64_encode("admin:ptzcov-demo")}};
  auto r =
      camsim_test::request(base_ + 2, "GET", "/axis-cgi/com/ptz.cgi?camera=1&pan=200", {}, auth);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, "Error: pan=200 is outside -180 .. 180\n");
  r = camsim_test::request(base_ + 2, "GET", "/axis-cgi/param.cgi?action=list&group=root.Nope", {},
                           auth);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->body, "# Error: Error -1 getting param in group 'root.Nope'\n");
  r = camsim_test::request(base_ + 2, "GET", "/axis-cgi/param.cgi?action=list&group=root.PTZ.Limit",
                           {}, auth);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->body,
            "root.PTZ.Limit.L1.MaxPan=180\nroot.PTZ.Limit.L1.MinPan=-180\n"
            "root.PTZ.Limit.L1.MaxTilt=0\nroot.PTZ.Limit.L1.MinTilt=-90\n"
            "root.PTZ.Limit.L1.MaxFieldAngle=478\nroot.PTZ.Limit.L1.MinFieldAngle=44\n"
            "root.PTZ.Limit.L1.MaxZoom=9999\nroot.PTZ.Limit.L1.MinZoom=1\n");
  r = camsim_test::request(base_ + 2, "GET", "/axis-cgi/com/ptz.cgi?query=position", {});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  ASSERT_TRUE(r->header("WWW-Authenticate"));
  EXPECT_EQ(*r->header("WWW-Authenticate"), "Basic realm=\"camsim-axis-basic\"");
}

// The scene's checks of a VAPIX camera, each naming the field.
nlohmann::json scene_json() {
  std::ifstream in(kScene);
  return nlohmann::json::parse(in);
}

std::string scene_error(const nlohmann::json& j) {
  try {
    ptzcov::camsim::parse_scene(j);
  } catch (const ptzcov::camsim::SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(VapixScene, ChecksNameTheField) {
  auto j = scene_json();
  j["cameras"][0]["pan"]["angle_deg"] = {-180, 180};
  EXPECT_NE(scene_error(j).find("cameras[0].pan.angle_deg: a VAPIX pan is degrees clockwise"),
            std::string::npos)
      << scene_error(j);
  j = scene_json();
  j["cameras"][0]["tilt"]["angle_deg"] = {-45, 0};
  EXPECT_NE(scene_error(j).find("cameras[0].tilt.angle_deg"), std::string::npos) << scene_error(j);
  j = scene_json();
  j["cameras"][1]["zoom"]["native"] = {0, 1};
  EXPECT_NE(scene_error(j).find("cameras[1].zoom.native: a VAPIX zoom is within 1 .. 9999"),
            std::string::npos)
      << scene_error(j);
  j = scene_json();
  j["cameras"][0]["protocol_options"]["bogus"] = 1;
  EXPECT_NE(scene_error(j).find("cameras[0].protocol_options.bogus: unknown VAPIX option"),
            std::string::npos)
      << scene_error(j);
  j = scene_json();
  j["cameras"][0]["protocol_options"]["stale_position_polls"] = 11;
  EXPECT_NE(scene_error(j).find("cameras[0].protocol_options.stale_position_polls: must be"),
            std::string::npos)
      << scene_error(j);
  j = scene_json();
  j["cameras"][2]["protocol_options"]["auth"] = "ntlm";
  EXPECT_NE(scene_error(j).find("cameras[2].protocol_options.auth: must be"), std::string::npos)
      << scene_error(j);
  EXPECT_EQ(scene_error(scene_json()), "(no error)");
}

}  // namespace
