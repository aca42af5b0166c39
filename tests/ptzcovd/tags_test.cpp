// The paper's section V experiment with ptzcovd as deployed: camsim serves the demo room and its
// two tags; ptzcovd starts on the base-only density `camsim --print-config` gives, scans, finds
// the tags, builds (33) and comes to rest where `ptzcov simulate --scene` says for the density at
// the true tags. Then, while it runs, a tag carried 1 m is followed and a removed one forgotten.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <thread>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "daemon_client.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::degrees_between;
using test::vec;
using namespace std::chrono_literals;

const std::string kScene = test::demo_scene_path();

// Whether `x` lies in the camera's cone of view (the model's field of view) in a state document.
bool in_view(const json& camera, const Eigen::Vector3d& x) {
  if (camera["direction"].is_null()) return false;
  return degrees_between(vec(camera["direction"]), x - vec(camera["position"])) <
         camera["half_angle_deg"].get<double>();
}

int cameras_seeing(const json& state, const Eigen::Vector3d& x) {
  int n = 0;
  for (const auto& c : state["cameras"]) n += in_view(c, x) ? 1 : 0;
  return n;
}

const json* tag_with_id(const json& tags, int id) {
  for (const auto& t : tags)
    if (t["id"] == id) return &t;
  return nullptr;
}

// The scene's tags as camsim has them: id -> position.
std::map<int, Eigen::Vector3d> scene_tags() {
  std::map<int, Eigen::Vector3d> out;
  const json scene = json::parse(std::ifstream(kScene));
  for (const auto& t : scene.at("tags")) out[t.at("id").get<int>()] = vec(t.at("position"));
  return out;
}

// Writes the daemon's files with the printed config as it is (tags section, base-only density),
// the tests' loop timings, and a re-check and forget time short enough for a test.
fs::path write_tag_daemon_files(const test::CamsimProcess& sim, const fs::path& dir) {
  test::write_daemon_files(sim, dir);  // the tokens, and the loop timings to copy
  const fs::path path = dir / "config.json";
  json doc = json::parse(sim.print_config(/*find_tags=*/true));
  doc["loop"] = json::parse(std::ifstream(path))["loop"];
  // A snapshot is rendered by camsim: under the sanitizers that takes seconds, not the 1 s the
  // other tests give a camera call.
  doc["loop"]["io_timeout_s"] = 5.0;
  doc["tags"]["recheck_period_s"] = 1.0;
  doc["tags"]["forget_after_s"] = 3.0;
  std::ofstream(path) << doc.dump(2);
  return path;
}

bool at_rest_after_scan(const json& s) {
  return s["scan"]["state"] == "done" && s["converged"] == true;
}

