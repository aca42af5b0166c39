// OnvifCamera against the real `ptzcov camsim` process on loopback: both auth modes, a camera
// clock three years ahead, a move followed to completion, and every injected fault.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ptzcov/drivers/settle.hpp"
#include "ptzcov/http/http_client.hpp"
#include "ptzcov/onvif/onvif_camera.hpp"

extern char** environ;

using namespace ptzcov;
using namespace ptzcov::onvif;
using namespace ptzcov::http;
using namespace std::chrono_literals;
using drivers::StatusCode;

namespace {

constexpr double kThreeYears = 3 * 365.0 * 86400;
constexpr const char* kPassword = "camsim-test-pw";

// A port the kernel just handed out on 127.0.0.1; camsim binds it right after.
std::uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(fd);
    return 0;
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

drivers::Deadline in(std::chrono::milliseconds d) {
  return drivers::Clock::now() + d;
}

drivers::SettleOptions settle_options() {
  drivers::SettleOptions o;
  o.poll_interval = 50ms;
  return o;
}

struct ProcessResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs `ptzcov ARGS...` to completion, capturing both streams (the outputs here are small).
ProcessResult run_ptzcov(std::vector<std::string> args) {
  ProcessResult r;
  int out[2], err[2];
  if (::pipe(out) != 0 || ::pipe(err) != 0) return r;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, err[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  posix_spawn_file_actions_addclose(&fa, err[0]);
  args.insert(args.begin(), PTZCOV_BIN);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, PTZCOV_BIN, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out[1]);
  ::close(err[1]);
  if (rc != 0) return r;
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open_fds = 2;
  while (open_fds > 0 && ::poll(fds, 2, 15000) > 0) {
    for (auto& f : fds) {
      if (f.fd < 0 || !(f.revents & (POLLIN | POLLHUP))) continue;
      char buf[4096];
      const ssize_t n = ::read(f.fd, buf, sizeof buf);
      const bool is_out = f.fd == out[0];
      if (n <= 0) {
        ::close(f.fd);
        f.fd = -1;
        --open_fds;
        continue;
      }
      (is_out ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
    }
  }
  for (auto& f : fds) {
    if (f.fd >= 0) ::close(f.fd);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return r;
}

class Camsim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The demo scene's first camera, with a clock three years ahead and our own password.
    std::ifstream in(std::string(PTZCOV_SOURCE_DIR) + "/config/demo-scene.json");
    nlohmann::json scene = nlohmann::json::parse(in);
    auto& cam = scene["cameras"][0];
    cam["clock_offset_s"] = kThreeYears;
    cam["credentials"] = {{"user", "admin"}, {"password", kPassword}};
    camera_id_ = cam["id"].get<std::string>();
    scene_path_ =
        ::testing::TempDir() + "onvif-camsim-scene-" + std::to_string(::getpid()) + ".json";
    std::ofstream(scene_path_) << scene.dump();

    port_ = free_port();
    ASSERT_NE(port_, 0);
    int out[2];
    ASSERT_EQ(::pipe(out), 0);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    const std::string port_text = std::to_string(port_);
    std::vector<std::string> argv_s = {PTZCOV_BIN,    "camsim",  scene_path_,
                                       "--port-base", port_text, "--only",
                                       camera_id_,    "--bind",  "127.0.0.1"};
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, PTZCOV_BIN, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(out[1]);
    ASSERT_EQ(rc, 0) << "cannot start " << PTZCOV_BIN;
    stdout_fd_ = out[0];
    // Wait for "camsim: ready" (10 s at most: it renders nothing before serving).
    std::string seen;
    const auto deadline = drivers::Clock::now() + 10s;
    while (seen.find("camsim: ready") == std::string::npos && drivers::Clock::now() < deadline) {
      pollfd p{stdout_fd_, POLLIN, 0};
      if (::poll(&p, 1, 200) <= 0) continue;
      char buf[512];
      const ssize_t n = ::read(stdout_fd_, buf, sizeof buf);
      if (n <= 0) break;
      seen.append(buf, static_cast<std::size_t>(n));
    }
    ASSERT_NE(seen.find("camsim: ready"), std::string::npos) << "camsim said: " << seen;
  }

  static void TearDownTestSuite() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
    }
    if (stdout_fd_ >= 0) ::close(stdout_fd_);
    std::remove(scene_path_.c_str());
  }

  void TearDown() override { clear_faults(); }

  static std::string base() { return "http://127.0.0.1:" + std::to_string(port_); }

  OnvifCamera camera(AuthPreference pref = AuthPreference::kAuto, std::string pw = kPassword) {
    OnvifConfig cfg;
    cfg.device_url = base() + "/onvif/device_service";
    cfg.username = "admin";
    cfg.password = std::move(pw);
    cfg.auth = pref;
    return OnvifCamera(std::move(cfg));
  }

  // Setting the "huge" snapshot fault encodes a big PNG first: it gets a long deadline.
  static HttpResult control(const std::string& method, const std::string& body,
                            std::chrono::milliseconds deadline = 2s) {
    HttpClient http;
    HttpRequest r;
    r.method = method;
    r.host = "127.0.0.1";
    r.port = port_;
    r.target = "/camsim/fault";
    r.body = body;
    if (!body.empty()) r.headers.emplace_back("Content-Type", "application/json");
    return http.send(r, in(deadline));
  }
  static void inject(const nlohmann::json& faults) {
    const HttpResult r = control("POST", faults.dump(), 60s);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_EQ(r.response.status, 200) << r.response.body;
  }
  static void clear_faults() { (void)control("DELETE", ""); }

  static inline pid_t pid_ = -1;
  static inline int stdout_fd_ = -1;
  static inline std::uint16_t port_ = 0;
  static inline std::string scene_path_;
  static inline std::string camera_id_;
};

}  // namespace

