// OnvifCamera end to end over loopback against a scripted camera serving the recorded fixtures.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <mutex>

#include "fixtures.hpp"
#include "ptzcov/drivers/settle.hpp"
#include "ptzcov/onvif/onvif_camera.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/http_digest.hpp"
#include "ptzcov/soap/wsse.hpp"
#include "test_server.hpp"

using namespace ptzcov;
using namespace ptzcov::onvif;
using namespace ptzcov::http;
using namespace std::chrono_literals;
using drivers::StatusCode;
using test::ServerReply;
using test::ServerRequest;
using test::TestServer;

namespace {

const std::string kJpeg("\xFF\xD8\xFF\xE0\x00\x10JFIF\x00 fake jpeg", 20);

enum class Auth { kNone, kWsse, kDigest };

// A camera answering each SOAP operation with its fixture, optionally enforcing one auth mode.
struct FakeCamera {
  Auth auth = Auth::kNone;
  soap::DigestAlgorithm algorithm = soap::DigestAlgorithm::kMd5;
  bool bosch = false;
  std::string password = "secret";
  // Replaces the reply for one operation (or the snapshot path "GET").
  std::function<std::optional<ServerReply>(const ServerRequest&)> hook;
  std::mutex mu;
  std::vector<std::string> created;  // WS-Security Created values seen
  // The Digest challenge's nonce and, when set, the whole challenge sent instead of
  // make_digest_challenge's (one with no qop, or none with SHA-256); both under mu.
  std::string nonce = "fixednonce";
  std::string challenge;

  void offer_digest(std::string new_nonce, std::string new_challenge) {
    std::lock_guard lock(mu);
    nonce = std::move(new_nonce);
    challenge = std::move(new_challenge);
  }

  std::string fixture(const std::string& op) {
    if (bosch) {
      static const std::map<std::string, int> kBosch = {{"GetDeviceInformation", 1},
                                                        {"GetSystemDateAndTime", 2},
                                                        {"GetCapabilities", 3},
                                                        {"GetProfiles", 5},
                                                        {"GetSnapshotUri", 10}};
      const auto it = kBosch.find(op);
      return it == kBosch.end() ? std::string() : test::bosch_response(it->second);
    }
    static const std::map<std::string, std::string> kAgsh = {
        {"GetSystemDateAndTime", "GetSystemDateAndTime.xml"},
        {"GetCapabilities", "GetCapabilities.xml"},
        {"GetServices", "GetServices.xml"},
        {"GetDeviceInformation", "GetDeviceInformation.xml"},
        {"GetProfiles", "GetProfiles.xml"},
        {"GetConfigurationOptions", "GetConfigurationOptions.xml"},
        {"GetStatus", "GetStatus.xml"},
        {"AbsoluteMove", "ptz.AbsoluteMove.xml"},
        {"Stop", "ptz.Stop.xml"},
        {"GetSnapshotUri", "GetSnapshotUri.xml"}};
    const auto it = kAgsh.find(op);
    return it == kAgsh.end() ? std::string() : test::agsh(it->second);
  }

  std::optional<ServerReply> check_auth(const ServerRequest& r) {
    if (auth == Auth::kDigest) {
      std::string error;
      std::string current_nonce, current_challenge;
      {
        std::lock_guard lock(mu);
        current_nonce = nonce;
        current_challenge = challenge;
      }
      if (current_challenge.empty())
        current_challenge = soap::make_digest_challenge("cam", current_nonce, algorithm, "opq");
      const auto a = soap::parse_digest_authorization(r.header("Authorization"), error);
      if (!a || a->nonce != current_nonce ||
          !soap::verify_digest_authorization(*a, r.method, password)) {
        ServerReply rep;
        rep.status = 401;
        rep.headers = {{"WWW-Authenticate", "Basic realm=\"cam\", " + current_challenge},
                       {"Content-Type", "text/html"}};
        rep.body = "<html><body>401 Unauthorized</body></html>";
        return rep;
      }
    }
    if (auth == Auth::kWsse && r.method == "POST") {
      std::string error;
      auto m = soap::parse_envelope(r.body);
      const auto t = soap::extract_username_token(m.envelope, error);
      if (t) {
        std::lock_guard lock(mu);
        created.push_back(t->created);
      }
      if (!t || t->username != "admin" || !soap::verify_username_token(*t, password)) {
        return ServerReply::soap(
            soap::build_fault("s:Sender", "ter:NotAuthorized", "Sender not Authorized"), 400);
      }
    }
    return std::nullopt;
  }

