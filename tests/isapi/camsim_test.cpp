// IsapiCamera against camsim's ISAPI personality, in process over loopback sockets: probe
// values, moves (the 0/360 seam the short way), snapshots, auth, silence, error bodies; and the
// personality's scene checks.
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ptzcov/camsim/server.hpp"
#include "ptzcov/drivers/settle.hpp"
#include "ptzcov/http/http_client.hpp"
#include "ptzcov/isapi/isapi_camera.hpp"

namespace {

using ptzcov::drivers::Clock;
using ptzcov::drivers::StatusCode;
using std::chrono::milliseconds;
using std::chrono::seconds;
constexpr double kDeg = std::numbers::pi / 180.0;
const char* const kScene = PTZCOV_SOURCE_DIR "/tests/isapi/isapi-scene.json";

nlohmann::json scene_json() {
  std::ifstream in(kScene);
  return nlohmann::json::parse(in);
}

class IsapiCamsim : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = ptzcov::camsim::load_scene(kScene);
    std::mt19937 rng(std::random_device{}());
    for (int attempt = 0; attempt < 10 && !server_; ++attempt) {
      // Below the kernel's ephemeral range, where the tests' client connections take their ports.
      base_ = std::uniform_int_distribution<int>(20000, 32000)(rng);
      try {
        server_ = std::make_unique<ptzcov::camsim::Server>(
            scene_, ptzcov::camsim::ServerOptions{"127.0.0.1", base_, {}, 2, {}});
      } catch (const std::runtime_error&) {
        server_.reset();  // lost a race for the port
      }
    }
    ASSERT_TRUE(server_);
    server_->start();
  }
  void TearDown() override {
    if (server_) server_->stop();
  }

  ptzcov::isapi::IsapiConfig config(int cam = 0, const char* password = "ptzcov-demo") {
    ptzcov::isapi::IsapiConfig c;
    c.url = "http://127.0.0.1:" + std::to_string(base_ + cam);
    c.username = "admin";
    c.password = password;
    c.channel = cam == 1 ? 2 : 1;
    return c;
  }

  static Clock::time_point in(milliseconds ms) { return Clock::now() + ms; }

  int fault(int cam, const std::string& json) {
    ptzcov::http::HttpClient client;
    ptzcov::http::HttpRequest r;
    r.method = "POST";
    r.host = "127.0.0.1";
    r.port = static_cast<std::uint16_t>(base_ + cam);
    r.target = "/camsim/fault";
    r.headers = {{"Content-Type", "application/json"}};
    r.body = json;
    return client.send(r, in(seconds(5))).response.status;
  }

  ptzcov::drivers::PtzReading settled(ptzcov::isapi::IsapiCamera& cam) {
    ptzcov::drivers::SettleOptions o;
    o.tolerance = 0.5;
    o.poll_interval = milliseconds(50);
    const auto r = ptzcov::drivers::settle(cam, in(seconds(10)), o);
    EXPECT_TRUE(r.settled()) << r.status.message;
    return r.reading;
  }

  ptzcov::camsim::Scene scene_;
  std::unique_ptr<ptzcov::camsim::Server> server_;
  int base_ = 0;
};