TEST(PtzcovdTags, ScansFindsBothTagsAndComesToRestWhereTheSimulatorPredicts) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "tags");
  write_tag_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  test::StreamClient stream(daemon.port());
  ASSERT_TRUE(stream.connected());
  const int port = daemon.port();

  // The stream tells the scan's start, its views, its end and the tags found, all before the
  // first iteration: the loop waits for the scan.
  bool scanning = false, done = false, found = false;
  int views = 0;
  while (true) {
    const auto m = stream.next(60s);
    ASSERT_TRUE(m) << "no first iteration";
    if ((*m)["type"] == "scan") {
      scanning |= (*m)["scan"]["state"] == "scanning";
      done |= (*m)["scan"]["state"] == "done";
      // The stream tells the views in the order they were done, whichever camera did them.
      const int now = (*m)["scan"]["views_done"].get<int>();
      if ((*m)["scan"]["state"] == "scanning") {
        EXPECT_GE(now, views) << "scan progress went back";
      }
      views = std::max(views, now);
    }
    if ((*m)["type"] == "tags") found |= (*m)["tags"].size() == 2;
    if ((*m)["type"] == "iteration") break;
  }
  EXPECT_TRUE(scanning);
  EXPECT_TRUE(done);
  EXPECT_TRUE(found);
  EXPECT_GT(views, 20);
  // The paper's Fig. 5: the start (the density found, the cameras where they began), below the
  // outcome and each camera's annotated snapshot.
  const auto start_png = test::http(port, "GET", "/api/v1/coverage?format=png&width=640");
  ASSERT_EQ(start_png.status, 200) << start_png.body;
  std::ofstream(dir / "fig5-start.png", std::ios::binary) << start_png.body;

  const auto rest = test::wait_for_state(port, at_rest_after_scan, 240s);
  ASSERT_TRUE(rest) << test::http(port, "GET", "/api/v1/scan").body;
  const json scan = (*rest)["scan"];
  EXPECT_GT(scan["views_planned"].get<int>(), 20);
  EXPECT_EQ(scan["views_done"], scan["views_planned"]);
  EXPECT_EQ(scan["tags_found"], 2);
  std::printf("scan: %d views in %.1f s\n", scan["views_done"].get<int>(),
              (scan["finished_ms"].get<double>() - scan["started_ms"].get<double>()) / 1e3);
  EXPECT_TRUE(scan["problems"].empty()) << scan["problems"].dump();

  // Both tags within 10 cm, each in at least one camera's field of view at rest.
  const auto truth = scene_tags();
  ASSERT_EQ(truth.size(), 2u);
  const auto tags = test::http(port, "GET", "/api/v1/tags", {}, test::kViewerToken);
  ASSERT_EQ(tags.status, 200) << tags.body;
  const json found_tags = tags.json()["tags"];
  ASSERT_EQ(found_tags.size(), 2u) << tags.body;
  for (const auto& [id, position] : truth) {
    const json* t = tag_with_id(found_tags, id);
    ASSERT_NE(t, nullptr) << "tag " << id;
    const double error = (vec((*t)["position"]) - position).norm();
    std::printf("tag %d: %.1f mm from the truth, uncertainty %.1f mm, seen by %zu\n", id,
                error * 1e3, (*t)["uncertainty_m"].get<double>() * 1e3, (*t)["seen_by"].size());
    EXPECT_LT(error, 0.10) << "tag " << id;
    EXPECT_GE((*t)["seen_by"].size(), 1u);
    EXPECT_LT((*t)["uncertainty_m"].get<double>(), 0.05);
    EXPECT_GE(cameras_seeing(*rest, position), 1) << "tag " << id << " in no field of view";
  }

  // (33) in the density beside the operators' (none here): base 1, weight 10, sigma 0.8.
  const json density = test::http(port, "GET", "/api/v1/density").json();
  EXPECT_TRUE(density["gaussians"].empty());
  ASSERT_EQ(density["tags"].size(), 2u);
  for (const auto& c : density["tags"]) {
    EXPECT_EQ(c["source"], "tag");
    EXPECT_EQ(c["weight"], 10.0);
    EXPECT_EQ(c["sigma"], 0.8);
  }

  // The rest configuration is the simulator's for the density at the true tags, after as many
  // moves: the scan put every camera back where it started, so the law ran from the scene's
  // start. (The law creeps on for long after: still 0.1-0.2 degree a step at step 40 in this
  // room, so where it stops is the stopping rule's, tolerance_deg; the comparison is step for
  // step.)
  const int moves = (*rest)["iteration"].get<int>() - 1;
  const auto simulated =
      test::run({PTZCOV_BIN, "simulate", kScene, "--scene", "--iterations", std::to_string(moves)});
  ASSERT_EQ(simulated.code, 0) << simulated.err;
  const json expected = json::parse(simulated.out)["trajectory"].back();
  ASSERT_EQ(expected["iteration"], moves);
  std::printf("at rest after %d iterations: H %.6f, simulate --scene %.6f (%+.3f %%)\n",
              (*rest)["iteration"].get<int>(), (*rest)["H"].get<double>(),
              expected["H"].get<double>(),
              100 * ((*rest)["H"].get<double>() / expected["H"].get<double>() - 1));
  EXPECT_NEAR((*rest)["H"].get<double>(), expected["H"].get<double>(),
              0.01 * expected["H"].get<double>());
  for (std::size_t i = 0; i < expected["cameras"].size(); ++i) {
    const json& cam = (*rest)["cameras"][i];
    const double off =
        degrees_between(vec(cam["direction"]), vec(expected["cameras"][i]["direction"]));
    std::printf("%s: %.3f degrees from simulate --scene\n", cam["id"].get<std::string>().c_str(),
                off);
    EXPECT_LT(off, 2.0) << cam["id"];
    EXPECT_EQ(cam["snapshot_error"], nullptr) << cam["id"];
  }

  // Each camera's latest snapshot is served as the camera sent it.
  const auto jpeg =
      test::http(port, "GET", "/api/v1/cameras/cam1/snapshot", {}, test::kViewerToken);
  ASSERT_EQ(jpeg.status, 200) << jpeg.body;
  EXPECT_EQ(jpeg.content_type, "image/jpeg");
  ASSERT_GT(jpeg.body.size(), 1000u);
  EXPECT_EQ(static_cast<unsigned char>(jpeg.body[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(jpeg.body[1]), 0xD8);
  EXPECT_EQ(test::http(port, "GET", "/api/v1/cameras/nope/snapshot").status, 404);

  const auto rest_png = test::http(port, "GET", "/api/v1/coverage?format=png&width=640");
  ASSERT_EQ(rest_png.status, 200) << rest_png.body;
  std::ofstream(dir / "fig5-rest.png", std::ios::binary) << rest_png.body;
  // Annotated: the same picture with the tags outlined (more bytes than a re-encoding alone
  // would explain is not asserted; what is drawn is vision's Annotate tests').
  for (const std::string cam : {"cam1", "cam2", "cam3"}) {
    const auto drawn = test::http(port, "GET", "/api/v1/cameras/" + cam + "/snapshot?annotate=1",
                                  {}, test::kViewerToken);
    ASSERT_EQ(drawn.status, 200) << drawn.body;
    EXPECT_EQ(drawn.content_type, "image/jpeg");
    EXPECT_EQ(static_cast<unsigned char>(drawn.body.at(0)), 0xFF);
    std::ofstream(dir / ("fig5-" + cam + ".jpg"), std::ios::binary) << drawn.body;
  }
  EXPECT_EQ(test::http(port, "GET", "/api/v1/cameras/cam1/snapshot?annotate=2").status, 400);

  // Carried 1 m within a camera's view: the re-check moves its component and the network comes
  // to rest around it.
  const Eigen::Vector3d from = truth.at(0);
  Eigen::Vector3d to = from;
  int best = 0;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * std::numbers::pi * k / 16;
    const Eigen::Vector3d x = from + Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    if (x.x() < 0.5 || x.x() > 4.5 || x.y() < 0.5 || x.y() > 6.0) continue;
    if (const int n = cameras_seeing(*rest, x); n > best) best = n, to = x;
  }
  ASSERT_GE(best, 1) << "no 1 m move keeps tag 0 in a view";
  const json moved = {
      {"size_m", 0.35}, {"position", {to.x(), to.y(), to.z()}}, {"rotation", {{"yaw_deg", 90}}}};
  const auto moved_at = std::chrono::steady_clock::now();
  ASSERT_EQ(test::http(sim.port_base(), "PUT", "/camsim/tags/0", moved.dump()).status, 200);
  const auto followed = test::wait_for_state(
      port,
      [&](const json& s) {
        const json* t = tag_with_id(s["tags"], 0);
        return t && (vec((*t)["position"]) - to).norm() < 0.10 && s["converged"] == true;
      },
      120s);
  ASSERT_TRUE(followed) << test::http(port, "GET", "/api/v1/tags").body;
  std::printf("moved 1 m: followed and at rest again after %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - moved_at).count());
  EXPECT_GE(cameras_seeing(*followed, to), 1);
  const json after = test::http(port, "GET", "/api/v1/density").json();
  ASSERT_EQ(after["tags"].size(), 2u);

  // Removed: forgotten once the views that should show it have missed it for forget_after_s.
  const auto removed_at = std::chrono::steady_clock::now();
  ASSERT_EQ(test::http(sim.port_base(), "DELETE", "/camsim/tags/1").status, 200);
  const auto forgotten = test::wait_for_state(
      port, [](const json& s) { return s["tags"].size() == 1u && s["converged"] == true; }, 120s);
  ASSERT_TRUE(forgotten) << test::http(port, "GET", "/api/v1/tags").body;
  std::printf("removed: forgotten and at rest again after %.1f s (forget_after_s 3)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - removed_at).count());
  EXPECT_EQ(forgotten->at("tags")[0]["id"], 0);
  EXPECT_EQ(test::http(port, "GET", "/api/v1/density").json()["tags"].size(), 1u);
}

// Without a tags section nothing is looked for: /tags is empty, a scan is refused, and there are
// no snapshots.
TEST(PtzcovdTags, WithoutATagsSectionAScanIsRefusedAndNothingIsLookedFor) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "no-tags");
  test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const int port = daemon.port();
  ASSERT_TRUE(test::wait_for_state(
      port, [](const json& s) { return s["converged"] == true; }, 60s));
  const auto refused = test::http(port, "POST", "/api/v1/scan", {}, test::kOperatorToken);
  EXPECT_EQ(refused.status, 409) << refused.body;
  EXPECT_EQ(refused.json()["error"]["field"], "tags");
  EXPECT_EQ(test::http(port, "POST", "/api/v1/scan", {}, test::kViewerToken).status, 403);
  EXPECT_EQ(test::http(port, "GET", "/api/v1/tags").json(), json::parse(R"({"tags": []})"));
  EXPECT_EQ(test::http(port, "GET", "/api/v1/scan").json()["state"], "idle");
  EXPECT_EQ(test::http(port, "GET", "/api/v1/cameras/cam1/snapshot").status, 503);
  EXPECT_TRUE(test::http(port, "GET", "/api/v1/density").json()["tags"].empty());
}