  ServerReply operator()(const ServerRequest& r) {
    if (hook) {
      if (auto rep = hook(r)) return *rep;
    }
    if (r.soap_op != "GetSystemDateAndTime") {
      if (auto denied = check_auth(r)) return *denied;
    }
    if (r.method == "GET") {
      ServerReply rep;
      rep.headers = {{"Content-Type", "image/jpeg"}};
      rep.body = kJpeg;
      return rep;
    }
    std::string op = r.soap_op;
    if (op.size() > 0) {
      const std::string body = fixture(op);
      if (!body.empty()) return ServerReply::soap(body);
    }
    return ServerReply::soap(
        soap::build_fault("s:Receiver", "ter:ActionNotSupported", "no such operation: " + op), 400);
  }
};

struct Rig {
  std::shared_ptr<FakeCamera> cam = std::make_shared<FakeCamera>();
  std::unique_ptr<TestServer> server;
  std::vector<std::string> logs;
  std::mutex log_mu;

  void start() {
    auto c = cam;
    server = std::make_unique<TestServer>([c](const ServerRequest& r) { return (*c)(r); });
  }
  OnvifCamera camera(std::string password = "secret", AuthPreference pref = AuthPreference::kAuto,
                     DigestRequirement digest = DigestRequirement::kAny) {
    OnvifConfig cfg;
    cfg.auth = pref;
    cfg.digest = digest;
    cfg.device_url = server->url();
    cfg.username = "admin";
    cfg.password = std::move(password);
    cfg.log = [this](LogLevel, std::string_view m) {
      std::lock_guard lock(log_mu);
      logs.emplace_back(m);
    };
    return OnvifCamera(std::move(cfg));
  }
  std::vector<ServerRequest> requests_for(const std::string& op) const {
    std::vector<ServerRequest> out;
    for (auto& r : server->requests()) {
      if (r.soap_op == op) out.push_back(r);
    }
    return out;
  }
};

drivers::Deadline in(std::chrono::milliseconds d) {
  return drivers::Clock::now() + d;
}

}  // namespace

TEST(OnvifCamera, ConnectsToTheAgshFixtureCameraWithWsSecurity) {
  Rig rig;
  rig.cam->auth = Auth::kWsse;
  rig.start();
  OnvifCamera cam = rig.camera();
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.auth_mode(), AuthMode::kWsse);
  EXPECT_EQ(cam.device_info().manufacturer, "Mockup Manufacturer");
  EXPECT_EQ(cam.profile_token(), "main");
  EXPECT_EQ(cam.ranges().pan.max, 1.0);
  EXPECT_EQ(cam.ranges().tilt.min, 0.0);
  const std::string base = "http://127.0.0.1:" + std::to_string(rig.server->port());
  EXPECT_EQ(cam.ptz_url().to_string(), base + "/onvif/services");  // not 192.168.68.111
  EXPECT_EQ(cam.snapshot_uri(),
            base + "/onvif-cgi/jpg/image.cgi?resolution=800x600&compression=20&camera=1");
  // Camera says 2014-12-24T19:14:37Z: the offset is about -12 years, and Created follows it.
  EXPECT_LT(cam.clock_offset_s(), -11 * 365.0 * 86400);
  ASSERT_FALSE(rig.cam->created.empty());
  EXPECT_EQ(rig.cam->created.front().substr(0, 16), "2014-12-24T19:14");
  // The clock is asked first, without credentials.
  const auto all = rig.server->requests();
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.front().soap_op, "GetSystemDateAndTime");
  EXPECT_EQ(all.front().body.find("Security"), std::string::npos);

  drivers::PtzReading r;
  ASSERT_TRUE(cam.read(r, in(2s)).ok());
  EXPECT_DOUBLE_EQ(r.pose.pan, -0.864665985);
  EXPECT_FALSE(r.moving);
  std::vector<std::uint8_t> jpeg;
  const auto snap = cam.snapshot(jpeg, in(2s));
  ASSERT_TRUE(snap.ok()) << snap.message;
  EXPECT_EQ(jpeg.size(), kJpeg.size());
}