TEST_F(IsapiCamsim, ConnectReportsTheDeviceItsRangesAndMountFrameAxes) {
  ptzcov::isapi::IsapiCamera cam(config());
  const auto s = cam.connect(in(seconds(5)));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(cam.failed_step().empty());
  EXPECT_EQ(cam.device_info().manufacturer, "hikvision");
  EXPECT_EQ(cam.device_info().model, "camsim DS-2DE-like");
  EXPECT_EQ(cam.device_info().firmware, "V5.8.0");
  EXPECT_EQ(cam.device_info().serial, "CAMSIM-ISAPI-0001");
  EXPECT_EQ(cam.ranges().pan.min, 0.0);
  EXPECT_EQ(cam.ranges().pan.max, 3600.0);
  EXPECT_EQ(cam.ranges().tilt.min, -50.0);
  EXPECT_EQ(cam.ranges().tilt.max, 900.0);
  EXPECT_EQ(cam.ranges().zoom.min, 10.0);
  EXPECT_EQ(cam.ranges().zoom.max, 250.0);
  EXPECT_NE(cam.auth_in_use().find("SHA-256"), std::string::npos) << cam.auth_in_use();
  EXPECT_EQ(cam.snapshot_uri(),
            "http://127.0.0.1:" + std::to_string(base_) + "/ISAPI/Streaming/channels/101/picture");
  // The device's own axes are the scene's calibration: no calibration needed.
  const auto axes = cam.device_axes();
  ASSERT_TRUE(axes.pan && axes.tilt);
  const auto& cal = scene_.cameras[0].cal;
  EXPECT_NEAR(axes.pan->angle_at_min, cal.pan.angle_at_min, 1e-12);
  EXPECT_NEAR(axes.pan->angle_at_max, cal.pan.angle_at_max, 1e-12);
  EXPECT_NEAR(axes.pan->angle_at_max, -2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(axes.tilt->angle_at_min, 5 * kDeg, 1e-12);
  EXPECT_NEAR(axes.tilt->angle_at_max, cal.tilt.angle_at_max, 1e-12);
  EXPECT_FALSE(axes.hfov_deg_at_zoom_min);
  // The first reading is the scene's initial pose, rounded to tenths.
  ptzcov::drivers::PtzReading r;
  ASSERT_TRUE(cam.read(r, in(seconds(2))).ok());
  const auto& init = scene_.cameras[0].initial;
  EXPECT_NEAR(r.pose.pan, std::fmod(init.pan + 3600.0, 3600.0), 0.51);
  EXPECT_NEAR(r.pose.tilt, init.tilt, 0.51);
  EXPECT_NEAR(r.pose.zoom, init.zoom, 0.51);
  EXPECT_FALSE(r.moving);
}

TEST_F(IsapiCamsim, MovesAndReadsBackIncludingAnUnrequestedAxisHeld) {
  ptzcov::isapi::IsapiCamera cam(config());
  ASSERT_TRUE(cam.connect(in(seconds(5))).ok());
  ASSERT_TRUE(cam.absolute_move({900.0, 450.0, 100.0}, in(seconds(2))).ok());
  ptzcov::drivers::PtzReading first;
  ASSERT_TRUE(cam.read(first, in(seconds(2))).ok());
  EXPECT_TRUE(first.moving);  // 90 degrees at 120 deg/s take 0.75 s
  auto r = settled(cam);
  EXPECT_NEAR(r.pose.pan, 900.0, 1.0);
  EXPECT_NEAR(r.pose.tilt, 450.0, 1.0);
  EXPECT_NEAR(r.pose.zoom, 100.0, 1.0);
  EXPECT_FALSE(r.moving);
  // Tilt only: pan and zoom are filled from a fresh read and stay.
  ASSERT_TRUE(cam.absolute_move({std::nullopt, 200.0, std::nullopt}, in(seconds(2))).ok());
  r = settled(cam);
  EXPECT_NEAR(r.pose.pan, 900.0, 1.0);
  EXPECT_NEAR(r.pose.tilt, 200.0, 1.0);
  EXPECT_NEAR(r.pose.zoom, 100.0, 1.0);
  const auto sim = server_->device(0)->position();
  EXPECT_NEAR(sim.pan, 900.0, 0.5);
  EXPECT_NEAR(sim.tilt, 200.0, 0.5);
  // Out of the advertised range: refused before anything is sent.
  const auto s = cam.absolute_move({std::nullopt, 950.0, std::nullopt}, in(seconds(2)));
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument) << s.message;
}