TEST_F(Camsim, WsSecurityWithTheCameraClockThreeYearsAhead) {
  OnvifCamera cam = camera();
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.auth_mode(), AuthMode::kWsse);
  // camsim judges Created by its own clock: this passes only if we used the offset.
  EXPECT_NEAR(cam.clock_offset_s(), kThreeYears, 5.0);
  EXPECT_EQ(cam.device_info().manufacturer, "ptzcov");
  EXPECT_EQ(cam.device_info().serial, "CAMSIM-0001");
  EXPECT_DOUBLE_EQ(cam.ranges().pan.min, -1.0);
  EXPECT_DOUBLE_EQ(cam.ranges().zoom.max, 1.0);
  EXPECT_EQ(cam.ptz_url().host, "127.0.0.1");
  EXPECT_EQ(cam.ptz_url().port, port_);
}

TEST_F(Camsim, HttpDigestAndASnapshot) {
  OnvifCamera cam = camera(AuthPreference::kDigest);
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.auth_mode(), AuthMode::kDigest);
  std::vector<std::uint8_t> jpeg;
  const auto snap = cam.snapshot(jpeg, in(20s));  // camsim renders it: slow under sanitizers
  ASSERT_TRUE(snap.ok()) << snap.message;
  EXPECT_GT(jpeg.size(), 1000u);
}

TEST_F(Camsim, WrongPasswordFailsInBothModes) {
  for (const auto pref : {AuthPreference::kAuto, AuthPreference::kDigest}) {
    OnvifCamera cam = camera(pref, "wrong");
    const auto s = cam.connect(in(5s));
    EXPECT_EQ(s.code, StatusCode::kAuthFailed) << s.message;
    EXPECT_EQ(cam.failed_step(), "GetCapabilities");
  }
}