TEST(OnvifCamera, WrongPasswordIsAuthFailedWithTheFault) {
  Rig rig;
  rig.cam->auth = Auth::kWsse;
  rig.start();
  OnvifCamera cam = rig.camera("wrong");
  const auto s = cam.connect(in(5s));
  EXPECT_EQ(s.code, StatusCode::kAuthFailed) << s.message;
  EXPECT_EQ(s.fault_subcode, "ter:NotAuthorized");
  EXPECT_EQ(s.http_status, 400);
  EXPECT_EQ(cam.failed_step(), "GetCapabilities");
}

TEST(OnvifCamera, AnswersDigestChallengesMd5AndSha256) {
  for (const auto alg : {soap::DigestAlgorithm::kMd5, soap::DigestAlgorithm::kSha256}) {
    Rig rig;
    rig.cam->auth = Auth::kDigest;
    rig.cam->algorithm = alg;
    rig.start();
    OnvifCamera cam = rig.camera();
    const auto s = cam.connect(in(5s));
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_EQ(cam.auth_mode(), AuthMode::kDigest);
    // The challenged request was resent with its full body.
    const auto caps = rig.requests_for("GetCapabilities");
    ASSERT_EQ(caps.size(), 2u);
    EXPECT_EQ(caps[0].body, caps[1].body);
    EXPECT_NE(caps[1].header("Authorization").find(std::string(soap::to_string(alg))),
              std::string::npos);
    // Once digest is known, later calls answer preemptively: one request each.
    EXPECT_EQ(rig.requests_for("GetProfiles").size(), 1u);
    std::vector<std::uint8_t> jpeg;
    EXPECT_TRUE(cam.snapshot(jpeg, in(2s)).ok());
  }
  Rig bad;
  bad.cam->auth = Auth::kDigest;
  bad.start();
  OnvifCamera cam = bad.camera("wrong");
  const auto s = cam.connect(in(5s));
  EXPECT_EQ(s.code, StatusCode::kAuthFailed) << s.message;
  EXPECT_EQ(s.http_status, 401);
}

TEST(OnvifCamera, BoschWithoutPtzKeepsTheConfiguredHostAndReportsUnsupported) {
  Rig rig;
  rig.cam->bosch = true;
  rig.start();
  OnvifCamera cam = rig.camera();
  const auto before = std::chrono::system_clock::now();
  const auto s = cam.connect(in(5s));
  EXPECT_EQ(s.code, StatusCode::kUnsupported) << s.message;
  EXPECT_EQ(cam.device_info().model, "FLEXIDOME indoor 5100i IR");
  EXPECT_EQ(cam.profiles().size(), 4u);
  const std::string base = "http://127.0.0.1:" + std::to_string(rig.server->port());
  EXPECT_EQ(cam.media_url().to_string(), base + "/onvif/media_service");
  EXPECT_EQ(cam.snapshot_uri(), base + "/snap.jpg?JpegCam=1");
  const double expected =
      std::chrono::duration<double>(*soap::parse_utc("2023-05-24T21:25:05Z") - before).count();
  EXPECT_NEAR(cam.clock_offset_s(), expected, 5.0);
  // Every request went to our server, on the media path the camera advertised.
  EXPECT_EQ(rig.requests_for("GetProfiles").at(0).target, "/onvif/media_service");
  drivers::PtzReading r;
  EXPECT_EQ(cam.read(r, in(1s)).code, StatusCode::kUnsupported);
  std::vector<std::uint8_t> jpeg;
  EXPECT_TRUE(cam.snapshot(jpeg, in(2s)).ok());
}