TEST_F(IsapiCamsim, CrossesTheSeamTheShortWayAndTreats3600As0) {
  ptzcov::isapi::IsapiCamera cam(config());
  ASSERT_TRUE(cam.connect(in(seconds(5))).ok());
  ASSERT_TRUE(cam.absolute_move({3550.0, 300.0, 10.0}, in(seconds(2))).ok());
  auto r = settled(cam);
  EXPECT_NEAR(r.pose.pan, 3550.0, 1.0);
  ASSERT_TRUE(cam.absolute_move({50.0, std::nullopt, std::nullopt}, in(seconds(2))).ok());
  r = settled(cam);
  EXPECT_NEAR(r.pose.pan, 50.0, 1.0);
  // The simulator's unwrapped azimuth went up through 3600 (10 degrees), not down (350).
  EXPECT_NEAR(server_->device(0)->position().pan, 3650.0, 0.5);
  ASSERT_TRUE(cam.absolute_move({3600.0, std::nullopt, std::nullopt}, in(seconds(2))).ok());
  r = settled(cam);
  EXPECT_NEAR(r.pose.pan, 0.0, 1.0);
  EXPECT_GE(r.pose.pan, 0.0);
  EXPECT_LT(r.pose.pan, 3600.0);
}

TEST_F(IsapiCamsim, SnapshotDecodesAtTheSceneSize) {
  ptzcov::isapi::IsapiCamera cam(config());
  ASSERT_TRUE(cam.connect(in(seconds(5))).ok());
  std::vector<std::uint8_t> jpeg;
  const auto s = cam.snapshot(jpeg, in(seconds(10)));
  ASSERT_TRUE(s.ok()) << s.message;
  const cv::Mat img = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 360);
  ASSERT_EQ(fault(0, R"({"snapshot": "html"})"), 200);
  const auto bad = cam.snapshot(jpeg, in(seconds(10)));
  EXPECT_EQ(bad.code, StatusCode::kBadResponse) << bad.message;
  EXPECT_NE(bad.message.find("not a JPEG"), std::string::npos) << bad.message;
}

TEST_F(IsapiCamsim, WrongPasswordIsAuthFailedAtDeviceInfo) {
  ptzcov::isapi::IsapiCamera cam(config(0, "wrong"));
  const auto s = cam.connect(in(seconds(5)));
  EXPECT_EQ(s.code, StatusCode::kAuthFailed) << s.message;
  EXPECT_EQ(s.http_status, 401);
  EXPECT_EQ(cam.failed_step(), "deviceInfo");
}

TEST_F(IsapiCamsim, SilentMidMoveTimesOutWithinTheDeadline) {
  ptzcov::isapi::IsapiCamera cam(config());
  ASSERT_TRUE(cam.connect(in(seconds(5))).ok());
  ASSERT_TRUE(cam.absolute_move({1800.0, 600.0, 200.0}, in(seconds(2))).ok());
  ASSERT_EQ(fault(0, R"({"silent": true})"), 200);
  ptzcov::drivers::PtzReading r;
  const auto t0 = Clock::now();
  const auto s = cam.read(r, t0 + milliseconds(400));
  const auto took = Clock::now() - t0;
  EXPECT_EQ(s.code, StatusCode::kTimeout) << s.message;
  EXPECT_LT(took, milliseconds(1400));
}

