// The simulated cameras over real loopback sockets: auth, motion, faults, snapshots, abuse.
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "http_client.hpp"
#include "ptzcov/camsim/server.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/http_digest.hpp"
#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/wsse.hpp"

namespace {

using camsim_test::Reply;
using std::chrono::milliseconds;
using std::chrono::system_clock;

constexpr const char* kUser = "admin";
constexpr const char* kPassword = "ptzcov-demo";

class CamsimServer : public ::testing::Test {
 protected:
  void SetUp() override { start({}); }

  void start(std::vector<std::size_t> only) {
    scene_ = ptzcov::camsim::load_scene(PTZCOV_SOURCE_DIR "/config/demo-scene.json");
    for (int attempt = 0; attempt < 5 && !server_; ++attempt) {
      base_ = camsim_test::free_port_base(3);
      try {
        server_ = std::make_unique<ptzcov::camsim::Server>(
            scene_, ptzcov::camsim::ServerOptions{"127.0.0.1", base_, only, 2,
                                                  [this] { return sim_time_.load(); }});
      } catch (const std::runtime_error&) {
        server_.reset();  // lost a race for the port: pick another base
      }
    }
    ASSERT_TRUE(server_);
    server_->start();
  }

  // The camera's clock (its scene offset applied), as a well-behaved client learns it.
  system_clock::time_point camera_now(std::size_t cam) {
    return system_clock::now() +
           std::chrono::duration_cast<system_clock::duration>(
               std::chrono::duration<double>(scene_.cameras[cam].clock_offset_s));
  }

  std::string wsse(std::size_t cam, const char* password = kPassword,
                   std::optional<system_clock::time_point> created = std::nullopt) {
    return ptzcov::soap::security_header_xml(
        ptzcov::soap::make_username_token(kUser, password, created ? *created : camera_now(cam)));
  }

  std::optional<Reply> soap(std::size_t cam, const std::string& body_xml,
                            const std::string& header_xml,
                            const char* path = "/onvif/ptz_service") {
    return camsim_test::request(base_ + static_cast<int>(cam), "POST", path,
                                ptzcov::soap::build_envelope(body_xml, header_xml),
                                {{"Content-Type", "application/soap+xml; charset=utf-8"}});
  }

  std::optional<Reply> authed(std::size_t cam, const std::string& body_xml,
                              const char* path = "/onvif/ptz_service") {
    return soap(cam, body_xml, wsse(cam), path);
  }

  static ptzcov::soap::SoapMessage parse(const Reply& r) {
    return ptzcov::soap::parse_envelope(r.body);
  }

  std::optional<Reply> control(std::size_t cam, const char* method, const std::string& body = {}) {
    return camsim_test::request(base_ + static_cast<int>(cam), method, "/camsim/fault", body,
                                {{"Content-Type", "application/json"}});
  }

  struct Status {
    double pan, tilt, zoom;
    std::string pan_tilt, zoom_status;
  };
  Status status(std::size_t cam) {
    const auto r = authed(
        cam, "<tptz:GetStatus><tptz:ProfileToken>Profile_1</tptz:ProfileToken></tptz:GetStatus>");
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no reply");
    const auto m = parse(*r);
    const auto st = m.body_first.child(ptzcov::soap::ns::kPtz, "PTZStatus");
    const auto pos = st.child(ptzcov::soap::ns::kSchema, "Position");
    const auto pt = pos.child(ptzcov::soap::ns::kSchema, "PanTilt");
    const auto ms = st.child(ptzcov::soap::ns::kSchema, "MoveStatus");
    return {std::stod(pt.attr("x").value_or("nan")), std::stod(pt.attr("y").value_or("nan")),
            std::stod(pos.child(ptzcov::soap::ns::kSchema, "Zoom").attr("x").value_or("nan")),
            ms.child(ptzcov::soap::ns::kSchema, "PanTilt").trimmed_text(),
            ms.child(ptzcov::soap::ns::kSchema, "Zoom").trimmed_text()};
  }

  static std::string move_xml(double pan, double tilt, double zoom,
                              const char* profile = "Profile_1") {
    return std::string("<tptz:AbsoluteMove><tptz:ProfileToken>") + profile +
           "</tptz:ProfileToken><tptz:Position><tt:PanTilt x=\"" + std::to_string(pan) + "\" y=\"" +
           std::to_string(tilt) +
           "\" space=\"http://www.onvif.org/ver10/tptz/PanTiltSpaces/PositionGenericSpace\"/>"
           "<tt:Zoom x=\"" +
           std::to_string(zoom) + "\"/></tptz:Position></tptz:AbsoluteMove>";
  }

