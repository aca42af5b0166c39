// The control loop on the fake driver: the demo room's three cameras as `camsim --print-config`
// describes them, with "driver": "fake", in-process, no sleeps longer than a poll. It converges
// as the offline law predicts with H never decreasing; a stuck camera, a dead one and a
// calibration wider than the camera neither stall nor flap it.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "log_capture.hpp"
#include "offline_law.hpp"
#include "ptzcov/camsim/ptzcovd_config.hpp"
#include "ptzcov/camsim/render.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/daemon/control_loop.hpp"
#include "ptzcov/drivers/camera_model.hpp"
#include "ptzcov/fake/fake_camera.hpp"
#include "ptzcov/fake/fake_options.hpp"
#include "ptzcov/test/process.hpp"

namespace ptzcov {
namespace {

using nlohmann::json;

constexpr double kStepS = 0.2;  // fake time per camera call: a move takes a few polls

// The demo room: each camera fake, starting where camsim starts it and turning at its speeds.
daemon::DaemonConfig demo_fake_config(const std::function<void(json&)>& edit) {
  const camsim::Scene scene = camsim::load_scene(test::demo_scene_path());
  json doc = camsim::ptzcovd_config(scene, "127.0.0.1", 8081, {}, /*find_tags=*/false);
  for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
    json& cam = doc["cameras"][i];
    const camsim::SimCamera& sim = scene.cameras[i];
    cam["driver"] = "fake";
    for (const char* key : {"url", "user", "password"}) cam.erase(key);
    cam["fake"] = {
        {"initial",
         {{"pan", sim.initial.pan}, {"tilt", sim.initial.tilt}, {"zoom", sim.initial.zoom}}},
        {"speed", {{"pan", sim.pan_speed}, {"tilt", sim.tilt_speed}, {"zoom", sim.zoom_speed}}}};
  }
  if (edit) edit(doc);
  daemon::DaemonConfig config = daemon::parse_config(doc);
  config.loop.io_timeout_s = 1.0;
  config.loop.settle_poll_s = 0.001;
  config.loop.settle_timeout_s = 0.2;
  config.loop.retry_min_s = 1e-4;  // an offline camera is retried at the next iteration
  config.loop.retry_max_s = 1e-4;
  return config;
}

struct FakeSite {
  explicit FakeSite(const std::function<void(json&)>& edit = {}) : config(demo_fake_config(edit)) {
    factory = [this](const daemon::CameraConfig& c) {
      auto made = daemon::make_fake_camera(c, fake::stepping_clock(kStepS));
      cams[c.id] = dynamic_cast<fake::FakeCamera*>(made.get());
      return made;
    };
  }
  // The same cameras showing camsim's render of the room at their pose in every snapshot.
  static FakeSite with_snapshots() {
    FakeSite site;
    site.factory = [](const daemon::CameraConfig& c) {
      static const camsim::Scene scene = camsim::load_scene(test::demo_scene_path());
      fake::Setup setup = fake::resolve(c.fake, c.calibration, c.id, "fake");
      const auto sim = std::find_if(scene.cameras.begin(), scene.cameras.end(),
                                    [&](const auto& s) { return s.id == c.id; });
      setup.snapshot = [sim](const drivers::NativePose& pose) {
        return camsim::encode_jpeg(camsim::render(scene, *sim, pose));
      };
      return std::make_unique<fake::FakeCamera>(std::move(setup), fake::stepping_clock(kStepS));
    };
    return site;
  }

