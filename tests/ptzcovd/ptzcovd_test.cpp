// ptzcovd on a live simulated camera network: it converges where the offline law says, survives
// a camera's death, takes the camera back, and follows a density change.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "daemon_client.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/drivers/camera_model.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::degrees_between;
using test::vec;
using namespace std::chrono_literals;

const std::string kScene = test::demo_scene_path();

fs::path fresh_dir(const std::string& name) {
  return test::fresh_scratch_dir("ptzcovd", name);
}

// H rises to rest, and the rest configuration is the one the offline law predicts from the
// first measured poses (the daemon closes the same law on the cameras' readings).
TEST(Ptzcovd, ConvergesWhereTheOfflineLawPredicts) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = fresh_dir("converge");
  test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  test::StreamClient stream(daemon.port());
  ASSERT_TRUE(stream.connected());
  std::vector<json> iterations;
  while (true) {
    const auto m = stream.next(20s);
    ASSERT_TRUE(m) << "stream ended before rest";
    if ((*m)["type"] != "iteration") continue;
    iterations.push_back((*m)["state"]);
    if (iterations.back()["converged"] == true || iterations.size() > 40) break;
  }
  ASSERT_EQ(iterations.back()["converged"], true);
  ASSERT_EQ(iterations.front()["iteration"], 1) << "the stream missed the first iteration";
  for (std::size_t k = 1; k < iterations.size(); ++k) {
    EXPECT_EQ(iterations[k]["iteration"], iterations[k - 1]["iteration"].get<int>() + 1);
    EXPECT_GT(iterations[k]["state_revision"].get<std::int64_t>(),
              iterations[k - 1]["state_revision"].get<std::int64_t>());
    EXPECT_GE(iterations[k]["H"].get<double>(), iterations[k - 1]["H"].get<double>() * (1 - 1e-9));
  }
  EXPECT_GT(iterations.back()["H"].get<double>(), 1.05 * iterations.front()["H"].get<double>());
  // At rest GET /state is the last published state, not an older one.
  const auto now = test::http(daemon.port(), "GET", "/api/v1/state");
  ASSERT_EQ(now.status, 200) << now.body;
  EXPECT_GE(now.json()["state_revision"].get<std::int64_t>(),
            iterations.back()["state_revision"].get<std::int64_t>());

  const auto config = daemon::load_config_file((dir / "config.json").string());
  std::vector<coverage::Camera> cams;
  for (std::size_t i = 0; i < config.cameras.size(); ++i) {
    const json& measured = iterations.front()["cameras"][i];
    coverage::Camera c;
    c.position = config.cameras[i].calibration.position;
    c.direction = vec(measured["direction"]).normalized();
    c.half_angle = measured["half_angle_deg"].get<double>() * std::numbers::pi / 180.0;
    c.params = config.cameras[i].params;
    c.limits = drivers::limits_of(config.cameras[i].calibration);
    cams.push_back(c);
  }
  coverage::Engine engine;
  const coverage::Site site(config.grid, config.density);
  const auto offline = coverage::simulate(engine, site, config.model, cams,
                                          {.iterations = static_cast<int>(iterations.size()) - 1});
  const json& rest = iterations.back();
  EXPECT_NEAR(offline.back().H, rest["H"].get<double>(), 1e-6 * rest["H"].get<double>());
  for (std::size_t i = 0; i < cams.size(); ++i) {
    EXPECT_LT(
        degrees_between(offline.back().cameras[i].direction, vec(rest["cameras"][i]["direction"])),
        0.05)
        << config.cameras[i].id;
  }
}

// Killing one camera's simulator: it is offline within one I/O timeout plus an iteration, the
// others take its cell and the loop keeps running; restarted, it rejoins. A density write
// moves the targets.
TEST(Ptzcovd, ACameraDiesAndComesBackAndADensityWriteMovesTheTargets) {
  std::optional<test::CamsimProcess> others, third;
  for (int attempt = 0, base = test::random_port_base() + 5; attempt < 5; ++attempt, base += 13) {
    others.emplace(PTZCOV_BIN, kScene, "cam1,cam2", base);
    if (!others->ready() || others->port_base() != base) continue;
    third.emplace(PTZCOV_BIN, kScene, "cam3", base);
    if (third->ready() && third->port_base() == base) break;
  }
  ASSERT_TRUE(others->ready() && third && third->ready());
  const fs::path dir = fresh_dir("death");
  test::write_daemon_files(*others, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const int port = daemon.port();
  const auto rest = test::wait_for_state(
      port, [](const json& s) { return s["converged"] == true; }, 30s);
  ASSERT_TRUE(rest);
  const double mass_before = (*rest)["cameras"][0]["cell_mass"].get<double>() +
                             (*rest)["cameras"][1]["cell_mass"].get<double>();

  third->kill();
  const auto t0 = std::chrono::steady_clock::now();
  const auto dead = test::wait_for_state(
      port, [](const json& s) { return s["cameras"][2]["status"] == "offline"; }, 15s);
  ASSERT_TRUE(dead) << "cam3 never went offline";
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // At rest the loop reads every rest_poll_s (0.3 s); the failed read costs one io_timeout (1 s).
  EXPECT_LT(seconds, 5.0);
  EXPECT_FALSE((*dead)["cameras"][2]["last_error"].get<std::string>().empty());
  const std::int64_t at = (*dead)["iteration"];
  const auto repartitioned = test::wait_for_state(
      port, [&](const json& s) { return s["iteration"] > at + 1 && s["converged"] == true; }, 30s);
  ASSERT_TRUE(repartitioned) << "the loop stopped after the camera died";
  EXPECT_GT((*repartitioned)["cameras"][0]["cell_mass"].get<double>() +
                (*repartitioned)["cameras"][1]["cell_mass"].get<double>(),
            mass_before);

  ASSERT_TRUE(third->restart());
  const auto back = test::wait_for_state(
      port, [](const json& s) { return s["cameras"][2]["status"] == "online"; }, 15s);
  ASSERT_TRUE(back) << "cam3 did not rejoin";

  const auto settled = test::wait_for_state(
      port, [](const json& s) { return s["converged"] == true; }, 30s);
  ASSERT_TRUE(settled);
  const auto put = test::http(
      port, "PUT", "/api/v1/density",
      R"({"base": 0.1, "gaussians": [{"mean": [4.6, 6.2, 0], "sigma": 0.5, "weight": 40}]})",
      test::kOperatorToken);
  ASSERT_EQ(put.status, 200) << put.body;
  const std::int64_t revision = (*settled)["density_revision"];
  const auto moved = test::wait_for_state(
      port,
      [&](const json& s) { return s["density_revision"] > revision && s["converged"] == true; },
      30s);
  ASSERT_TRUE(moved);
  double largest = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    largest = std::max(largest, degrees_between(vec((*settled)["cameras"][i]["direction"]),
                                                vec((*moved)["cameras"][i]["direction"])));
  }
  EXPECT_GT(largest, 1.0) << "no camera turned towards the new peak";
}

}  // namespace
}  // namespace ptzcov
