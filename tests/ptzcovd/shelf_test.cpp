// The demo room with a shelf (tests/ptzcovd/shelf-scene.json), live: camsim draws the shelf and
// hides what is behind it, `camsim --print-config` hands ptzcovd the obstacle, and the network
// comes to rest where `ptzcov simulate --scene` predicts with the shelf, not where it predicts
// for the empty room; cam1, from which the shelf hides tag 0, owns no cell behind the shelf.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "daemon_client.hpp"
#include "ptzcov/coverage/obstacle.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::degrees_between;
using test::vec;
using namespace std::chrono_literals;

const std::string kShelfScene = std::string(PTZCOV_SOURCE_DIR) + "/tests/ptzcovd/shelf-scene.json";

// `ptzcov simulate SCENE --scene --iterations N`: the trajectory's last entry.
json predicted(const std::string& scene, int iterations) {
  const auto r = test::run(
      {PTZCOV_BIN, "simulate", scene, "--scene", "--iterations", std::to_string(iterations)});
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return {};
  const json last = json::parse(r.out)["trajectory"].back();
  EXPECT_EQ(last["iteration"], iterations);
  return last;
}

struct Gap {
  double direction_deg = 0.0;   // worst camera
  double half_angle_deg = 0.0;  // worst camera
  double h_relative = 0.0;
};

Gap gap(const json& live, const json& offline) {
  Gap g;
  for (std::size_t i = 0; i < offline["cameras"].size(); ++i) {
    const json& a = live["cameras"][i];
    const json& b = offline["cameras"][i];
    g.direction_deg =
        std::max(g.direction_deg, degrees_between(vec(a["direction"]), vec(b["direction"])));
    g.half_angle_deg = std::max(g.half_angle_deg, std::abs(a["half_angle_deg"].get<double>() -
                                                           b["half_angle_deg"].get<double>()));
  }
  g.h_relative = std::abs(live["H"].get<double>() / offline["H"].get<double>() - 1.0);
  return g;
}