TEST_F(IsapiCamsim, ErrorBodiesBecomeClearStatuses) {
  ptzcov::isapi::IsapiCamera cam(config());
  ASSERT_TRUE(cam.connect(in(seconds(5))).ok());
  ASSERT_EQ(fault(0, R"({"soap_fault": {"code": "Sender", "subcode": "notSupport",
                         "reason": "Invalid Operation", "operations": ["absolute"]}})"),
            200);
  auto s = cam.absolute_move({100.0, 100.0, 20.0}, in(seconds(2)));
  EXPECT_EQ(s.code, StatusCode::kUnsupported) << s.message;
  EXPECT_EQ(s.http_status, 400);
  EXPECT_EQ(s.fault_code, "4");
  EXPECT_EQ(s.fault_subcode, "notSupport");
  EXPECT_EQ(s.message,
            "absolute_move: camera answered statusCode 4 (Invalid Operation, notSupport) with "
            "HTTP 400");
  ptzcov::drivers::PtzReading r;
  EXPECT_TRUE(cam.read(r, in(seconds(2))).ok());  // other operations unaffected
  ASSERT_EQ(fault(0, R"({"soap_fault": {"code": "Receiver", "reason": "Device Error",
                         "operations": ["status"]}})"),
            200);
  s = cam.read(r, in(seconds(2)));
  EXPECT_EQ(s.code, StatusCode::kHttpError) << s.message;
  EXPECT_EQ(s.fault_subcode, "deviceError");
  EXPECT_EQ(s.http_status, 500);

  // camsim's own validation, below the driver's range check: a raw out-of-range PUT.
  ptzcov::http::AuthClient raw({"admin", "ptzcov-demo"}, {});
  ptzcov::http::HttpResponse out;
  ptzcov::http::Url url{"http", "127.0.0.1", static_cast<std::uint16_t>(base_),
                        "/ISAPI/PTZCtrl/channels/1/absolute"};
  s = raw.send("absolute", url, "PUT",
               "<PTZData><AbsoluteHigh><elevation>0</elevation><azimuth>4000</azimuth>"
               "<absoluteZoom>10</absoluteZoom></AbsoluteHigh></PTZData>",
               "application/xml", out, in(seconds(2)));
  EXPECT_EQ(out.status, 400);
  ptzcov::isapi::ResponseStatus rs;
  std::string error;
  ASSERT_TRUE(ptzcov::isapi::parse_response_status(out.body, rs, error)) << error;
  EXPECT_EQ(rs.status_code, 6);
  EXPECT_EQ(rs.sub_status_code, "badParameters");
  s = raw.send("absolute", url, "PUT", "<PTZData><AbsoluteHigh>", "application/xml", out,
               in(seconds(2)));
  ASSERT_TRUE(ptzcov::isapi::parse_response_status(out.body, rs, error)) << error;
  EXPECT_EQ(rs.sub_status_code, "badXmlFormat");
  s = raw.send(
      "status",
      {"http", "127.0.0.1", static_cast<std::uint16_t>(base_), "/ISAPI/PTZCtrl/channels/1/status"},
      "PUT", "<PTZData/>", "application/xml", out, in(seconds(2)));
  EXPECT_EQ(out.status, 403);
  ASSERT_TRUE(ptzcov::isapi::parse_response_status(out.body, rs, error)) << error;
  EXPECT_EQ(rs.sub_status_code, "methodNotAllowed");
}

TEST_F(IsapiCamsim, PositionFaults) {
  ptzcov::isapi::IsapiCamera cam(config());
  ASSERT_TRUE(cam.connect(in(seconds(5))).ok());
  ASSERT_EQ(fault(0, R"({"no_position": true})"), 200);
  ptzcov::drivers::PtzReading r;
  auto s = cam.read(r, in(seconds(2)));
  EXPECT_EQ(s.code, StatusCode::kBadResponse);
  EXPECT_EQ(s.message,
            "PTZ status: PTZStatus has no AbsoluteHigh/azimuth, but the camera advertises it");
  ASSERT_EQ(fault(0, R"({"stuck_moving": true})"), 200);
  int moving = 0;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(cam.read(r, in(seconds(2))).ok());
    moving += r.moving ? 1 : 0;
  }
  EXPECT_GE(moving, 3);  // the first may follow the failed read; every later one changed
  ptzcov::drivers::SettleOptions o;
  o.poll_interval = milliseconds(20);
  const auto st = ptzcov::drivers::settle(cam, in(milliseconds(500)), o);
  EXPECT_EQ(st.status.code, StatusCode::kTimeout);
}