TEST(OnvifCamera, FaultsAndBrokenRepliesMapToDistinctCodes) {
  struct Case {
    const char* name;
    std::function<ServerReply()> reply;
    StatusCode code;
    const char* message_part;
  };
  const Case cases[] = {
      {"soap fault", [] { return ServerReply::soap(test::agsh("Error.xml"), 500); },
       StatusCode::kSoapFault, "fault code/ter:fault subcode: fault reason"},
      {"html 401",
       [] {
         ServerReply r;
         r.status = 401;
         r.body = "<html><body><h1>401 Unauthorized</h1></body></html>";
         return r;
       },
       StatusCode::kAuthFailed, "no Digest challenge"},
      {"empty 200", [] { return ServerReply::soap(""); }, StatusCode::kBadResponse, "empty body"},
      {"html 500",
       [] {
         ServerReply r;
         r.status = 500;
         r.body = "<!DOCTYPE html><html><body>oops</body></html>";
         return r;
       },
       StatusCode::kHttpError, "HTTP 500 with an HTML page"},
      {"garbage", [] { return ServerReply::raw("\x01\x02\x03 not http at all\r\n\r\n"); },
       StatusCode::kBadResponse, "reading the response"},
      {"wrong element", [] { return ServerReply::soap(test::agsh("GetStatus.xml")); },
       StatusCode::kBadResponse, "expected <GetProfilesResponse>"},
  };
  for (const auto& c : cases) {
    Rig rig;
    auto reply = c.reply;
    rig.cam->hook = [reply](const ServerRequest& r) -> std::optional<ServerReply> {
      if (r.soap_op == "GetProfiles") return reply();
      return std::nullopt;
    };
    rig.start();
    OnvifCamera cam = rig.camera();
    const auto s = cam.connect(in(5s));
    EXPECT_EQ(s.code, c.code) << c.name << ": " << s.message;
    EXPECT_NE(s.message.find(c.message_part), std::string::npos) << c.name << ": " << s.message;
    EXPECT_EQ(s.message.find('\n'), std::string::npos) << c.name;
    EXPECT_EQ(cam.failed_step(), "GetProfiles") << c.name;
    EXPECT_FALSE(rig.logs.empty()) << c.name;
  }
}

TEST(OnvifCamera, StalledCameraTimesOutWithinTheDeadline) {
  Rig rig;
  rig.cam->hook = [](const ServerRequest& r) -> std::optional<ServerReply> {
    if (r.soap_op == "GetDeviceInformation") return ServerReply::stall();
    return std::nullopt;
  };
  rig.start();
  OnvifCamera cam = rig.camera();
  const auto start = drivers::Clock::now();
  const auto s = cam.connect(start + 500ms);
  EXPECT_EQ(s.code, StatusCode::kTimeout) << s.message;
  EXPECT_LT(drivers::Clock::now() - start, 500ms + 1s);
  EXPECT_EQ(cam.failed_step(), "GetDeviceInformation");
}

TEST(OnvifCamera, UnreachableCamera) {
  std::uint16_t port = 0;
  {
    TestServer gone([](const ServerRequest&) { return ServerReply::soap(""); });
    port = gone.port();
  }
  OnvifConfig cfg;
  cfg.device_url = "http://127.0.0.1:" + std::to_string(port) + "/onvif/device_service";
  OnvifCamera cam(cfg);
  const auto s = cam.connect(in(2s));
  EXPECT_EQ(s.code, StatusCode::kUnreachable) << s.message;
  EXPECT_EQ(cam.failed_step(), "GetSystemDateAndTime");
}

TEST(OnvifCamera, AbsoluteMoveSendsOnlyRequestedAxesWithinRanges) {
  Rig rig;
  rig.start();
  OnvifCamera cam = rig.camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  drivers::MoveRequest zoom_only;
  zoom_only.zoom = 0.5;
  ASSERT_TRUE(cam.absolute_move(zoom_only, in(2s)).ok());
  auto moves = rig.requests_for("AbsoluteMove");
  ASSERT_EQ(moves.size(), 1u);
  EXPECT_NE(moves[0].body.find("<tt:Zoom x=\"0.5\""), std::string::npos) << moves[0].body;
  EXPECT_EQ(moves[0].body.find("PanTilt"), std::string::npos);

  drivers::MoveRequest pan_only;
  pan_only.pan = 0.25;
  ASSERT_TRUE(cam.absolute_move(pan_only, in(2s)).ok());
  moves = rig.requests_for("AbsoluteMove");
  ASSERT_EQ(moves.size(), 2u);
  // Tilt held where GetStatus says it is; zoom untouched.
  EXPECT_NE(moves[1].body.find("x=\"0.25\" y=\"0.267444015\""), std::string::npos) << moves[1].body;
  EXPECT_EQ(moves[1].body.find("Zoom"), std::string::npos);

  drivers::MoveRequest out_of_range;
  out_of_range.pan = -0.5;  // the camera advertises 0..1, not the spec's -1..1
  out_of_range.tilt = 0.5;
  const auto s = cam.absolute_move(out_of_range, in(2s));
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument) << s.message;
  EXPECT_EQ(rig.requests_for("AbsoluteMove").size(), 2u);
  EXPECT_TRUE(cam.stop(in(2s)).ok());
}

