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

std::map<std::string, std::string> state_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "lock") files[e.path().filename().string()] = test::slurp(e.path());
  return files;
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
  const auto before = state_files(dir / "state");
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
  EXPECT_EQ(state_files(dir / "state"), before);
  EXPECT_TRUE(first.process().running());
  const json density = test::http(first.port(), "GET", "/api/v1/density").json();
  const auto& gs = density["gaussians"];
  EXPECT_TRUE(std::any_of(gs.begin(), gs.end(), [](const json& g) { return g["id"] == "kept"; }))
      << density;
}

}  // namespace
}  // namespace ptzcov
