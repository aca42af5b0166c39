// VapixCamera against a scripted loopback server (tests/onvif/test_server): the request targets it
// sends, param.cgi's per-group fallback, VAPIX error and HTML bodies with HTTP 200, and the moving
// rule's states.
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../onvif/test_server.hpp"
#include "ptzcov/vapix/vapix_camera.hpp"

namespace {

using namespace std::chrono_literals;
using ptzcov::drivers::Clock;
using ptzcov::drivers::MoveRequest;
using ptzcov::drivers::PtzReading;
using ptzcov::drivers::StatusCode;
using ptzcov::test::ServerReply;
using ptzcov::test::ServerRequest;
using ptzcov::test::TestServer;
using ptzcov::vapix::VapixCamera;
using ptzcov::vapix::VapixConfig;

std::string fixture(const std::string& name) {
  std::ifstream in(PTZCOV_SOURCE_DIR "/tests/vapix/fixtures/" + name, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ServerReply text(std::string body, int status = 200) {
  return {ServerReply::Kind::kHttp, status, {{"Content-Type", "text/plain"}}, std::move(body)};
}

// A camera without authentication whose answers the test sets.
struct Script {
  std::mutex mutex;
  std::string params = fixture("brand_m1065.txt") + "\n" + fixture("properties_m1065.txt") + "\n" +
                       fixture("ptz_dome_fieldangles.txt");
  bool combined_groups_fail = false;
  std::string position = "pan=0\ntilt=0\nzoom=1\n";
  ServerReply move_reply = text("", 204);

  ServerReply answer(const ServerRequest& r) {
    std::lock_guard lock(mutex);
    if (r.target.rfind("/axis-cgi/param.cgi?action=list&group=", 0) == 0) {
      const std::string group = r.target.substr(r.target.find("group=") + 6);
      if (group.find(',') != std::string::npos) {
        if (combined_groups_fail)
          return text("# Error: Error -1 getting param in group 'root.Brand'\n");
        return text(params);
      }
      if (group == "root.Brand") return text("# Error: Error -1 getting param in group\n");
      if (group == "root.Properties") return text(fixture("properties_m1065.txt"));
      if (group == "root.PTZ") return text(fixture("ptz_dome_fieldangles.txt"));
    }
    if (r.target.find("query=position") != std::string::npos) return text(position);
    if (r.target.rfind("/axis-cgi/com/ptz.cgi?", 0) == 0) return move_reply;
    return text("not found", 404);
  }
};

class VapixScripted : public ::testing::Test {
 protected:
  VapixScripted() : server_([this](const ServerRequest& r) { return script_.answer(r); }) {}

  VapixConfig config() const {
    VapixConfig c;
    c.url = "http://127.0.0.1:" + std::to_string(server_.port());
    return c;
  }
  static Clock::time_point in(std::chrono::seconds s) { return Clock::now() + s; }
  void set_position(std::string p) {
    std::lock_guard lock(script_.mutex);
    script_.position = std::move(p);
  }
  std::vector<std::string> targets() const {
    std::vector<std::string> out;
    for (const auto& r : server_.requests()) out.push_back(r.target);
    return out;
  }

  Script script_;
  TestServer server_;
};

TEST_F(VapixScripted, ConnectAndMoveTargets) {
  VapixCamera cam(config());
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  MoveRequest m;
  m.pan = 12.5;
  m.tilt = -3.0;
  m.zoom = 5000.6;  // VAPIX zoom is an integer
  ASSERT_TRUE(cam.absolute_move(m, in(5s)).ok());
  MoveRequest z;
  z.zoom = 1.0;
  ASSERT_TRUE(cam.absolute_move(z, in(5s)).ok());
  ASSERT_TRUE(cam.stop(in(5s)).ok());
  EXPECT_EQ(targets(), (std::vector<std::string>{
                           "/axis-cgi/param.cgi?action=list&group=root.Brand,root.Properties,"
                           "root.PTZ",
                           "/axis-cgi/com/ptz.cgi?camera=1&query=position",
                           "/axis-cgi/com/ptz.cgi?camera=1&pan=12.5&tilt=-3&zoom=5001",
                           "/axis-cgi/com/ptz.cgi?camera=1&zoom=1",
                           "/axis-cgi/com/ptz.cgi?camera=1&move=stop"}));
  // The recorded dome's limits are enforced before anything is sent.
  MoveRequest far;
  far.pan = 175.0;
  EXPECT_EQ(cam.absolute_move(far, in(5s)).code, StatusCode::kInvalidArgument);
  EXPECT_EQ(server_.requests().size(), 5u);
}

TEST_F(VapixScripted, ParamGroupsOneByOneWhenTheListIsRefused) {
  script_.combined_groups_fail = true;
  VapixCamera cam(config());
  const auto s = cam.connect(in(5s));
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(cam.device_info().manufacturer, "");  // root.Brand refused: identity is optional
  EXPECT_EQ(cam.device_info().firmware, "9.10.1");
  EXPECT_EQ(cam.ranges().pan.max, 170);
  EXPECT_EQ(targets().size(), 5u);  // combined, three groups, position
}

TEST_F(VapixScripted, ErrorBodiesWithHttp200) {
  VapixCamera cam(config());
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  script_.move_reply = text("Error: pan out of range\n");
  MoveRequest m;
  m.pan = 10.0;
  auto s = cam.absolute_move(m, in(5s));
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message, "absolute_move: the camera answered \"Error: pan out of range\"");
  script_.move_reply = text("<html><body>Unauthorized</body></html>");
  s = cam.absolute_move(m, in(5s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse);
  script_.move_reply = text("", 200);  // an empty 200 is success
  EXPECT_TRUE(cam.absolute_move(m, in(5s)).ok());
  script_.move_reply = text("OK\n", 200);  // so is a non-error body
  EXPECT_TRUE(cam.absolute_move(m, in(5s)).ok());
  script_.move_reply = text("bad request", 400);
  EXPECT_EQ(cam.absolute_move(m, in(5s)).code, StatusCode::kHttpError);

  set_position("# Error: ptz driver not running\n");
  PtzReading r;
  s = cam.read(r, in(5s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse);
  EXPECT_EQ(s.message, "query=position: the camera answered \"Error: ptz driver not running\"");
  set_position("pan=171\ntilt=0\nzoom=1\n");
  s = cam.read(r, in(5s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse);
  EXPECT_EQ(s.message, "query=position: pan: 171 is outside the advertised -170 .. 170");
}

TEST_F(VapixScripted, ConnectNamesTheFailedStep) {
  set_position("<!DOCTYPE html><html><body>PTZ</body></html>");
  VapixCamera cam(config());
  auto s = cam.connect(in(5s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse);
  EXPECT_EQ(cam.failed_step(), "query=position");
  EXPECT_EQ(s.message, "query=position: an HTML page, not key=value lines");
  {
    std::lock_guard lock(script_.mutex);
    script_.params = fixture("ptz_q1921_fw5.51.txt");
  }
  s = cam.connect(in(5s));
  EXPECT_EQ(s.code, StatusCode::kUnsupported);
  EXPECT_EQ(cam.failed_step(), "param.cgi");
  {
    std::lock_guard lock(script_.mutex);
    script_.params = "root.PTZ.Support.S1.AbsolutePan=true\nroot.PTZ.Limit.L1.MinPan=-170\n";
  }
  s = cam.connect(in(5s));
  EXPECT_EQ(s.code, StatusCode::kBadResponse);
  EXPECT_EQ(
      s.message,
      "param.cgi: root.PTZ.Limit.L1.MaxPan: missing, but root.PTZ.Support.S1.AbsolutePan=true");
  VapixConfig bad = config();
  bad.url = "https://127.0.0.1:1";
  VapixCamera tls(bad);
  EXPECT_EQ(tls.connect(in(5s)).code, StatusCode::kInvalidArgument);
  EXPECT_EQ(tls.failed_step(), "configuration");
}

// The moving rule's states, with stall_grace at its two extremes so that no timing is involved.
TEST_F(VapixScripted, MovingRule) {
  auto c = config();
  c.stall_grace = std::chrono::hours(1);
  VapixCamera cam(c);
  ASSERT_TRUE(cam.connect(in(5s)).ok());
  PtzReading r;
  ASSERT_TRUE(cam.read(r, in(5s)).ok());
  EXPECT_FALSE(r.moving);  // no move, no change
  MoveRequest m;
  m.pan = 10.0;
  ASSERT_TRUE(cam.absolute_move(m, in(5s)).ok());
  ASSERT_TRUE(cam.read(r, in(5s)).ok());
  EXPECT_TRUE(r.moving);  // not started yet, away from the target
  set_position("pan=4\ntilt=0\nzoom=1\n");
  ASSERT_TRUE(cam.read(r, in(5s)).ok());
  EXPECT_TRUE(r.moving);  // changed
  ASSERT_TRUE(cam.read(r, in(5s)).ok());
  EXPECT_TRUE(r.moving);  // a stale answer mid-move
  set_position("pan=9.95\ntilt=0\nzoom=1\n");
  ASSERT_TRUE(cam.read(r, in(5s)).ok());
  EXPECT_TRUE(r.moving);  // changed, within tolerance of the target
  ASSERT_TRUE(cam.read(r, in(5s)).ok());
  EXPECT_FALSE(r.moving);  // arrived and still
  // A position that changes without any move (someone else's joystick) is moving too.
  set_position("pan=20\ntilt=0\nzoom=1\n");
  ASSERT_TRUE(cam.read(r, in(5s)).ok());
  EXPECT_TRUE(r.moving);
  // stop() ends the pending move even away from the target.
  ASSERT_TRUE(cam.absolute_move(m, in(5s)).ok());
  ASSERT_TRUE(cam.stop(in(5s)).ok());
  ASSERT_TRUE(cam.read(r, in(5s)).ok());
  EXPECT_FALSE(r.moving);

  // With no grace, an unchanged position away from the target is at rest at once.
  c.stall_grace = std::chrono::duration<double>(0);
  VapixCamera impatient(c);
  ASSERT_TRUE(impatient.connect(in(5s)).ok());
  ASSERT_TRUE(impatient.absolute_move(m, in(5s)).ok());
  ASSERT_TRUE(impatient.read(r, in(5s)).ok());
  EXPECT_FALSE(r.moving);
}

}  // namespace