TEST(OnvifCamera, SettleWaitsForStablePositionAndFlagsStuckMoving) {
  Rig rig;
  std::shared_ptr<int> polls = std::make_shared<int>(0);
  std::shared_ptr<bool> stuck = std::make_shared<bool>(false);
  rig.cam->hook = [polls, stuck](const ServerRequest& r) -> std::optional<ServerReply> {
    if (r.soap_op != "GetStatus") return std::nullopt;
    std::string xml = test::agsh("GetStatus.xml");
    const int n = (*polls)++;
    if (*stuck) {
      xml.replace(xml.find("<tt:PanTilt>IDLE"), 16, "<tt:PanTilt>MOVING");
    } else if (n < 4) {
      // IDLE while the position is still changing: MoveStatus alone must not be trusted.
      xml.replace(xml.find("x=\"-0.864665985\""), 16, "x=\"-0.1" + std::to_string(n) + "\"");
    }
    return ServerReply::soap(xml);
  };
  rig.start();
  OnvifCamera cam = rig.camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  *polls = 0;
  drivers::SettleOptions options;
  options.poll_interval = 20ms;
  auto settled = drivers::settle(cam, in(3s), options);
  ASSERT_TRUE(settled.settled()) << settled.status.message;
  EXPECT_DOUBLE_EQ(settled.reading.pose.pan, -0.864665985);
  EXPECT_GE(*polls, 6);

  *stuck = true;
  const auto start = drivers::Clock::now();
  // Room for several polls even when the sanitizer build runs beside other tests: two stable
  // polls are needed to tell "stuck" from "moving".
  settled = drivers::settle(cam, start + 2s, options);
  EXPECT_EQ(settled.status.code, StatusCode::kTimeout);
  EXPECT_TRUE(settled.stuck_moving);
  EXPECT_NE(settled.status.message.find("still reports MOVING"), std::string::npos)
      << settled.status.message;
  EXPECT_LT(drivers::Clock::now() - start, 2s + 1s);
}

