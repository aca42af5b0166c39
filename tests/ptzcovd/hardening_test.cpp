// ptzcovd against hostile and careless input: each test drives the real process over loopback
// and checks that the daemon answers with a clear refusal, changes nothing, and lives on.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <string>

#include "daemon_client.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kScene = test::demo_scene_path();

std::string nested_object(int depth) {
  std::string text;
  text.reserve(static_cast<std::size_t>(depth) * 6 + 1);
  for (int i = 0; i < depth; ++i) text += "{\"a\":";
  text += "1";
  text.append(static_cast<std::size_t>(depth), '}');
  return text;
}

// A 100 000-deep body (600 KB, under the body limit) used to overflow a handler thread's stack
// in a recursive copy and kill the daemon; a reload of such a file did the same. Now every
// document is bounded before it is parsed: 400 naming the limit, nothing changed.
TEST(PtzcovdHardening, DeeplyNestedJsonIsRefusedNamingTheLimit) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "deep-json");
  const fs::path config = test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const json before = test::http(daemon.port(), "GET", "/api/v1/config").json();
  const std::string deep = nested_object(100000);
  for (const char* target : {"/api/v1/config", "/api/v1/cameras", "/api/v1/density"}) {
    const auto r = test::http(
        daemon.port(), std::string(target) == "/api/v1/cameras" ? "POST" : "PUT", target, deep);
    EXPECT_EQ(r.status, 400) << target << ": " << r.body;
    EXPECT_NE(r.body.find("nested deeper than 64 levels"), std::string::npos) << r.body;
  }
  ASSERT_TRUE(daemon.process().running()) << daemon.process().output();
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/health").status, 200);
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/config").json(), before);

  std::ofstream(config) << nested_object(100000);
  daemon.process().signal(SIGHUP);
  ASSERT_TRUE(daemon.process().wait_for_output("reload refused", 10s)) << daemon.process().output();
  EXPECT_NE(daemon.process().output().find("nested deeper than 64 levels"), std::string::npos);
  EXPECT_TRUE(daemon.process().running());
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/config").json(), before);
}

// A Gaussian of weight 1e308 used to be accepted (201) and froze the loop: every later iteration
// failed on non-finite directions while the state kept showing the last good one. Densities are
// now checked against the site: 400 naming the field, and the loop goes on.
TEST(PtzcovdHardening, ADensityNoIterationCanComputeIsRefused) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "density-sanity");
  test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const auto first = test::wait_for_state(
      daemon.port(), [](const json& s) { return s["iteration"].get<int>() >= 1; }, 30s);
  ASSERT_TRUE(first) << daemon.process().output();
  const json density = test::http(daemon.port(), "GET", "/api/v1/density").json();
  struct Case {
    const char* method;
    const char* target;
    json body;
    const char* field;
  };
  const json mean = {2.0, 3.0, 1.0};
  const Case cases[] = {
      {"POST",
       "/api/v1/density/gaussians",
       {{"mean", mean}, {"sigma", 0.5}, {"weight", 1e308}},
       "weight"},
      {"POST",
       "/api/v1/density/gaussians",
       {{"mean", mean}, {"sigma", 1e-9}, {"weight", 1}},
       "sigma"},
      {"POST",
       "/api/v1/density/gaussians",
       {{"mean", mean}, {"sigma", 1e12}, {"weight", 1}},
       "sigma"},
      {"POST",
       "/api/v1/events",
       {{"position", mean}, {"sigma", 0.5}, {"weight", 1e300}, {"ttl_s", 60}},
       "weight"},
      {"PUT", "/api/v1/density", {{"base", 1e308}, {"gaussians", json::array()}}, "base"},
  };
  for (const auto& c : cases) {
    const auto r =
        test::http(daemon.port(), c.method, c.target, c.body.dump(), test::kOperatorToken);
    EXPECT_EQ(r.status, 400) << c.target << " " << c.body << ": " << r.body;
    EXPECT_EQ(r.json()["error"]["field"], c.field) << r.body;
  }
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/density").json(), density);
  const auto later = test::wait_for_state(
      daemon.port(),
      [&](const json& s) {
        return s["iteration"] > (*first)["iteration"] && s["loop_error"].is_null();
      },
      30s);
  EXPECT_TRUE(later) << daemon.process().output();
  EXPECT_EQ(daemon.process().output().find("iteration failed"), std::string::npos)
      << daemon.process().output();
}