TEST(PtzcovdShelf, RestsWhereTheSimulatorPredictsWithTheShelfAndCam1OwnsNothingBehindIt) {
  test::CamsimProcess sim(PTZCOV_BIN, kShelfScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "shelf");
  test::write_daemon_files(sim, dir);  // --print-config --no-tags: the scene's density
  const json scene = json::parse(std::ifstream(kShelfScene));
  const json config = json::parse(std::ifstream(dir / "config.json"));
  ASSERT_EQ(config["environment"]["obstacles"], scene["environment"]["obstacles"]);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const int port = daemon.port();
  const auto rest = test::wait_for_state(
      port, [](const json& s) { return s["converged"] == true; }, 120s);
  ASSERT_TRUE(rest) << daemon.process().output();
  for (const auto& c : (*rest)["cameras"]) ASSERT_EQ(c["status"], "online") << c.dump();

  // Step for step against the simulator (the daemon stops on its tolerance_deg while the law
  // creeps on), from the same start: camsim's initial poses, which --scene also starts from.
  const int moves = (*rest)["iteration"].get<int>() - 1;
  ASSERT_GE(moves, 2);
  const json with_shelf = predicted(kShelfScene, moves);
  json empty_scene = scene;
  empty_scene["environment"].erase("obstacles");
  const fs::path empty_path = dir / "no-shelf-scene.json";
  std::ofstream(empty_path) << empty_scene.dump(2);
  const json without = predicted(empty_path.string(), moves);
  ASSERT_TRUE(with_shelf.is_object() && without.is_object());

  const Gap live = gap(*rest, with_shelf);
  const Gap empty = gap(*rest, without);
  const Gap models = gap(with_shelf, without);
  std::printf(
      "at rest after %d iterations: H %.6f; simulate --scene with the shelf %.6f, without %.6f\n"
      "live vs with shelf: directions within %.3g deg, half angles within %.3g deg, H %.3g "
      "relative\nlive vs without shelf: %.3g deg, %.3g deg, H %.3g relative\n",
      (*rest)["iteration"].get<int>(), (*rest)["H"].get<double>(), with_shelf["H"].get<double>(),
      without["H"].get<double>(), live.direction_deg, live.half_angle_deg, live.h_relative,
      empty.direction_deg, empty.half_angle_deg, empty.h_relative);
  for (std::size_t i = 0; i < with_shelf["cameras"].size(); ++i) {
    std::printf("  %s: %.3g deg from the shelf prediction, %.4f deg from the empty room's\n",
                (*rest)["cameras"][i]["id"].get<std::string>().c_str(),
                degrees_between(vec((*rest)["cameras"][i]["direction"]),
                                vec(with_shelf["cameras"][i]["direction"])),
                degrees_between(vec((*rest)["cameras"][i]["direction"]),
                                vec(without["cameras"][i]["direction"])));
  }
  EXPECT_LT(live.direction_deg, 0.5);
  EXPECT_LT(live.half_angle_deg, 0.5);
  EXPECT_LT(live.h_relative, 2e-3);
  // The shelf matters: the empty room's prediction is far from both (ten times the tolerances).
  EXPECT_GT(models.direction_deg, 5.0);
  EXPECT_GT(empty.direction_deg, 5.0);
  EXPECT_GT(models.h_relative, 2e-2);

  // The coverage raster at rest: cam1 owns no cell whose centre the shelf hides from it (the
  // tag's among them), nobody owns a cell inside the shelf, and the tag's cell is someone else's.
  const auto reply = test::http(port, "GET", "/api/v1/coverage", {}, test::kViewerToken);
  ASSERT_EQ(reply.status, 200) << reply.body;
  const json cov = reply.json();
  ASSERT_EQ(cov["resolution"], cov["site_resolution"]);  // the site's own grid, not a sample
  const auto& ids = cov["camera_ids"];
  const auto cam1_at = std::find(ids.begin(), ids.end(), "cam1");
  ASSERT_NE(cam1_at, ids.end());
  const int cam1 = static_cast<int>(cam1_at - ids.begin());
  const std::vector<int> owner = cov["owner"].get<std::vector<int>>();
  const Eigen::Vector3d lo = vec(cov["min"]), hi = vec(cov["max"]);
  const Eigen::Vector3i n(cov["resolution"][0], cov["resolution"][1], cov["resolution"][2]);
  ASSERT_EQ(owner.size(), static_cast<std::size_t>(n.prod()));
  std::vector<coverage::Obstacle> boxes;
  for (const auto& b : scene["environment"]["obstacles"])
    boxes.push_back({vec(b["min"]), vec(b["max"])});
  ASSERT_EQ(boxes.size(), 1u);
  const Eigen::Vector3d p1 = vec(scene["cameras"][0]["position"]);
  ASSERT_EQ(scene["cameras"][0]["id"], "cam1");
  const auto cell_of = [&](const Eigen::Vector3d& x) {
    Eigen::Vector3i ijk;
    for (int a = 0; a < 3; ++a) {
      const double u = (x[a] - lo[a]) / (hi[a] - lo[a]) * n[a];
      ijk[a] = std::clamp(static_cast<int>(std::floor(u)), 0, n[a] - 1);
    }
    return static_cast<std::size_t>(ijk.x() + n.x() * (ijk.y() + n.y() * ijk.z()));
  };
  int hidden = 0, inside = 0, cam1_cells = 0;
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Eigen::Vector3d x(lo.x() + (i + 0.5) * (hi.x() - lo.x()) / n.x(),
                                lo.y() + (j + 0.5) * (hi.y() - lo.y()) / n.y(),
                                lo.z() + (k + 0.5) * (hi.z() - lo.z()) / n.z());
        const std::size_t flat = static_cast<std::size_t>(i + n.x() * (j + n.y() * k));
        cam1_cells += owner[flat] == cam1 ? 1 : 0;
        if (coverage::contains(boxes[0], x)) {
          ++inside;
          EXPECT_EQ(owner[flat], -1) << "cell " << flat << " inside the shelf";
        } else if (!coverage::clear_line_of_sight(boxes, p1, x)) {
          ++hidden;
          EXPECT_NE(owner[flat], cam1) << "cell " << flat << " behind the shelf";
        }
      }
    }
  }
  const Eigen::Vector3d tag0 = vec(scene["tags"][0]["position"]);
  ASSERT_FALSE(coverage::clear_line_of_sight(boxes, p1, tag0));
  const int tag_owner = owner[cell_of(tag0)];
  std::printf(
      "cam1 owns %d cells; %d cells hidden from it by the shelf, %d inside it; tag 0's "
      "cell is owned by %s\n",
      cam1_cells, hidden, inside,
      tag_owner < 0 ? "nobody"
                    : ids[static_cast<std::size_t>(tag_owner)].get<std::string>().c_str());
  EXPECT_NE(tag_owner, cam1);
  EXPECT_GE(tag_owner, 0);  // another camera covers it
  EXPECT_GT(cam1_cells, 1000);
  EXPECT_GT(hidden, 1000);
  EXPECT_GT(inside, 100);
}