  daemon::DaemonConfig config;
  daemon::CameraFactory factory;
  std::map<std::string, fake::FakeCamera*> cams;  // owned by the loop's links
};

// Runs until converged (at most `limit` iterations), every camera online throughout.
std::vector<daemon::IterationReport> run(daemon::ControlLoop& loop, int limit = 60) {
  std::vector<daemon::IterationReport> reports;
  for (int k = 0; k < limit; ++k) {
    reports.push_back(loop.step());
    for (const auto& c : reports.back().cameras) {
      EXPECT_TRUE(c.online) << "iteration " << k + 1 << ", " << c.id << ": " << c.last_error;
    }
    if (reports.back().converged) break;
  }
  return reports;
}

TEST(ControlLoopFake, ConvergesOnTheDemoRoomAsTheOfflineLawPredicts) {
  FakeSite site;
  daemon::ControlLoop loop(site.config, site.factory);
  const auto reports = run(loop);
  ASSERT_TRUE(reports.back().converged) << "not at rest after " << reports.size();
  ASSERT_GE(reports.size(), 3u);
  RecordProperty("iterations", static_cast<int>(reports.size()));
  for (std::size_t k = 1; k < reports.size(); ++k) {
    EXPECT_GE(reports[k].H, reports[k - 1].H - 1e-9 * reports[k - 1].H) << "iteration " << k + 1;
  }
  EXPECT_GT(reports.back().H, reports.front().H * 1.05);

  test::expect_offline_law_agrees(loop, reports);
}

// cam2's MoveStatus says MOVING forever. Its first settle waits settle_timeout_s and reports it;
// afterwards its rest is judged by position, so every later iteration polls it no more than its
// motion needs, and since the fake arrives exactly the loop runs as it does without the fault.
TEST(ControlLoopFake, AStuckCameraCostsOneTimeoutAndTheOthersGoOn) {
  FakeSite healthy_site;
  daemon::ControlLoop healthy(healthy_site.config, healthy_site.factory);
  const auto expected = run(healthy);

  FakeSite site;
  daemon::ControlLoop loop(site.config, site.factory);
  site.cams.at("cam2")->set_faults({.stuck_moving = true});
  std::vector<daemon::IterationReport> reports;
  std::int64_t reads = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    reports.push_back(loop.step());
    const auto& r = reports.back();
    const auto& cam2 = r.cameras[1];
    ASSERT_TRUE(cam2.online) << cam2.last_error;
    EXPECT_TRUE(cam2.move_status_stuck) << "iteration " << k + 1;
    EXPECT_NE(cam2.last_error.find("still reports MOVING"), std::string::npos) << cam2.last_error;
    EXPECT_NEAR(r.H, expected[k].H, 1e-12 * expected[k].H) << "iteration " << k + 1;
    const std::int64_t now_reads = site.cams.at("cam2")->calls().reads;
    if (k > 0 && cam2.target_native) {
      // One refresh, the reads its motion takes at its speeds, two still polls, one spare.
      const auto& from = *cam2.native;
      const auto& to = *cam2.target_native;
      const auto& speed = site.config.cameras[1].fake.speed;
      const double calls = std::max({std::abs(to.pan - from.pan) / (*speed.pan * kStepS),
                                     std::abs(to.tilt - from.tilt) / (*speed.tilt * kStepS),
                                     std::abs(to.zoom - from.zoom) / (*speed.zoom * kStepS)});
      EXPECT_LE(now_reads - reads, 1 + static_cast<std::int64_t>(std::ceil(calls)) + 3)
          << "iteration " << k + 1;
    }
    reads = now_reads;
  }
  EXPECT_EQ(reports.back().converged, expected.back().converged);
  EXPECT_FALSE(reports.back().cameras[0].move_status_stuck);
}

// cam3 dies after three iterations: it goes offline at once, the loop goes on with cam1 and
// cam2 (they are still read and moved, its cell goes to them); back, it rejoins.
TEST(ControlLoopFake, ACameraDyingMidRunLeavesTheLoopAndTheOthersGoing) {
  FakeSite site;
  daemon::ControlLoop loop(site.config, site.factory);
  daemon::IterationReport before;
  for (int k = 0; k < 3; ++k) {
    before = loop.step();
    for (const auto& c : before.cameras)  // announced online by the first report only
      EXPECT_EQ(c.status_changed, k == 0) << c.id << " at iteration " << before.iteration;
  }
  ASSERT_FALSE(before.converged);
  site.cams.at("cam3")->set_faults({.offline = true});
  const auto moves = [&](const char* id) { return site.cams.at(id)->calls().moves; };
  const std::int64_t moves1 = moves("cam1"), moves3 = moves("cam3");

  const auto dead = loop.step();
  EXPECT_FALSE(dead.cameras[2].online);
  EXPECT_NE(dead.cameras[2].last_error.find("unreachable"), std::string::npos);
  EXPECT_TRUE(dead.cameras[0].online && dead.cameras[1].online);
  EXPECT_EQ(dead.model_camera_ids, (std::vector<std::string>{"cam1", "cam2"}));
  EXPECT_GT(dead.H, 0.0);
  EXPECT_TRUE(dead.cameras[2].status_changed);
  EXPECT_FALSE(dead.cameras[0].status_changed || dead.cameras[1].status_changed);
  const auto after = loop.step();
  EXPECT_FALSE(after.cameras[2].status_changed) << "still offline is no transition";
  EXPECT_GE(after.cameras[0].cell_mass + after.cameras[1].cell_mass,
            before.cameras[0].cell_mass + before.cameras[1].cell_mass);
  EXPECT_GT(moves("cam1"), moves1);
  EXPECT_EQ(moves("cam3"), moves3);
  EXPECT_EQ(after.cameras[2].io_errors, 2);  // one failed read, one failed reconnect

  site.cams.at("cam3")->set_faults({});
  const auto back = loop.step();
  EXPECT_TRUE(back.cameras[2].online) << back.cameras[2].last_error;
  EXPECT_TRUE(back.cameras[2].status_changed);
  EXPECT_EQ(back.model_camera_ids.size(), 3u);
  const auto rest = run(loop);
  EXPECT_TRUE(rest.back().converged);
}