TEST_F(Camsim, MoveFollowedToCompletion) {
  OnvifCamera cam = camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  drivers::MoveRequest m;
  m.pan = 0.3;
  m.tilt = -0.4;
  m.zoom = 0.25;
  ASSERT_TRUE(cam.absolute_move(m, in(2s)).ok());
  const auto settled = drivers::settle(cam, in(10s), settle_options());
  ASSERT_TRUE(settled.settled()) << settled.status.message;
  const drivers::PtzReading& r = settled.reading;
  EXPECT_NEAR(r.pose.pan, 0.3, 1e-3);
  EXPECT_NEAR(r.pose.tilt, -0.4, 1e-3);
  EXPECT_NEAR(r.pose.zoom, 0.25, 1e-3);
  EXPECT_FALSE(r.moving);
}

TEST_F(Camsim, SilentCameraTimesOut) {
  OnvifCamera cam = camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  inject({{"silent", true}});
  drivers::PtzReading r;
  const auto start = drivers::Clock::now();
  const auto s = cam.read(r, start + 500ms);
  EXPECT_EQ(s.code, StatusCode::kTimeout) << s.message;
  EXPECT_LT(drivers::Clock::now() - start, 500ms + 1s);
}

TEST_F(Camsim, LatencyBeyondTheDeadlineTimesOutAndWithinItSucceeds) {
  OnvifCamera cam = camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  inject({{"latency_ms", 600}});
  drivers::PtzReading r;
  const auto start = drivers::Clock::now();
  EXPECT_EQ(cam.read(r, start + 200ms).code, StatusCode::kTimeout);
  EXPECT_LT(drivers::Clock::now() - start, 200ms + 1s);
  const auto s = cam.read(r, in(3s));
  EXPECT_TRUE(s.ok()) << s.message;
}

TEST_F(Camsim, InjectedSoapFaultIsSurfaced) {
  OnvifCamera cam = camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  inject({{"soap_fault",
           {{"code", "Receiver"},
            {"subcode", "ter:Action"},
            {"reason", "motor jammed"},
            {"operations", {"AbsoluteMove"}}}}});
  drivers::MoveRequest m;
  m.zoom = 0.5;
  const auto s = cam.absolute_move(m, in(2s));
  EXPECT_EQ(s.code, StatusCode::kSoapFault) << s.message;
  EXPECT_EQ(s.fault_subcode, "ter:Action");
  EXPECT_NE(s.fault_code.find("Receiver"), std::string::npos);
  EXPECT_NE(s.message.find("motor jammed"), std::string::npos);
  EXPECT_EQ(s.http_status, 500);
  drivers::PtzReading r;
  EXPECT_TRUE(cam.read(r, in(2s)).ok());  // only AbsoluteMove was faulted
}

TEST_F(Camsim, StuckMovingEndsSettleInTimeout) {
  OnvifCamera cam = camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  inject({{"stuck_moving", true}});
  const auto start = drivers::Clock::now();
  // 4 s leaves room for several polls even in the sanitizer build on a loaded CI machine, where
  // one GetStatus round trip has been seen to take over a second; two stable polls are needed
  // to tell "stuck" from "moving". A poll that the deadline cuts short still reports MOVING.
  const auto settled = drivers::settle(cam, start + 4s, settle_options());
  const auto& s = settled.status;
  EXPECT_EQ(s.code, StatusCode::kTimeout) << s.message;
  EXPECT_NE(s.message.find("still reports MOVING"), std::string::npos) << s.message;
  EXPECT_TRUE(settled.reading.moving);
  EXPECT_LT(drivers::Clock::now() - start, 4s + 1s);
}

TEST_F(Camsim, BareHttpErrorIsHttpError) {
  OnvifCamera cam = camera();
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  inject({{"http_status", 503}});
  drivers::PtzReading r;
  const auto s = cam.read(r, in(2s));
  EXPECT_EQ(s.code, StatusCode::kHttpError) << s.message;
  EXPECT_EQ(s.http_status, 503);
}