  static void expect_fault(const std::optional<Reply>& r, int http, const char* code,
                           const char* subcode) {
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->status, http) << r->body;
    const auto m = parse(*r);
    ASSERT_EQ(m.kind, ptzcov::soap::SoapKind::kFault) << r->body;
    EXPECT_EQ(m.fault.code, code);
    EXPECT_EQ(m.fault.subcode, subcode);
  }

  ptzcov::camsim::Scene scene_;
  std::atomic<double> sim_time_{0.0};
  int base_ = 0;
  std::unique_ptr<ptzcov::camsim::Server> server_;
};

TEST_F(CamsimServer, SystemDateAndTimeNeedsNoAuthAndReportsTheCamerasClock) {
  const auto r = soap(2, "<tds:GetSystemDateAndTime/>", "", "/onvif/device_service");
  ASSERT_TRUE(r && r->status == 200);
  const auto m = parse(*r);
  const auto utc = m.body_first.descendant(ptzcov::soap::ns::kSchema, "UTCDateTime");
  auto field = [&](const char* parent, const char* name) {
    return std::stoi(utc.child(ptzcov::soap::ns::kSchema, parent)
                         .child(ptzcov::soap::ns::kSchema, name)
                         .trimmed_text());
  };
  std::tm tm{};
  tm.tm_year = field("Date", "Year") - 1900;
  tm.tm_mon = field("Date", "Month") - 1;
  tm.tm_mday = field("Date", "Day");
  tm.tm_hour = field("Time", "Hour");
  tm.tm_min = field("Time", "Minute");
  tm.tm_sec = field("Time", "Second");
  const auto reported = system_clock::from_time_t(timegm(&tm));
  // cam3 runs one hour ahead of true time.
  const double ahead = std::chrono::duration<double>(reported - system_clock::now()).count();
  EXPECT_NEAR(ahead, 3600.0, 5.0);
}

TEST_F(CamsimServer, WsseDigestWithTheCamerasClockIsAccepted) {
  const auto r = authed(2, "<tds:GetDeviceInformation/>", "/onvif/device_service");
  ASSERT_TRUE(r && r->status == 200) << (r ? r->body : "");
  const auto m = parse(*r);
  EXPECT_EQ(m.body_first.child(ptzcov::soap::ns::kDevice, "SerialNumber").trimmed_text(),
            "CAMSIM-0003");
}

TEST_F(CamsimServer, WrongPasswordIsRejectedWithNotAuthorized) {
  expect_fault(soap(0, "<tds:GetDeviceInformation/>", wsse(0, "wrong"), "/onvif/device_service"),
               400, "s:Sender", "ter:NotAuthorized");
}

TEST_F(CamsimServer, StaleCreatedIsRejectedAgainstTheCamerasOwnClock) {
  // cam3's clock is an hour ahead: a token stamped with our clock is stale there...
  expect_fault(soap(2, "<tds:GetDeviceInformation/>", wsse(2, kPassword, system_clock::now()),
                    "/onvif/device_service"),
               400, "s:Sender", "ter:NotAuthorized");
  // ...and one ten minutes old by its own clock too.
  expect_fault(
      soap(2, "<tds:GetDeviceInformation/>",
           wsse(2, kPassword, camera_now(2) - std::chrono::minutes(10)), "/onvif/device_service"),
      400, "s:Sender", "ter:NotAuthorized");
  const auto fresh = soap(2, "<tds:GetDeviceInformation/>", wsse(2), "/onvif/device_service");
  EXPECT_EQ(fresh->status, 200);
}

TEST_F(CamsimServer, ReplayedNonceIsRejected) {
  const std::string header = wsse(1);
  EXPECT_EQ(soap(1, "<tds:GetDeviceInformation/>", header, "/onvif/device_service")->status, 200);
  expect_fault(soap(1, "<tds:GetDeviceInformation/>", header, "/onvif/device_service"), 400,
               "s:Sender", "ter:NotAuthorized");
}

TEST_F(CamsimServer, NoCredentialsGetsDigestChallengesForSha256AndMd5) {
  const auto r = soap(0, "<tds:GetDeviceInformation/>", "", "/onvif/device_service");
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, 401);
  const auto values = r->all("WWW-Authenticate");
  ASSERT_EQ(values.size(), 2u);
  EXPECT_NE(values[0].find("algorithm=SHA-256"), std::string::npos);
  EXPECT_NE(values[1].find("algorithm=MD5"), std::string::npos);
}