// cam1 advertises zoom 0.2..1 where its calibration says 0..1, and the law wants it wide (zoom
// 0): the targets stay inside what it advertises, it never goes offline, the mismatch is
// logged once.
TEST(ControlLoopFake, ACalibrationWiderThanTheCameraIsClampedReportedOnceAndDoesNotFlap) {
  FakeSite site([](json& doc) {
    doc["cameras"][0]["fake"]["ranges"] = {{"zoom", {0.2, 1.0}}};
    doc["cameras"][0]["fake"]["initial"]["zoom"] = 0.3;
  });
  test::LogCapture log;
  daemon::ControlLoop loop(site.config, site.factory);
  const auto reports = run(loop);
  EXPECT_TRUE(reports.back().converged);
  for (const auto& r : reports) {
    ASSERT_TRUE(r.cameras[0].target_native.has_value());
    EXPECT_GE(r.cameras[0].target_native->zoom, 0.2);
    ASSERT_EQ(r.cameras[0].range_mismatches.size(), 1u);
    EXPECT_TRUE(r.cameras[1].range_mismatches.empty());
  }
  EXPECT_EQ(reports.back().cameras[0].io_errors, 0);
  EXPECT_EQ(site.cams.at("cam1")->calls().connects, 1);
  EXPECT_NEAR(reports.back().cameras[0].native->zoom, 0.2, 1e-9);  // as wide as it goes
  EXPECT_EQ(log.count(daemon::LogLevel::kWarning, "cam1: ", "zoom: calibrated native 0..1"), 1);
  EXPECT_NE(reports.back().cameras[0].last_error.find("advertised 0.2..1"), std::string::npos)
      << reports.back().cameras[0].last_error;
}

// The demo room's fake cameras rendering through camsim, online after one iteration, and a
// finder for the demo's 0.35 m tags.
struct TagRig {
  TagRig() : loop(site.config, site.factory) { loop.step(); }
  FakeSite site = FakeSite::with_snapshots();
  daemon::ControlLoop loop;
  daemon::TagsConfig tags = daemon::parse_tags(json{{"size_m", 0.35}});
  daemon::TagFinder finder{tags};
  daemon::ScanProgress progress;
};

// The paper's section V start: the cameras sweep the room and the finder places both tags.
TEST(ControlLoopFake, AScanVisitsEveryPlannedViewAndFindsBothTags) {
  TagRig rig;
  std::atomic<bool> cancel{false};
  std::atomic<std::int64_t> t{0};  // the cameras' threads stamp their looks concurrently
  const auto report =
      rig.loop.scan(rig.finder, rig.tags, rig.progress, cancel, [&] { return t += 100; });
  rig.finder.drain();
  EXPECT_GT(rig.progress.planned.load(), 20);
  EXPECT_EQ(rig.progress.done.load(), rig.progress.planned.load());
  EXPECT_EQ(report.submitted, rig.progress.planned.load() + 3);  // and the first look of each
  EXPECT_TRUE(report.problems.empty())
      << report.problems.front().camera << ": " << report.problems.front().reason;
  const camsim::Scene scene = camsim::load_scene(test::demo_scene_path());
  const auto found = rig.finder.tags();
  ASSERT_EQ(found.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_LT((found[k].position - scene.tags[k].position).norm(), 0.05) << "tag " << k;
    EXPECT_GE(found[k].seen_by.size(), 2u) << "tag " << k;
  }
}

TEST(ControlLoopFake, ACancelledScanVisitsNoView) {
  TagRig rig;
  std::atomic<bool> cancel{true};
  rig.loop.scan(rig.finder, rig.tags, rig.progress, cancel, [] { return std::int64_t{0}; });
  EXPECT_EQ(rig.progress.done.load(), 0);
}

// The re-check: one snapshot at rest per camera at its current pose, detection not waited for.
TEST(ControlLoopFake, ALookQueuesOneSnapshotAtRestPerCamera) {
  TagRig rig;
  const auto report = rig.loop.look(rig.finder, 1000);
  EXPECT_EQ(report.submitted, 3);
  EXPECT_TRUE(report.problems.empty())
      << report.problems.front().camera << ": " << report.problems.front().reason;
  rig.finder.drain();
  const auto outcomes = rig.finder.outcomes();
  ASSERT_EQ(outcomes.size(), 3u);
  for (const auto& [id, o] : outcomes) {
    EXPECT_EQ(o.error, "") << id;
    EXPECT_EQ(o.width, 640) << id;
  }
}

}  // namespace
}  // namespace ptzcov