// ONVIF lets GetStatus omit the Position (and each of its axes). For an axis the camera
// advertises, that is an error naming the element, never a pose made up of zeros.
TEST(OnvifCamera, StatusWithoutThePositionOfAnAdvertisedAxisIsABadResponse) {
  Rig rig;
  auto drop = std::make_shared<std::atomic<int>>(0);  // 1: Position, 2: Position/Zoom
  rig.cam->hook = [drop](const ServerRequest& r) -> std::optional<ServerReply> {
    if (r.soap_op != "GetStatus" || drop->load() == 0) return std::nullopt;
    std::string xml = test::agsh("GetStatus.xml");
    const auto cut = [&xml](const std::string& open, const std::string& close) {
      const auto from = xml.find(open);
      xml.erase(from, xml.find(close, from) + close.size() - from);
    };
    if (drop->load() == 1) cut("<tt:Position>", "</tt:Position>");
    if (drop->load() == 2) cut("<tt:Zoom space=", "</tt:Zoom>");
    return ServerReply::soap(xml);
  };
  rig.start();
  OnvifCamera cam = rig.camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  ASSERT_TRUE(cam.ranges().zoom.present());
  drivers::PtzReading r;
  r.pose = {0.5, 0.5, 0.5};

  drop->store(1);
  auto s = cam.read(r, in(2s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse) << s.message;
  EXPECT_NE(s.message.find("Position"), std::string::npos) << s.message;
  EXPECT_EQ(r.pose.pan, 0.5);  // untouched on failure

  drop->store(2);
  s = cam.read(r, in(2s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse) << s.message;
  EXPECT_NE(s.message.find("Zoom"), std::string::npos) << s.message;
  EXPECT_EQ(r.pose.zoom, 0.5);
  std::lock_guard lock(rig.log_mu);
  ASSERT_FALSE(rig.logs.empty());
  EXPECT_NE(rig.logs.back().find("GetStatus"), std::string::npos) << rig.logs.back();
}

TEST(OnvifCamera, SnapshotThatIsNotAJpeg) {
  Rig rig;
  rig.cam->hook = [](const ServerRequest& r) -> std::optional<ServerReply> {
    if (r.method == "GET") return ServerReply::soap("<html>login</html>");
    return std::nullopt;
  };
  rig.start();
  OnvifCamera cam = rig.camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  std::vector<std::uint8_t> jpeg;
  const auto s = cam.snapshot(jpeg, in(2s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse);
  EXPECT_NE(s.message.find("FF D8 FF"), std::string::npos);
  EXPECT_NE(s.message.find("(Content-Type application/soap+xml; charset=utf-8)"), std::string::npos)
      << s.message;
}

TEST(OnvifCamera, SnapshotLabelledAsSomethingOtherThanAnImageIsRefusedNamingTheType) {
  // The Content-Type the scripted camera sends with its JPEG (nullopt: none), set by the test's
  // thread and read by the server's.
  struct Label {
    std::mutex mu;
    std::optional<std::string> type;
  };
  auto label = std::make_shared<Label>();
  auto set = [&](std::optional<std::string> t) {
    std::lock_guard lock(label->mu);
    label->type = std::move(t);
  };
  Rig rig;
  rig.cam->hook = [label](const ServerRequest& r) -> std::optional<ServerReply> {
    if (r.method != "GET") return std::nullopt;
    ServerReply rep;
    std::lock_guard lock(label->mu);
    if (label->type) rep.headers = {{"Content-Type", *label->type}};
    rep.body = kJpeg;
    return rep;
  };
  rig.start();
  OnvifCamera cam = rig.camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  for (const char* bad : {"text/plain", "application/octet-stream", "imagery/jpeg", "image/"}) {
    set(bad);
    std::vector<std::uint8_t> jpeg;
    const auto s = cam.snapshot(jpeg, in(2s));
    EXPECT_EQ(s.code, StatusCode::kBadResponse) << bad;
    EXPECT_EQ(s.message, std::string("snapshot: Content-Type ") + bad + " is not an image type");
    EXPECT_TRUE(jpeg.empty());
  }
  // Any image type, case and parameters aside; with no type at all the magic decides.
  for (const char* good : {"image/jpeg", "IMAGE/JPEG", "image/jpg; charset=binary", ""}) {
    set(*good ? std::optional<std::string>(good) : std::nullopt);
    std::vector<std::uint8_t> jpeg;
    const auto s = cam.snapshot(jpeg, in(2s));
    EXPECT_TRUE(s.ok()) << "'" << good << "': " << s.message;
    EXPECT_EQ(jpeg.size(), kJpeg.size());
  }
}

TEST(OnvifCamera, DigestPreferenceSendsNoUsernameToken) {
  Rig rig;
  rig.cam->auth = Auth::kDigest;
  rig.start();
  OnvifCamera cam = rig.camera("secret", AuthPreference::kDigest);
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.auth_mode(), AuthMode::kDigest);
  for (const auto& r : rig.server->requests()) {
    EXPECT_EQ(r.body.find("UsernameToken"), std::string::npos) << r.soap_op;
  }
}

TEST(OnvifCamera, RefusedUsernameTokenWithADigestChallengeFallsBackToDigest) {
  Rig rig;
  rig.cam->auth = Auth::kDigest;
  rig.cam->hook = [](const ServerRequest& r) -> std::optional<ServerReply> {
    if (r.soap_op == "GetSystemDateAndTime" || r.body.find("UsernameToken") == std::string::npos)
      return std::nullopt;
    ServerReply rep =
        ServerReply::soap(soap::build_fault("s:Sender", "ter:NotAuthorized", "clock skew"), 400);
    rep.headers.emplace_back(
        "WWW-Authenticate",
        soap::make_digest_challenge("cam", "fixednonce", soap::DigestAlgorithm::kSha256));
    return rep;
  };
  rig.start();
  OnvifCamera cam = rig.camera();
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.auth_mode(), AuthMode::kDigest);
}

// Challenges as cameras send them: Hikvision-style MD5 without an algorithm parameter, and an
// old RFC 2069 camera with no qop at all.
constexpr const char* kImplicitMd5 =
    R"h(Digest realm="IP Camera(C2358)", qop="auth", nonce="md5nonce", stale="FALSE")h";
constexpr const char* kMd5NoQop = R"(Digest realm="cam", nonce="md5nonce", algorithm=MD5)";
constexpr const char* kSha256NoQop = R"(Digest realm="cam", nonce="shanonce", algorithm=SHA-256)";

TEST(OnvifCamera, DefaultDigestStillAnswersMd5OnlyCameras) {
  for (const char* challenge : {kImplicitMd5, kMd5NoQop}) {
    Rig rig;
    rig.cam->auth = Auth::kDigest;
    rig.cam->offer_digest("md5nonce", challenge);
    rig.start();
    OnvifCamera cam = rig.camera("secret", AuthPreference::kDigest);
    const auto s = cam.connect(in(5s));
    ASSERT_TRUE(s.ok()) << challenge << ": " << s.message;
    EXPECT_EQ(cam.auth_mode(), AuthMode::kDigest);
    EXPECT_EQ(cam.digest_in_use(),
              std::string(challenge) == kMd5NoQop ? "MD5 without qop" : "MD5 with qop=auth");
    drivers::PtzReading r;
    EXPECT_TRUE(cam.read(r, in(2s)).ok());
  }
}

TEST(OnvifCamera, RequiredSha256RefusesWeakerChallengesAndSendsNoAnswer) {
  struct Case {
    const char* challenge;
    const char* reason;
  };
  for (const Case c : {Case{kImplicitMd5, "MD5"}, Case{kMd5NoQop, "MD5"},
                       Case{kSha256NoQop, "without qop=auth"}}) {
    for (const auto pref : {AuthPreference::kAuto, AuthPreference::kDigest}) {
      Rig rig;
      rig.cam->auth = Auth::kDigest;
      rig.cam->offer_digest(c.challenge == kSha256NoQop ? "shanonce" : "md5nonce", c.challenge);
      rig.start();
      OnvifCamera cam = rig.camera("secret", pref, DigestRequirement::kSha256);
      const auto s = cam.connect(in(5s));
      EXPECT_EQ(s.code, StatusCode::kAuthFailed) << c.challenge << ": " << s.message;
      EXPECT_EQ(cam.failed_step(), "GetCapabilities");
      EXPECT_NE(s.message.find(c.reason), std::string::npos) << s.message;
      EXPECT_NE(s.message.find("\"digest\": \"sha256\""), std::string::npos) << s.message;
      // Never answered: no Digest credentials went out at all.
      for (const auto& r : rig.server->requests()) EXPECT_EQ(r.header("Authorization"), "");
    }
  }
  // The strong setting takes what it asks for.
  Rig rig;
  rig.cam->auth = Auth::kDigest;
  rig.cam->algorithm = soap::DigestAlgorithm::kSha256;
  rig.start();
  OnvifCamera cam = rig.camera("secret", AuthPreference::kAuto, DigestRequirement::kSha256);
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.digest_in_use(), "SHA-256 with qop=auth");
}