// A scan asked for while paused waits for resume; cancelled before, it never runs.
TEST(PtzcovdTags, AScanRequestedWhilePausedWaitsAndACancelledOneNeverRuns) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "scan-paused");
  const fs::path config = write_tag_daemon_files(sim, dir);
  json doc = json::parse(std::ifstream(config));
  doc["tags"]["scan"]["on_start"] = false;
  doc["tags"]["recheck_period_s"] = 0;
  std::ofstream(config) << doc.dump(2);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const int port = daemon.port();
  ASSERT_TRUE(test::wait_for_state(
      port, [](const json& s) { return s["converged"] == true; }, 60s));
  EXPECT_EQ(test::http(port, "GET", "/api/v1/scan").json()["state"], "idle");
  ASSERT_EQ(test::http(port, "POST", "/api/v1/control/pause", {}, test::kOperatorToken).status,
            200);
  const auto asked = test::http(port, "POST", "/api/v1/scan", {}, test::kOperatorToken);
  ASSERT_EQ(asked.status, 202) << asked.body;
  EXPECT_EQ(asked.json()["state"], "pending");
  std::this_thread::sleep_for(1500ms);  // several of the loop's turns
  EXPECT_EQ(test::http(port, "GET", "/api/v1/scan").json()["state"], "pending");
  const auto cancelled = test::http(port, "DELETE", "/api/v1/scan", {}, test::kOperatorToken);
  ASSERT_EQ(cancelled.status, 200) << cancelled.body;
  EXPECT_EQ(cancelled.json()["state"], "cancelled");
  ASSERT_EQ(test::http(port, "POST", "/api/v1/control/resume", {}, test::kOperatorToken).status,
            200);
  std::this_thread::sleep_for(1500ms);
  const json after = test::http(port, "GET", "/api/v1/scan").json();
  EXPECT_EQ(after["state"], "cancelled");
  EXPECT_EQ(after["views_done"], 0);
  EXPECT_TRUE(test::http(port, "GET", "/api/v1/tags").json()["tags"].empty());
  // Asked again while running: it runs, then the tags are there.
  ASSERT_EQ(test::http(port, "POST", "/api/v1/scan", {}, test::kOperatorToken).status, 202);
  const auto done = test::wait_for_state(
      port, [](const json& s) { return s["scan"]["state"] == "done"; }, 120s);
  ASSERT_TRUE(done);
  EXPECT_EQ((*done)["tags"].size(), 2u);
}