// The scan with the tags to find (the printed configuration as it is: base-only density, a tags
// section): the tags camsim's detector-facing pictures let ptzcovd find, after the scan and at
// rest.
json tags_after_scan(const std::string& scene, const fs::path& dir) {
  test::CamsimProcess sim(PTZCOV_BIN, scene);
  EXPECT_TRUE(sim.ready());
  if (!sim.ready()) return {};
  test::write_daemon_files(sim, dir);  // the tokens, and the loop timings to copy
  json doc = json::parse(sim.print_config(/*find_tags=*/true));
  doc["loop"] = json::parse(std::ifstream(dir / "config.json"))["loop"];
  doc["loop"]["io_timeout_s"] = 5.0;  // snapshots are rendered (seconds under the sanitizers)
  std::ofstream(dir / "config.json") << doc.dump(2);
  test::DaemonProcess daemon(dir);
  EXPECT_TRUE(daemon.ready()) << daemon.process().output();
  if (!daemon.ready()) return {};
  const auto rest = test::wait_for_state(
      daemon.port(),
      [](const json& s) { return s["scan"]["state"] == "done" && s["converged"] == true; }, 240s);
  EXPECT_TRUE(rest) << test::http(daemon.port(), "GET", "/api/v1/scan").body;
  if (!rest) return {};
  const auto tags = test::http(daemon.port(), "GET", "/api/v1/tags", {}, test::kViewerToken);
  EXPECT_EQ(tags.status, 200) << tags.body;
  return tags.json()["tags"];
}

std::vector<std::string> seen_by(const json& tags, int id) {
  for (const auto& t : tags)
    if (t["id"] == id) return t["seen_by"].get<std::vector<std::string>>();
  return {};
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

// With the tags to find: ptzcovd's scan finds both tags in the shelf room, but tag 0 only through
// the cameras that see it (camsim draws the shelf in front of it for cam1), while in the empty
// room cam1 is among the cameras that see it.
TEST(PtzcovdShelf, TheScanFindsTag0ButNotThroughCam1WhichTheShelfHidesItFrom) {
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "shelf-tags");
  json empty_scene = json::parse(std::ifstream(kShelfScene));
  empty_scene["environment"].erase("obstacles");
  fs::create_directories(dir);
  const fs::path empty_path = dir / "no-shelf-scene.json";
  std::ofstream(empty_path) << empty_scene.dump(2);
  const json shelf = tags_after_scan(kShelfScene, dir / "shelf");
  const json empty = tags_after_scan(empty_path.string(), dir / "empty");
  ASSERT_TRUE(shelf.is_array() && empty.is_array());
  std::printf("tag 0 seen by [%s] with the shelf, [%s] without; tag 1 by [%s] and [%s]\n",
              joined(seen_by(shelf, 0)).c_str(), joined(seen_by(empty, 0)).c_str(),
              joined(seen_by(shelf, 1)).c_str(), joined(seen_by(empty, 1)).c_str());
  EXPECT_EQ(shelf.size(), 2u) << shelf.dump();
  EXPECT_EQ(empty.size(), 2u) << empty.dump();
  const auto with = seen_by(shelf, 0), without = seen_by(empty, 0);
  EXPECT_FALSE(with.empty());
  EXPECT_EQ(std::count(with.begin(), with.end(), "cam1"), 0);
  EXPECT_EQ(std::count(without.begin(), without.end(), "cam1"), 1);
}

}  // namespace
}  // namespace ptzcov