// Answers the 401's challenge with `algorithm` and returns the authorised reply.
std::optional<Reply> digest_request(int port, const std::string& body,
                                    ptzcov::soap::DigestAlgorithm algorithm, const char* password,
                                    std::uint32_t nc = 1,
                                    std::string* authorization_out = nullptr) {
  const auto first = camsim_test::request(port, "POST", "/onvif/device_service", body);
  if (!first || first->status != 401) return first;
  std::string joined, error;
  for (const auto& v : first->all("WWW-Authenticate")) joined += (joined.empty() ? "" : ", ") + v;
  auto challenges = ptzcov::soap::parse_www_authenticate(joined, error);
  if (!challenges) return std::nullopt;
  std::erase_if(*challenges, [&](const auto& c) {
    const auto* a = c.param("algorithm");
    return !a || *a != ptzcov::soap::to_string(algorithm);
  });
  const auto chosen = ptzcov::soap::select_digest_challenge(*challenges, error);
  if (!chosen) return std::nullopt;
  const std::string authz = ptzcov::soap::digest_authorization(*chosen, kUser, password, "POST",
                                                               "/onvif/device_service", nc);
  if (authorization_out) *authorization_out = authz;
  return camsim_test::request(port, "POST", "/onvif/device_service", body,
                              {{"Authorization", authz}});
}

TEST_F(CamsimServer, HttpDigestWithSha256AndMd5IsAcceptedAndWrongPasswordIsNot) {
  const std::string body = ptzcov::soap::build_envelope("<tds:GetDeviceInformation/>");
  for (auto alg : {ptzcov::soap::DigestAlgorithm::kSha256, ptzcov::soap::DigestAlgorithm::kMd5}) {
    const auto good = digest_request(base_, body, alg, kPassword);
    ASSERT_TRUE(good.has_value());
    EXPECT_EQ(good->status, 200) << good->body;
    const auto bad = digest_request(base_, body, alg, "nope");
    ASSERT_TRUE(bad.has_value());
    EXPECT_EQ(bad->status, 401);
  }
}

TEST_F(CamsimServer, HttpDigestReplayedNonceCountIsRejected) {
  const std::string body = ptzcov::soap::build_envelope("<tds:GetDeviceInformation/>");
  std::string authz;
  const auto good =
      digest_request(base_, body, ptzcov::soap::DigestAlgorithm::kSha256, kPassword, 1, &authz);
  ASSERT_TRUE(good && good->status == 200);
  const auto replay = camsim_test::request(base_, "POST", "/onvif/device_service", body,
                                           {{"Authorization", authz}});
  ASSERT_TRUE(replay.has_value());
  EXPECT_EQ(replay->status, 401);
}

TEST_F(CamsimServer, AbsoluteMoveIsMovingUntilThePoseIsReachedThenIdle) {
  const Status before = status(0);
  EXPECT_EQ(before.pan_tilt, "IDLE");
  const double pan = 0.5, tilt = -0.25, zoom = 0.75;
  const auto r = authed(0, move_xml(pan, tilt, zoom));
  ASSERT_TRUE(r && r->status == 200) << (r ? r->body : "");
  const auto& cam = scene_.cameras[0];
  const double pan_time = std::abs(pan - before.pan) / cam.pan_speed;
  const double zoom_time = std::abs(zoom - before.zoom) / cam.zoom_speed;
  sim_time_ = 0.5 * pan_time;
  const Status mid = status(0);
  EXPECT_EQ(mid.pan_tilt, "MOVING");
  EXPECT_EQ(mid.zoom_status, "MOVING");
  EXPECT_NEAR(mid.pan, before.pan + 0.5 * (pan - before.pan), 1e-9);
  sim_time_ = 1.01 * std::max({pan_time, zoom_time, std::abs(tilt - before.tilt) / cam.tilt_speed});
  const Status done = status(0);
  EXPECT_EQ(done.pan_tilt, "IDLE");
  EXPECT_EQ(done.zoom_status, "IDLE");
  EXPECT_EQ(done.pan, pan);
  EXPECT_EQ(done.tilt, tilt);
  EXPECT_EQ(done.zoom, zoom);
}

TEST_F(CamsimServer, StopFreezesTheHeadWhereItIs) {
  const Status before = status(1);
  ASSERT_EQ(authed(1, move_xml(0.9, before.tilt, before.zoom))->status, 200);
  sim_time_ = 0.1;
  ASSERT_EQ(
      authed(1, "<tptz:Stop><tptz:ProfileToken>Profile_1</tptz:ProfileToken></tptz:Stop>")->status,
      200);
  sim_time_ = 100.0;
  const Status after = status(1);
  EXPECT_EQ(after.pan_tilt, "IDLE");
  EXPECT_NEAR(after.pan, before.pan + 0.1 * scene_.cameras[1].pan_speed, 1e-9);
}