// A second ptzcovd on the same state directory used to rewrite the state from its own config
// file before failing to bind; now it finds the directory locked and exits at once, naming the
// holder, and the first one's acknowledged edit is untouched.
TEST(PtzcovdHardening, ASecondDaemonOnTheSameStateDirectoryChangesNothing) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "second-instance");
  test::write_daemon_files(sim, dir);
  test::DaemonProcess first(dir);
  ASSERT_TRUE(first.ready()) << first.process().output();
  const json gaussian = {
      {"mean", {2.0, 3.0, 1.0}}, {"sigma", 0.5}, {"weight", 4.0}, {"id", "kept"}};
  ASSERT_EQ(test::http(first.port(), "POST", "/api/v1/density/gaussians", gaussian.dump(),
                       test::kOperatorToken)
                .status,
            201);
  const auto before = test::state_files(dir / "state");
  test::ChildProcess second({PTZCOVD_BIN, "--config", (dir / "config.json").string(), "--state-dir",
                             (dir / "state").string(), "--listen", "127.0.0.1:0", "--token-file",
                             (dir / "tokens.txt").string()},
                            dir / "second.log");
  const auto code = second.wait_exit(10s);
  ASSERT_TRUE(code.has_value()) << "the second daemon kept running: " << second.output();
  EXPECT_NE(*code, 0);
  EXPECT_NE(second.output().find("in use by another ptzcovd (pid " +
                                 std::to_string(first.process().pid()) + ")"),
            std::string::npos)
      << second.output();
  EXPECT_EQ(second.output().find("listening on"), std::string::npos) << second.output();
  EXPECT_EQ(test::state_files(dir / "state"), before);
  EXPECT_TRUE(first.process().running());
  const json density = test::http(first.port(), "GET", "/api/v1/density").json();
  const auto& gs = density["gaussians"];
  EXPECT_TRUE(std::any_of(gs.begin(), gs.end(), [](const json& g) { return g["id"] == "kept"; }))
      << density;
}

// A camera's SOAP fault reason used to flow unbounded and raw into last_error, the state, the
// stream and the log: 200 KB values, and a newline followed by "<0>" forged an emergency line
// under journald. Camera text is now bounded and escaped, and so is every log line.
TEST(PtzcovdHardening, ACameraCannotFloodTheStateOrForgeALogLine) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "camera-text");
  test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  ASSERT_TRUE(test::wait_for_state(
      daemon.port(), [](const json& s) { return s["iteration"].get<int>() >= 1; }, 30s));
  test::StreamClient stream(daemon.port());
  ASSERT_TRUE(stream.connected());

  const std::string reason = "device busy\n<0>forged emergency\r\n" + std::string(200000, 'A');
  const json fault = {{"soap_fault",
                       {{"code", "Receiver"},
                        {"subcode", "ter:Action"},
                        {"reason", reason},
                        {"operations", {"GetStatus"}}}}};
  ASSERT_EQ(test::http(sim.port_base(), "POST", "/camsim/fault", fault.dump()).status, 200);
  const auto faulty = test::wait_for_state(
      daemon.port(),
      [](const json& s) {
        for (const auto& c : s["cameras"])
          if (c["id"] == "cam1" &&
              c["last_error"].get<std::string>().find("device busy") != std::string::npos)
            return true;
        return false;
      },
      30s);
  ASSERT_TRUE(faulty) << daemon.process().output().substr(0, 4000);
  for (const auto& c : (*faulty)["cameras"]) {
    const std::string error = c["last_error"];
    EXPECT_LE(error.size(), 600u) << c["id"];
    EXPECT_EQ(error.find_first_of("\r\n"), std::string::npos) << error.substr(0, 200);
    if (c["id"] == "cam1") {
      EXPECT_NE(error.find("\\n<0>forged"), std::string::npos) << error;
    }
  }
  // The stream's camera message carries the same bounded text.
  bool heard = false;
  for (int i = 0; i < 200 && !heard; ++i) {
    const auto m = stream.next(5s);
    if (!m) break;
    if ((*m)["type"] == "camera" && (*m)["id"] == "cam1") {
      heard = true;
      EXPECT_LE((*m)["error"].get<std::string>().size(), 600u);
    }
  }
  EXPECT_TRUE(heard);
  // The daemon's stderr: no line begins with a journald priority, none is 200 KB long.
  const std::string log = daemon.process().output();
  std::size_t longest = 0;
  for (std::size_t at = 0; at < log.size();) {
    const std::size_t eol = std::min(log.find('\n', at), log.size());
    const std::string_view line(log.data() + at, eol - at);
    EXPECT_FALSE(line.starts_with("<0>")) << line.substr(0, 200);
    EXPECT_FALSE(line.starts_with("forged")) << line.substr(0, 200);
    longest = std::max(longest, line.size());
    at = eol + 1;
  }
  EXPECT_LE(longest, std::size_t{17000});
  EXPECT_TRUE(daemon.process().running());
}

}  // namespace
}  // namespace ptzcov
