// The control loop on a live simulated camera network: real `ptzcov camsim` processes on
// loopback, the real ONVIF driver, the law closed on the measured poses.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "offline_law.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/daemon/control_loop.hpp"
#include "ptzcov/drivers/camera_model.hpp"
#include "ptzcov/test/camsim_process.hpp"

namespace ptzcov {
namespace {

const std::string kScene = test::demo_scene_path();

daemon::DaemonConfig config_for(const test::CamsimProcess& sim) {
  auto config = daemon::parse_config(nlohmann::json::parse(sim.print_config(/*find_tags=*/false)));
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
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  daemon::ControlLoop loop(config_for(sim), daemon::make_onvif_camera);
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

  test::expect_offline_law_agrees(loop, reports);
  const std::size_t n = loop.config().cameras.size();

  // `ptzcov simulate --scene` on the same room file models the same cameras: its trajectory is
  // the live network's, iteration by iteration, up to the rest.
  const test::Outcome cli =
      test::run({PTZCOV_BIN, "simulate", kScene, "--scene", "--iterations", "100"});
  ASSERT_EQ(cli.code, 0) << cli.err;
  const nlohmann::json predicted = nlohmann::json::parse(cli.out).at("trajectory");
  ASSERT_EQ(predicted.size(), 101u);
  for (std::size_t k = 0; k < reports.size(); ++k) {
    const nlohmann::json& point = predicted[k];  // report k is measured at the k-th pose
    EXPECT_NEAR(point["H"].get<double>(), reports[k].H, 1e-6 * reports[k].H) << "iteration " << k;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& live = reports[k].cameras[i];
      const nlohmann::json& cam = point["cameras"][i];
      ASSERT_EQ(cam["id"], live.id);
      EXPECT_NEAR(cam["half_angle_deg"].get<double>(), live.half_angle * 180 / M_PI, 0.05)
          << live.id << " at iteration " << k;
      const Eigen::Vector3d v(cam["direction"][0].get<double>(), cam["direction"][1].get<double>(),
                              cam["direction"][2].get<double>());
      EXPECT_LT(std::acos(std::min(1.0, v.normalized().dot(live.direction))) * 180 / M_PI, 0.05)
          << live.id << " at iteration " << k;
    }
  }
  // The loop rests once every step is under its 0.25-degree tolerance; the law run on creeps a
  // little further uphill (on this room under 1 % of H in 100 iterations), on the same lenses.
  const double h_rest = reports.back().H, h_run_on = predicted.back()["H"].get<double>();
  EXPECT_GE(h_run_on, h_rest * (1 - 1e-9));
  EXPECT_LT(h_run_on, h_rest * 1.01);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(predicted.back()["cameras"][i]["half_angle_deg"].get<double>(),
                reports.back().cameras[i].half_angle * 180 / M_PI, 0.05)
        << reports.back().cameras[i].id;
  }
  std::printf(
      "live: H %.4f -> %.4f, at rest after %zu iterations; offline: H %.4f at %zu, "
      "%.4f after 100\n",
      reports.front().H, h_rest, reports.size(), predicted[reports.size() - 1]["H"].get<double>(),
      reports.size() - 1, h_run_on);
}

// A camera whose simulator is killed goes offline at the next iteration (within its I/O
// timeout), the others keep going and take over its cell; restarted, it rejoins.
TEST(ControlLoop, DeadCameraGoesOfflineAndRejoins) {
  // Two processes on one port base, so that one camera can die alone.
  std::optional<test::CamsimProcess> others, third;
  for (int attempt = 0, base = test::random_port_base() + 3; attempt < 5; ++attempt, base += 11) {
    others.emplace(PTZCOV_BIN, kScene, "cam1,cam2", base);
    if (!others->ready() || others->port_base() != base) continue;
    third.emplace(PTZCOV_BIN, kScene, "cam3", base);
    if (third->ready() && third->port_base() == base) break;
  }
  ASSERT_TRUE(others->ready() && third && third->ready());
  daemon::ControlLoop loop(config_for(*others), daemon::make_onvif_camera);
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
  ASSERT_TRUE(third->restart());
  bool back = false;
  for (int k = 0; k < 10 && !back; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    back = loop.step().cameras[2].online;
  }
  EXPECT_TRUE(back);
}

}  // namespace
}  // namespace ptzcov