TEST_F(CamsimServer, OutOfRangeMoveAndBadTokensAreOnvifFaults) {
  const Status before = status(0);
  expect_fault(authed(0, move_xml(1.5, 0.0, 0.5)), 400, "s:Sender", "ter:InvalidArgVal");
  const auto r = authed(0, move_xml(0.0, 0.0, 1.01));
  // The innermost subcode names the reason.
  EXPECT_NE(r->body.find("ter:InvalidPosition"), std::string::npos);
  EXPECT_EQ(status(0).pan, before.pan);
  expect_fault(authed(0, move_xml(0.0, 0.0, 0.5, "nope")), 400, "s:Sender", "ter:InvalidArgVal");
  EXPECT_NE(authed(0, move_xml(0.0, 0.0, 0.5, "nope"))->body.find("ter:NoProfile"),
            std::string::npos);
  const auto node = authed(0, "<tptz:GetNode><tptz:NodeToken>x</tptz:NodeToken></tptz:GetNode>");
  EXPECT_NE(node->body.find("ter:NoEntity"), std::string::npos);
  const auto cfg = authed(0,
                          "<tptz:GetConfigurationOptions><tptz:ConfigurationToken>x</"
                          "tptz:ConfigurationToken></tptz:GetConfigurationOptions>");
  EXPECT_NE(cfg->body.find("ter:NoConfig"), std::string::npos);
  expect_fault(authed(0, "<tptz:GotoHomePosition/>"), 500, "s:Receiver", "ter:ActionNotSupported");
}

TEST_F(CamsimServer, ConfigurationOptionsAdvertiseTheScenesNativeRanges) {
  const auto r = authed(0,
                        "<tptz:GetConfigurationOptions><tptz:ConfigurationToken>PTZConfig_1</"
                        "tptz:ConfigurationToken></tptz:GetConfigurationOptions>");
  ASSERT_EQ(r->status, 200);
  const auto m = parse(*r);
  const auto space =
      m.body_first.descendant(ptzcov::soap::ns::kSchema, "AbsolutePanTiltPositionSpace");
  EXPECT_EQ(space.child(ptzcov::soap::ns::kSchema, "URI").trimmed_text(),
            "http://www.onvif.org/ver10/tptz/PanTiltSpaces/PositionGenericSpace");
  const auto y = space.child(ptzcov::soap::ns::kSchema, "YRange");
  EXPECT_EQ(y.child(ptzcov::soap::ns::kSchema, "Min").trimmed_text(), "-1");
  EXPECT_EQ(y.child(ptzcov::soap::ns::kSchema, "Max").trimmed_text(), "1");
}

TEST_F(CamsimServer, InjectedSoapFaultStuckMovingHttpErrorAndClearing) {
  auto set = control(0, "POST",
                     R"({"soap_fault": {"code": "Receiver", "subcode": "ter:Action",
                         "reason": "motor jammed", "operations": ["AbsoluteMove"]},
                         "stuck_moving": true})");
  ASSERT_TRUE(set && set->status == 200) << (set ? set->body : "");
  expect_fault(authed(0, move_xml(0.1, -0.5, 0.2)), 500, "s:Receiver", "ter:Action");
  EXPECT_EQ(status(0).pan_tilt, "MOVING");  // stuck, though nothing moves
  ASSERT_EQ(control(0, "POST", R"({"http_status": 503})")->status, 200);
  EXPECT_EQ(authed(0, "<tds:GetDeviceInformation/>", "/onvif/device_service")->status, 503);
  ASSERT_EQ(control(0, "DELETE")->status, 200);
  EXPECT_EQ(status(0).pan_tilt, "IDLE");
  EXPECT_EQ(authed(0, move_xml(0.1, -0.5, 0.2))->status, 200);
  // Other cameras were never affected, and bad fault JSON names the field.
  const auto bad = control(1, "POST", R"({"latency_ms": "slow"})");
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("latency_ms: expected an integer in [0, 120000]"), std::string::npos)
      << bad->body;
}

