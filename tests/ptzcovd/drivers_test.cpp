// ptzcovd on a mixed network (one ONVIF, one VAPIX and one ISAPI camera in the demo room, the
// vendor cameras with nothing configured but their mount and, for ISAPI, its zoom): it converges
// to the configuration the all-ONVIF twin of the same room converges to, and a vendor camera
// that goes silent mid-run is marked offline and rejoins.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "daemon_client.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::degrees_between;
using test::vec;
using namespace std::chrono_literals;

const std::string kMixedScene = std::string(PTZCOV_SOURCE_DIR) + "/tests/ptzcovd/mixed-scene.json";

// The same room with every camera served over ONVIF: the same native ranges, lenses and speeds,
// so the same physical cameras behind another interface.
fs::path onvif_twin(const fs::path& dir) {
  json scene = json::parse(std::ifstream(kMixedScene));
  for (json& cam : scene["cameras"]) {
    cam.erase("protocol");
    cam.erase("protocol_options");
    cam.erase("absolute");
  }
  fs::create_directories(dir);
  const fs::path path = dir / "onvif-scene.json";
  std::ofstream(path) << scene.dump(2);
  return path;
}

// Runs the daemon on `scene` until it is at rest; returns the resting state.
json rest_of(const std::string& scene, const fs::path& dir) {
  test::CamsimProcess sim(PTZCOV_BIN, scene);
  EXPECT_TRUE(sim.ready());
  if (!sim.ready()) return {};
  test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  EXPECT_TRUE(daemon.ready()) << daemon.process().output();
  if (!daemon.ready()) return {};
  const auto rest = test::wait_for_state(
      daemon.port(), [](const json& s) { return s.value("converged", false); }, 90s);
  EXPECT_TRUE(rest) << daemon.process().output();
  return rest.value_or(json());
}

TEST(PtzcovdDrivers, AMixedNetworkRestsWhereItsAllOnvifTwinDoes) {
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "mixed");
  const json mixed = rest_of(kMixedScene, dir / "mixed");
  const json onvif = rest_of(onvif_twin(dir).string(), dir / "onvif");
  ASSERT_TRUE(mixed.is_object() && onvif.is_object());
  ASSERT_EQ(mixed["cameras"].size(), 3u);
  // The vendor cameras ran on the calibration they reported themselves.
  const json config = json::parse(std::ifstream(dir / "mixed" / "config.json"));
  EXPECT_EQ(config["cameras"][1]["driver"], "vapix");
  EXPECT_EQ(config["cameras"][2]["driver"], "isapi");
  EXPECT_FALSE(config["cameras"][1]["calibration"].contains("pan"));
  EXPECT_FALSE(config["cameras"][2]["calibration"].contains("tilt"));
  double worst_direction = 0.0, worst_alpha = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const json& m = mixed["cameras"][i];
    const json& o = onvif["cameras"][i];
    ASSERT_EQ(m["status"], "online") << m.dump();
    worst_direction =
        std::max(worst_direction, degrees_between(vec(m["direction"]), vec(o["direction"])));
    worst_alpha = std::max(worst_alpha, std::abs(m["half_angle_deg"].get<double>() -
                                                 o["half_angle_deg"].get<double>()));
  }
  // The tolerance: both rest within tolerance_deg (0.25) of their targets, and VAPIX reports its
  // field angles in tenths of a degree.
  EXPECT_LT(worst_direction, 0.5);
  EXPECT_LT(worst_alpha, 0.5);
  EXPECT_NEAR(mixed["H"].get<double>(), onvif["H"].get<double>(), 2e-3 * onvif["H"].get<double>());
  // Both really moved: the demo room's cameras start far from rest.
  EXPECT_GE(mixed["iteration"].get<int>(), 3);
  EXPECT_GE(onvif["iteration"].get<int>(), 3);
  std::printf(
      "mixed vs all-ONVIF at rest (iterations %d, %d): directions within %.4f deg, half "
      "angles within %.4f deg, H %.6g vs %.6g\n",
      mixed["iteration"].get<int>(), onvif["iteration"].get<int>(), worst_direction, worst_alpha,
      mixed["H"].get<double>(), onvif["H"].get<double>());
}

TEST(PtzcovdDrivers, AVendorCameraThatGoesSilentIsMarkedOfflineAndRejoins) {
  test::CamsimProcess sim(PTZCOV_BIN, kMixedScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "mixed-silent");
  test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const auto online = [](const json& s, std::size_t i) {
    return s["cameras"][i]["status"] == "online";
  };
  ASSERT_TRUE(test::wait_for_state(
      daemon.port(), [&](const json& s) { return online(s, 1) && online(s, 2); }, 30s));
  for (const std::size_t i : {1u, 2u}) {
    const int port = sim.port_base() + static_cast<int>(i);
    ASSERT_EQ(test::http(port, "POST", "/camsim/fault", R"({"silent": true})").status, 200);
    const auto off = test::wait_for_state(
        daemon.port(), [&](const json& s) { return !online(s, i); }, 20s);
    ASSERT_TRUE(off) << "camera " << i << " never went offline";
    EXPECT_EQ((*off)["cameras"][i]["last_error"].get<std::string>().rfind("timeout", 0), 0u)
        << (*off)["cameras"][i].dump();
    // The others keep the loop going.
    EXPECT_TRUE(online(*off, 0));
    ASSERT_EQ(test::http(port, "DELETE", "/camsim/fault").status, 200);
    ASSERT_TRUE(test::wait_for_state(
        daemon.port(), [&](const json& s) { return online(s, i); }, 20s))
        << "camera " << i << " never came back";
  }
}