TEST_F(Camsim, BadSnapshotsThatAreNoJpegOrNoImageAreBadResponsesNamingWhy) {
  OnvifCamera cam = camera(AuthPreference::kDigest);
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  const std::pair<const char*, const char*> cases[] = {
      {"html", "(Content-Type text/html) is not a JPEG (no FF D8 FF magic)"},
      {"huge", "(Content-Type image/png) is not a JPEG (no FF D8 FF magic)"},
      {"wrong_type", "snapshot: Content-Type text/plain is not an image type"}};
  for (const auto& [mode, says] : cases) {
    inject({{"snapshot", mode}});
    std::vector<std::uint8_t> jpeg;
    const auto s = cam.snapshot(jpeg, in(20s));
    EXPECT_EQ(s.code, StatusCode::kBadResponse) << mode << ": " << s.message;
    EXPECT_NE(s.message.find(says), std::string::npos) << mode << ": " << s.message;
    EXPECT_TRUE(jpeg.empty()) << mode;
  }
  // A truncated or corrupt JPEG starts like one: the driver hands it on, for the decoder to judge.
  for (const char* mode : {"truncated", "corrupt"}) {
    inject({{"snapshot", mode}});
    std::vector<std::uint8_t> jpeg;
    const auto s = cam.snapshot(jpeg, in(20s));
    EXPECT_TRUE(s.ok()) << mode << ": " << s.message;
    EXPECT_GT(jpeg.size(), 1000u) << mode;
  }
}

TEST_F(Camsim, ProbePrintsWhatTheDriverLearned) {
  const ProcessResult r = run_ptzcov({"probe", base() + "/onvif/device_service", "--user", "admin",
                                      "--password", kPassword, "--timeout", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["device"]["manufacturer"], "ptzcov");
  EXPECT_EQ(j["device"]["serial"], "CAMSIM-0001");
  EXPECT_NEAR(j["clock_offset_s"].get<double>(), kThreeYears, 5.0);
  ASSERT_FALSE(j["profiles"].empty());
  EXPECT_EQ(j["ptz"]["profile"], j["profiles"][0]["token"]);
  EXPECT_EQ(j["ptz"]["pan_range"], nlohmann::json::array({-1.0, 1.0}));
  EXPECT_EQ(j["ptz"]["zoom_range"], nlohmann::json::array({0.0, 1.0}));
  EXPECT_TRUE(j["status"]["pan"].is_number());
  EXPECT_TRUE(j["status"]["moving"].is_boolean());
  EXPECT_EQ(j["snapshot_uri"].get<std::string>().rfind(base(), 0), 0u) << j["snapshot_uri"];
}

TEST_F(Camsim, ProbeFailuresNameTheStepAndExitCodes) {
  ProcessResult r = run_ptzcov({"probe", base() + "/onvif/device_service", "--user", "admin",
                                "--password", "wrong", "--timeout", "5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("GetCapabilities failed (auth_failed)"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = run_ptzcov({"probe", "http://127.0.0.1:1/onvif/device_service", "--timeout", "2"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("GetSystemDateAndTime failed (unreachable)"), std::string::npos) << r.err;
  r = run_ptzcov({"probe"});
  EXPECT_EQ(r.exit_code, 2);
  r = run_ptzcov({"probe", "ftp://127.0.0.1/", "--timeout", "2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not supported"), std::string::npos) << r.err;
  r = run_ptzcov({"probe", base(), "--timeout", "-1"});
  EXPECT_EQ(r.exit_code, 2);
  r = run_ptzcov({"probe", base(), "--auth", "kerberos"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--auth"), std::string::npos) << r.err;
  r = run_ptzcov({"probe", base() + "/onvif/device_service", "--user", "admin", "--password",
                  kPassword, "--auth", "digest", "--timeout", "5"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_ptzcov({"probe", base(), "--bogus"});
  EXPECT_EQ(r.exit_code, 2);
}
