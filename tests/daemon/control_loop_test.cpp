// The control loop on a live simulated camera network: real `ptzcov camsim` processes on
// loopback, the real ONVIF driver, the law closed on the measured poses.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/daemon/control_loop.hpp"

extern char** environ;

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
const std::string kScene = std::string(PTZCOV_SOURCE_DIR) + "/config/demo-scene.json";

// One `ptzcov camsim` process, killed on destruction.
class Camsim {
 public:
  Camsim(int port_base, const std::string& only = {}) {
    log_ = fs::path(PTZCOV_TEST_OUTPUT) / ("camsim-" + std::to_string(::getpid()) + "-" +
                                           std::to_string(port_base) + only + ".log");
    std::vector<std::string> args{PTZCOV_BIN, "camsim", kScene, "--port-base",
                                  std::to_string(port_base)};
    if (!only.empty()) args.insert(args.end(), {"--only", only});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, PTZCOV_BIN, &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    for (int i = 0; i < 200 && pid_ > 0 && !ready(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;  // exited: port taken?
    }
  }
  ~Camsim() { kill(); }
  bool ready() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str().find("camsim: ready") != std::string::npos;
  }
  bool running() const { return pid_ > 0; }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
};

int free_port_base() {
  std::mt19937 rng(static_cast<unsigned>(::getpid()) * 2654435761u);
  return 20000 + static_cast<int>(rng() % 30000);
}

daemon::DaemonConfig config_for(int port_base) {
  const std::string cmd = std::string(PTZCOV_BIN) + " camsim " + kScene + " --port-base " +
                          std::to_string(port_base) + " --print-config";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string text;
  char buffer[4096];
  for (std::size_t n; pipe && (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    text.append(buffer, n);
  if (pipe) ::pclose(pipe);
  auto config = daemon::parse_config(nlohmann::json::parse(text));
  config.loop.io_timeout_s = 1.0;
  config.loop.settle_poll_s = 0.05;
  config.loop.settle_timeout_s = 10.0;
  config.loop.tolerance_deg = 0.25;  // the default; the law's 3-D tail creeps far below it
  config.loop.retry_min_s = 0.2;
  config.loop.retry_max_s = 0.4;
  return config;
}

// H rises along the loop (Theorem 4 on the measured poses), the network comes to rest, and the
// rest configuration is the one the offline law predicts from the same initial poses.
TEST(ControlLoop, ConvergesToWhatTheOfflineLawPredicts) {
  int base = free_port_base();
  std::optional<Camsim> sim;
  for (int attempt = 0; attempt < 5; ++attempt, base += 7) {
    sim.emplace(base);
    if (sim->running()) break;
  }
  ASSERT_TRUE(sim->running());
  daemon::ControlLoop loop(config_for(base), daemon::make_onvif_camera);
  std::vector<daemon::IterationReport> reports;
  for (int k = 0; k < 40; ++k) {
    reports.push_back(loop.step());
    for (const auto& c : reports.back().cameras)
      ASSERT_TRUE(c.online) << c.id << ": " << c.last_error;
    if (reports.back().converged) break;
  }
  ASSERT_TRUE(reports.back().converged) << "not at rest after " << reports.size() << " iterations";
  for (std::size_t k = 1; k < reports.size(); ++k) {
    EXPECT_GE(reports[k].H, reports[k - 1].H - 1e-9 * reports[k - 1].H) << "iteration " << k;
  }
  EXPECT_GT(reports.back().H, reports.front().H * 1.05);

  // Offline: the same law from the first measured poses, with the same limits.
  std::vector<coverage::Camera> cams;
  for (std::size_t i = 0; i < loop.config().cameras.size(); ++i) {
    const auto& cal = loop.config().cameras[i].calibration;
    coverage::Camera c;
    c.position = cal.position;
    c.direction = reports.front().cameras[i].direction;
    c.half_angle = reports.front().cameras[i].half_angle;
    c.params = loop.config().cameras[i].params;
    c.limits = daemon::limits_of(cal);
    cams.push_back(c);
  }
  coverage::Engine engine;
  const auto offline = coverage::simulate(engine, loop.site(), loop.config().model, cams,
                                          {.iterations = static_cast<int>(reports.size()) - 1});
  EXPECT_NEAR(offline.back().H, reports.back().H, 1e-6 * reports.back().H);
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const double angle = std::acos(std::min(
        1.0, offline.back().cameras[i].direction.dot(reports.back().cameras[i].direction)));
    EXPECT_LT(angle * 180 / M_PI, 0.05) << loop.config().cameras[i].id;
  }
}

// A camera whose simulator is killed goes offline at the next iteration (within its I/O
// timeout), the others keep going and take over its cell; restarted, it rejoins.
TEST(ControlLoop, DeadCameraGoesOfflineAndRejoins) {
  int base = free_port_base() + 3;
  std::optional<Camsim> others, third;
  for (int attempt = 0; attempt < 5; ++attempt, base += 11) {
    others.emplace(base, "cam1,cam2");
    third.emplace(base, "cam3");
    if (others->running() && third->running()) break;
  }
  ASSERT_TRUE(others->running() && third->running());
  daemon::ControlLoop loop(config_for(base), daemon::make_onvif_camera);
  const auto before = loop.step();
  ASSERT_TRUE(before.cameras[2].online) << before.cameras[2].last_error;
  third->kill();
  const auto t0 = std::chrono::steady_clock::now();
  const auto dead = loop.step();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(dead.cameras[2].online);
  EXPECT_FALSE(dead.cameras[2].last_error.empty());
  EXPECT_TRUE(dead.cameras[0].online && dead.cameras[1].online);
  EXPECT_LT(seconds, 12.0);  // one I/O timeout plus the others' settling, never a hang
  // The two remaining cameras' cells now cover what the third saw: more mass each, or equal.
  const auto after = loop.step();
  EXPECT_GE(after.cameras[0].cell_mass + after.cameras[1].cell_mass,
            before.cameras[0].cell_mass + before.cameras[1].cell_mass);
  third.emplace(base, "cam3");
  ASSERT_TRUE(third->running());
  bool back = false;
  for (int k = 0; k < 10 && !back; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    back = loop.step().cameras[2].online;
  }
  EXPECT_TRUE(back);
}

}  // namespace
}  // namespace ptzcov