// Bad snapshots (camsim's snapshot faults, over real HTTP with Digest) are the camera's
// snapshot_error in the state: the camera stays online, the loop and the other cameras go on,
// and a good snapshot clears it.
TEST(PtzcovdTags, BadSnapshotsAreACameraErrorInTheStateAndNothingStalls) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "bad-snapshots");
  const fs::path config = write_tag_daemon_files(sim, dir);
  json doc = json::parse(std::ifstream(config));
  doc["tags"]["scan"]["on_start"] = false;
  doc["tags"]["recheck_period_s"] = 0.3;
  std::ofstream(config) << doc.dump(2);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const int port = daemon.port();
  const int cam2 = sim.port_base() + 1;
  const auto error_of = [](const json& s, std::size_t i) {
    return s["cameras"][i]["snapshot_error"];
  };
  ASSERT_TRUE(test::wait_for_state(
      port, [&](const json& s) { return s["converged"] == true && error_of(s, 1).is_null(); },
      60s));
  // What each fault must be reported as (drivers/onvif for what is no JPEG, vision for the rest).
  const std::vector<std::pair<std::string, std::string>> faults = {
      {"truncated", "end-of-image"}, {"corrupt", "Corrupt JPEG data"}, {"html", "text/html"},
      {"wrong_type", "text/plain"},  {"huge", "not a JPEG"},
  };
  for (const auto& [mode, says] : faults) {
    SCOPED_TRACE(mode);
    const auto set = test::http(cam2, "POST", "/camsim/fault", json{{"snapshot", mode}}.dump());
    ASSERT_EQ(set.status, 200) << set.body;
    const auto reported = test::wait_for_state(
        port,
        [&](const json& s) {
          return error_of(s, 1).is_string() &&
                 error_of(s, 1).get<std::string>().find(says) != std::string::npos;
        },
        30s);
    ASSERT_TRUE(reported) << test::http(port, "GET", "/api/v1/state").body;
    EXPECT_EQ((*reported)["cameras"][1]["status"], "online");
    EXPECT_TRUE(error_of(*reported, 0).is_null());
    EXPECT_TRUE(error_of(*reported, 2).is_null());
    EXPECT_EQ(test::http(port, "GET", "/api/v1/health").status, 200);
    ASSERT_EQ(test::http(cam2, "DELETE", "/camsim/fault").status, 200);
    ASSERT_TRUE(test::wait_for_state(
        port, [&](const json& s) { return error_of(s, 1).is_null(); }, 30s));
  }
  // The last good snapshot is served; the daemon is still turning.
  EXPECT_EQ(test::http(port, "GET", "/api/v1/cameras/cam2/snapshot").status, 200);
  EXPECT_EQ(test::http(port, "GET", "/api/v1/health").json()["loop"], "running");
}

}  // namespace
}  // namespace ptzcov