// Item 4 of the issue on the live stack: a zoom-only VAPIX unit and a fixed camera share the
// room with two PTZ cameras. The law moves only the axes each camera has, H never falls, and the
// zoom-only unit looks where the scene says it does although only its mount was configured.
TEST(PtzcovdDrivers, AFixedAndAZoomOnlyCameraKeepTheirAxesAndHNeverFalls) {
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "mixed-fixed");
  json scene = json::parse(std::ifstream(kMixedScene));
  scene["cameras"][1]["absolute"] = {{"pan", false}, {"tilt", false}};
  // Zoomed in at the start, so that the law has a zoom to move (from 14 degrees, the wide end,
  // it would only ask for wider).
  scene["cameras"][1]["half_angle_deg"] = 5;
  const fs::path scene_path = dir / "zoom-only-scene.json";
  std::ofstream(scene_path) << scene.dump(2);
  test::CamsimProcess sim(PTZCOV_BIN, scene_path.string());
  ASSERT_TRUE(sim.ready());
  test::write_daemon_files(sim, dir);
  json config = json::parse(std::ifstream(dir / "config.json"));
  const Eigen::Vector3d fixed_direction(-1.0, -1.2, -1.5);
  config["cameras"].push_back(
      {{"id", "fixed1"},
       {"driver", "fixed"},
       {"position", {4.85, 6.35, 3.0}},
       {"direction", {fixed_direction.x(), fixed_direction.y(), fixed_direction.z()}},
       {"half_angle_deg", 25}});
  std::ofstream(dir / "config.json") << config.dump(2);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  test::StreamClient stream(daemon.port());
  ASSERT_TRUE(stream.connected());
  std::vector<json> iterations;
  while (iterations.empty() || (iterations.back()["converged"] != true && iterations.size() < 40)) {
    const auto m = stream.next(20s);
    ASSERT_TRUE(m) << "stream ended before rest: " << daemon.process().output();
    if ((*m)["type"] == "iteration") iterations.push_back((*m)["state"]);
  }
  ASSERT_EQ(iterations.back()["converged"], true);
  const json& first = iterations.front();
  ASSERT_EQ(first["cameras"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(first["cameras"][i]["status"], "online") << i;
  EXPECT_TRUE(first["cameras"][3]["range_mismatches"].empty());
  EXPECT_TRUE(first["cameras"][1]["range_mismatches"].empty())
      << first["cameras"][1]["range_mismatches"];
  // The zoom-only unit looks where the scene points it.
  const Eigen::Vector3d scene_direction = vec(scene["cameras"][1]["direction"]).normalized();
  EXPECT_LT(degrees_between(vec(first["cameras"][1]["direction"]), scene_direction), 1e-6);
  EXPECT_LT(degrees_between(vec(first["cameras"][3]["direction"]), fixed_direction), 1e-9);
  double zoom_moved = 0.0;
  for (std::size_t k = 0; k < iterations.size(); ++k) {
    const json& it = iterations[k];
    if (k > 0) {
      EXPECT_GE(it["H"].get<double>(), iterations[k - 1]["H"].get<double>() * (1 - 1e-9))
          << "iteration " << it["iteration"];
    }
    EXPECT_LT(degrees_between(vec(it["cameras"][1]["direction"]), scene_direction), 1e-6);
    EXPECT_LT(degrees_between(vec(it["cameras"][3]["direction"]), fixed_direction), 1e-9);
    EXPECT_NEAR(it["cameras"][3]["half_angle_deg"].get<double>(), 25.0, 1e-9);
    zoom_moved =
        std::max(zoom_moved, std::abs(it["cameras"][1]["half_angle_deg"].get<double>() -
                                      first["cameras"][1]["half_angle_deg"].get<double>()));
  }
  // What it has, it uses: the zoom-only unit zoomed and the PTZ cameras turned.
  EXPECT_GT(zoom_moved, 0.1);
  EXPECT_GT(degrees_between(vec(iterations.back()["cameras"][0]["direction"]),
                            vec(first["cameras"][0]["direction"])),
            0.5);
  EXPECT_GT(iterations.back()["H"].get<double>(), first["H"].get<double>());
  std::printf(
      "fixed + zoom-only network: %zu iterations, H %.6g -> %.6g, zoom-only unit's half "
      "angle moved up to %.3f deg\n",
      iterations.size(), first["H"].get<double>(), iterations.back()["H"].get<double>(),
      zoom_moved);
}

}  // namespace
}  // namespace ptzcov
