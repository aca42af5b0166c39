// The real `ptzcov camsim` process: --print-config (its tags section read by the daemon's
// parser), input errors (exit 2), serve and SIGTERM.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "http_client.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/daemon/tags_config.hpp"
#include "ptzcov/drivers/calibration_json.hpp"

namespace {

constexpr const char* kScene = PTZCOV_SOURCE_DIR "/config/demo-scene.json";

struct RunResult {
  int exit_code = -1;
  std::string out;
};

// Runs ptzcov with args (shell-quoted by the caller), capturing stdout; stderr goes to out too.
RunResult run(const std::string& args) {
  RunResult r;
  const std::string cmd = std::string(PTZCOV_BIN) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(CamsimCli, PrintConfigGivesPtzcovdEveryCamerasUrlCredentialsAndCalibration) {
  const RunResult r = run(std::string("camsim ") + kScene + " --port-base 9100 --print-config");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto scene = ptzcov::camsim::load_scene(kScene);
  EXPECT_EQ(j["environment"]["max"], nlohmann::json({5, 6.5, 4}));
  EXPECT_EQ(j["model"]["kappa"], 15);
  // The daemon finds the two tags itself: no Gaussians, and what to look for.
  EXPECT_EQ(j["density"], nlohmann::json::parse(R"({"base": 1.0, "gaussians": []})"));
  EXPECT_EQ(j["tags"], nlohmann::json::parse(R"({"families": ["tag36h11"], "size_m": 0.35,
      "density": {"weight": 10, "sigma": 0.8}, "scan": {"on_start": true}})"));
  const auto tags = ptzcov::daemon::parse_tags(j["tags"], "tags");
  EXPECT_EQ(tags.size_of("tag36h11", 1), 0.35);
  EXPECT_TRUE(tags.scan_on_start);
  ASSERT_EQ(j["cameras"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& c = j["cameras"][i];
    EXPECT_EQ(c["id"], scene.cameras[i].id);
    EXPECT_EQ(c["driver"], "onvif");
    EXPECT_EQ(c["url"], "http://127.0.0.1:" + std::to_string(9100 + i) + "/onvif/device_service");
    EXPECT_EQ(c["user"], "admin");
    EXPECT_EQ(c["password"], "ptzcov-demo");
    const Eigen::Vector3d pos = ptzcov::fields::vec3(c["position"], "position");
    const auto cal = ptzcov::drivers::calibration_from_json(c["calibration"], pos, "calibration");
    // The daemon's calibration maps native poses exactly as the simulator does.
    const auto& truth = scene.cameras[i].cal;
    const ptzcov::drivers::NativePose probe{0.31, -0.42, 0.57};
    const auto a = ptzcov::drivers::to_model(cal, probe);
    const auto b = ptzcov::drivers::to_model(truth, probe);
    EXPECT_LT((a.v - b.v).norm(), 1e-12);
    EXPECT_NEAR(a.alpha, b.alpha, 1e-12);
  }
  const RunResult only =
      run(std::string("camsim ") + kScene + " --port-base 9100 --only cam3 --print-config");
  ASSERT_EQ(only.exit_code, 0) << only.out;
  const auto k = nlohmann::json::parse(only.out);
  ASSERT_EQ(k["cameras"].size(), 1u);
  EXPECT_EQ(k["cameras"][0]["url"], "http://127.0.0.1:9102/onvif/device_service");
  // --no-tags: the density is known (the scene's Gaussians at the tags), nothing is looked for.
  const RunResult given =
      run(std::string("camsim ") + kScene + " --port-base 9100 --print-config --no-tags");
  ASSERT_EQ(given.exit_code, 0) << given.out;
  const auto g = nlohmann::json::parse(given.out);
  EXPECT_FALSE(g.contains("tags"));
  EXPECT_EQ(g["density"], nlohmann::json::parse(std::ifstream(kScene))["density"]);
  EXPECT_EQ(run(std::string("camsim ") + kScene + " --no-tags").exit_code, 2);
}

TEST(CamsimCli, InputErrorsExitTwoNamingTheField) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("camsim-cli-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto j = nlohmann::json::parse(std::ifstream(kScene));
  j["cameras"][1]["pan"].erase("speed_deg_s");
  const auto bad = (dir / "bad.json").string();
  std::ofstream(bad) << j.dump();
  RunResult r = run("camsim " + bad + " --print-config");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("cameras[1].pan.speed_deg_s: missing"), std::string::npos) << r.out;
  // A camera inside an obstacle (the scene's environment.obstacles, its faces included).
  j = nlohmann::json::parse(std::ifstream(kScene));
  j["environment"]["obstacles"] =
      nlohmann::json::parse(R"([{"min": [1.5, 0.6, 0], "max": [1.8, 2.3, 2]},
                                {"min": [0, 0.5, 3], "max": [0.5, 1.5, 4]}])");
  std::ofstream(bad) << j.dump();
  r = run("camsim " + bad + " --print-config");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("cameras[0].position: inside environment.obstacles[1]"), std::string::npos)
      << r.out;
  j["environment"]["obstacles"][1] = {{"min", {0, 0.5, 3}}, {"max", {0.5, 1.5}}};
  std::ofstream(bad) << j.dump();
  r = run("camsim " + bad + " --print-config");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("environment.obstacles[1].max"), std::string::npos) << r.out;
  r = run(std::string("camsim ") + kScene + " --bind 0.0.0.0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("loopback"), std::string::npos) << r.out;
  r = run(std::string("camsim ") + kScene + " --only cam9 --print-config");
  EXPECT_EQ(r.exit_code, 2);
  r = run(std::string("camsim ") + kScene + " --port-base 70000");
  EXPECT_EQ(r.exit_code, 2);
  std::filesystem::remove_all(dir);
}

TEST(CamsimCli, ServesUntilSigtermThenExitsCleanly) {
  const int base = camsim_test::free_port_base(3);
  ASSERT_GT(base, 0);
  int out[2];
  ASSERT_EQ(::pipe(out), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    const std::string port = std::to_string(base);
    ::execl(PTZCOV_BIN, PTZCOV_BIN, "camsim", kScene, "--port-base", port.c_str(), "--only",
            "cam1,cam3", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  std::string seen;
  char buf[256];
  while (seen.find("camsim: ready") == std::string::npos) {
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n <= 0) break;
    seen.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  ASSERT_NE(seen.find("camsim: ready"), std::string::npos) << seen;
  const auto state = camsim_test::request(base + 2, "GET", "/camsim/state");
  ASSERT_TRUE(state.has_value());
  EXPECT_NE(state->body.find("\"id\":\"cam3\""), std::string::npos);
  EXPECT_FALSE(camsim_test::request(base + 1, "GET", "/camsim/state"));  // cam2 not served
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_FALSE(camsim_test::request(base, "GET", "/camsim/state"));  // really gone
}

}  // namespace