TEST(OnvifCamera, ACameraThatOfferedSha256IsRefusedAWeakerChallengeLater) {
  struct Case {
    const char* later;
    const char* reason;
  };
  for (const Case c : {Case{kImplicitMd5, "MD5"}, Case{kSha256NoQop, "SHA-256 without qop"}}) {
    Rig rig;
    rig.cam->auth = Auth::kDigest;
    rig.cam->algorithm = soap::DigestAlgorithm::kSha256;
    rig.start();
    OnvifCamera cam = rig.camera();  // the default setting
    ASSERT_TRUE(cam.connect(in(5s)).ok());
    drivers::PtzReading r;
    ASSERT_TRUE(cam.read(r, in(2s)).ok());
    const std::size_t answered = rig.server->requests().size();
    // Someone on the camera network now answers for it with a weaker challenge.
    rig.cam->offer_digest(c.later == kSha256NoQop ? "shanonce" : "md5nonce", c.later);
    const auto s = cam.read(r, in(2s));
    EXPECT_EQ(s.code, StatusCode::kAuthFailed) << c.later << ": " << s.message;
    EXPECT_NE(s.message.find("downgrade"), std::string::npos) << s.message;
    EXPECT_NE(s.message.find(c.reason), std::string::npos) << s.message;
    // The weaker challenge was not answered: after it, no request carried a new nonce.
    const auto all = rig.server->requests();
    for (std::size_t i = answered; i < all.size(); ++i) {
      EXPECT_EQ(all[i].header("Authorization").find("md5nonce"), std::string::npos);
      EXPECT_EQ(all[i].header("Authorization").find("shanonce"), std::string::npos);
    }
    // A fresh nonce of the same strength is answered again (only weaker ones are refused).
    rig.cam->offer_digest("fresh", "");
    EXPECT_TRUE(cam.read(r, in(2s)).ok());
  }
}