TEST_F(IsapiCamsim, UnNamespacedBodiesOnChannelTwoAndStop) {
  ptzcov::isapi::IsapiCamera cam(config(1));
  const auto s = cam.connect(in(seconds(5)));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.device_info().serial, "CAMSIM-ISAPI-0002");
  EXPECT_NE(cam.snapshot_uri().find("/ISAPI/Streaming/channels/201/picture"), std::string::npos);
  ASSERT_TRUE(cam.absolute_move({1800.0, 800.0, 250.0}, in(seconds(2))).ok());
  ASSERT_TRUE(cam.stop(in(seconds(2))).ok());
  const auto r = settled(cam);
  const auto sim = server_->device(1)->position();
  EXPECT_NEAR(r.pose.pan, std::fmod(sim.pan + 3600.0, 3600.0), 1.0);
  EXPECT_GT(std::abs(r.pose.zoom - 250.0), 10.0);  // stopped well before the zoom's end
  std::vector<std::uint8_t> jpeg;
  EXPECT_TRUE(cam.snapshot(jpeg, in(seconds(10))).ok());
  // This camera puts its error bodies under HTTP 200: still an error, the same one.
  ASSERT_EQ(fault(1, R"({"soap_fault": {"code": "Sender", "subcode": "badParameters",
                         "reason": "Invalid Operation", "operations": ["absolute"]}})"),
            200);
  const auto e = cam.absolute_move({100.0, 100.0, 20.0}, in(seconds(2)));
  EXPECT_EQ(e.code, StatusCode::kInvalidArgument) << e.message;
  EXPECT_EQ(e.http_status, 200);
  EXPECT_EQ(e.message,
            "absolute_move: camera answered statusCode 4 (Invalid Operation, badParameters) "
            "with HTTP 200");
  // Channel 1 does not exist on this camera.
  auto c = config(1);
  c.channel = 1;
  ptzcov::isapi::IsapiCamera wrong(c);
  const auto w = wrong.connect(in(seconds(5)));
  EXPECT_EQ(w.code, StatusCode::kUnsupported) << w.message;
  EXPECT_EQ(wrong.failed_step(), "capabilities");
}

TEST_F(IsapiCamsim, AZoomOnlyHeadAdvertisesNoPanTiltAndMovesItsZoom) {
  ptzcov::isapi::IsapiCamera cam(config(2));
  const auto s = cam.connect(in(seconds(5)));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_FALSE(cam.ranges().pan.present());
  EXPECT_FALSE(cam.ranges().tilt.present());
  EXPECT_EQ(cam.ranges().zoom.max, 250.0);
  const auto axes = cam.device_axes();
  EXPECT_FALSE(axes.pan || axes.tilt);
  const auto before = server_->device(2)->position();
  ASSERT_TRUE(cam.absolute_move({std::nullopt, std::nullopt, 200.0}, in(seconds(2))).ok());
  const auto r = settled(cam);
  EXPECT_NEAR(r.pose.zoom, 200.0, 1.0);
  const auto after = server_->device(2)->position();
  EXPECT_NEAR(after.pan, before.pan, 1e-9);  // the values sent for pan/tilt were held, not moved
  EXPECT_NEAR(after.tilt, before.tilt, 1e-9);
  const auto pan = cam.absolute_move({100.0, std::nullopt, std::nullopt}, in(seconds(2)));
  EXPECT_EQ(pan.code, StatusCode::kUnsupported) << pan.message;
}

// The scene checks (no sockets).
TEST(IsapiScene, NativeUnitsAreIsapisOrTheFieldIsNamed) {
  const std::pair<std::function<void(nlohmann::json&)>, std::string> cases[] = {
      {[](nlohmann::json& c) {
         c["pan"]["angle_deg"] = {0, 360};
       },
       "cameras[0].pan.angle_deg"},
      {[](nlohmann::json& c) {
         c["pan"]["native"] = {-1800, 1800};
         c["pan"]["angle_deg"] = {180, -180};
       },
       "cameras[0].pan.native"},
      {[](nlohmann::json& c) {
         c["tilt"]["angle_deg"] = {-5, 90};
       },
       "cameras[0].tilt.angle_deg"},
      {[](nlohmann::json& c) {
         c["zoom"]["native"] = {0, 1};
       },
       "cameras[0].zoom.native"},
      {[](nlohmann::json& c) {
         c["protocol_options"] = {{"chanel", 1}};
       },
       "cameras[0].protocol_options.chanel"},
      {[](nlohmann::json& c) {
         c["protocol_options"] = {{"namespace", "ver30"}};
       },
       "cameras[0].protocol_options.namespace"},
  };
  for (const auto& [edit, field] : cases) {
    nlohmann::json j = scene_json();
    edit(j["cameras"][0]);
    try {
      (void)ptzcov::camsim::parse_scene(j);
      ADD_FAILURE() << "accepted; expected an error naming " << field;
    } catch (const ptzcov::camsim::SceneError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field + ":", 0), 0u) << e.what();
    }
  }
  EXPECT_NO_THROW((void)ptzcov::camsim::parse_scene(scene_json()));
}

}  // namespace
