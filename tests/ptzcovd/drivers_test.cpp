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
  for (const int i : {1, 2}) {
    const int port = sim.port_base() + i;
    ASSERT_EQ(test::http(port, "POST", "/camsim/fault", R"({"silent": true})").status, 200);
    const auto off = test::wait_for_state(
        daemon.port(), [&](const json& s) { return !online(s, static_cast<std::size_t>(i)); }, 20s);
    ASSERT_TRUE(off) << "camera " << i << " never went offline";
    EXPECT_EQ((*off)["cameras"][i]["last_error"].get<std::string>().rfind("timeout", 0), 0u)
        << (*off)["cameras"][i].dump();
    // The others keep the loop going.
    EXPECT_TRUE(online(*off, 0));
    ASSERT_EQ(test::http(port, "DELETE", "/camsim/fault").status, 200);
    ASSERT_TRUE(test::wait_for_state(
        daemon.port(), [&](const json& s) { return online(s, static_cast<std::size_t>(i)); }, 20s))
        << "camera " << i << " never came back";
  }
}

}  // namespace
}  // namespace ptzcov