TEST_F(CamsimServer, SilentAndLatencyFaultsMissTheClientsDeadline) {
  const std::string body = ptzcov::soap::build_envelope("<tds:GetSystemDateAndTime/>");
  ASSERT_EQ(control(0, "POST", R"({"silent": true})")->status, 200);
  std::string error;
  EXPECT_FALSE(camsim_test::request(base_, "POST", "/onvif/device_service", body, {},
                                    milliseconds(300), &error));
  EXPECT_EQ(error, "timeout");
  ASSERT_EQ(control(0, "POST", R"({"latency_ms": 3000})")->status, 200);
  EXPECT_FALSE(camsim_test::request(base_, "POST", "/onvif/device_service", body, {},
                                    milliseconds(300), &error));
  EXPECT_EQ(error, "timeout");
  ASSERT_EQ(control(0, "DELETE")->status, 200);
  const auto r = camsim_test::request(base_, "POST", "/onvif/device_service", body, {},
                                      std::chrono::seconds(5), &error);
  ASSERT_TRUE(r.has_value()) << error;
  EXPECT_EQ(r->status, 200);
}

TEST_F(CamsimServer, SnapshotUriServesADigestProtectedJpegOfTheCurrentView) {
  const auto r = authed(
      1, "<trt:GetSnapshotUri><trt:ProfileToken>Profile_1</trt:ProfileToken></trt:GetSnapshotUri>",
      "/onvif/media_service");
  ASSERT_EQ(r->status, 200);
  const std::string uri =
      parse(*r).body_first.descendant(ptzcov::soap::ns::kSchema, "Uri").trimmed_text();
  const std::string prefix = "http://127.0.0.1:" + std::to_string(base_ + 1);
  ASSERT_EQ(uri.rfind(prefix, 0), 0u) << uri;
  const std::string target = uri.substr(prefix.size());
  const auto first = camsim_test::request(base_ + 1, "GET", target);
  ASSERT_EQ(first->status, 401);
  std::string error;
  auto challenges = ptzcov::soap::parse_www_authenticate(first->all("WWW-Authenticate")[0], error);
  const auto chosen = ptzcov::soap::select_digest_challenge(*challenges, error);
  ASSERT_TRUE(chosen.has_value()) << error;
  const auto jpeg = camsim_test::request(
      base_ + 1, "GET", target, {},
      {{"Authorization",
        ptzcov::soap::digest_authorization(*chosen, kUser, kPassword, "GET", target, 1)}});
  ASSERT_EQ(jpeg->status, 200);
  EXPECT_EQ(*jpeg->header("Content-Type"), "image/jpeg");
  ASSERT_GT(jpeg->body.size(), 3u);
  EXPECT_EQ(static_cast<unsigned char>(jpeg->body[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(jpeg->body[1]), 0xD8);
  const std::vector<unsigned char> bytes(jpeg->body.begin(), jpeg->body.end());
  const cv::Mat image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 360);
}

TEST_F(CamsimServer, GarbageOversizeAndNonSoapRequestsNeverTakeTheServerDown) {
  EXPECT_NO_THROW(
      camsim_test::raw_exchange(base_, "\x01\x02 not http at all\r\n\r\n", milliseconds(2000)));
  const std::string huge(ptzcov::camsim::kMaxBodyBytes + 10, 'x');
  const auto big = camsim_test::request(base_, "POST", "/onvif/device_service", huge);
  ASSERT_TRUE(big.has_value());
  EXPECT_EQ(big->status, 413);
  expect_fault(camsim_test::request(base_, "POST", "/onvif/device_service", "<not-soap/>"), 400,
               "s:Sender", "ter:WellFormed");
  expect_fault(camsim_test::request(base_, "POST", "/onvif/device_service", "<<<"), 400, "s:Sender",
               "ter:WellFormed");
  EXPECT_EQ(camsim_test::request(base_, "GET", "/nowhere")->status, 404);
  EXPECT_EQ(camsim_test::request(base_, "GET", "/onvif/device_service")->status, 405);
  // Still serving.
  EXPECT_EQ(soap(0, "<tds:GetSystemDateAndTime/>", "", "/onvif/device_service")->status, 200);
}

class CamsimOnly : public CamsimServer {
 protected:
  void SetUp() override { start({1}); }
};

TEST_F(CamsimOnly, ServesOnlyTheChosenCamerasOnTheirOwnPorts) {
  std::string error;
  EXPECT_FALSE(
      camsim_test::request(base_, "GET", "/camsim/state", {}, {}, milliseconds(500), &error));
  EXPECT_EQ(error, "connect failed");
  const auto r = camsim_test::request(base_ + 1, "GET", "/camsim/state");
  ASSERT_TRUE(r && r->status == 200);
  EXPECT_NE(r->body.find("\"id\":\"cam2\""), std::string::npos);
  EXPECT_EQ(server_->device(0), nullptr);
}

}  // namespace
