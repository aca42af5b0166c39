// ptzcov simulate as a user runs it: a real process, its stdout, stderr and exit code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ptzcov/test/process.hpp"

namespace {

namespace test = ptzcov::test;
namespace fs = std::filesystem;
using nlohmann::json;

using test::Outcome;
using test::slurp;

fs::path scratch() {
  return test::scratch_dir("simulate_cli");
}

test::Outcome run(std::vector<std::string> args) {
  args.insert(args.begin(), {PTZCOV_BIN, "simulate"});
  return test::run(std::move(args));
}

std::string scenario_path(const std::string& name) {
  return std::string(PTZCOV_SHARED_DIR) + "/spec/scenarios/" + name;
}

json base_scenario() {
  return json::parse(slurp(scenario_path("fig4_four_limited_uniform.json")));
}

std::string write_scenario(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(SimulateCli, PrintsOneEntryPerIterationFromZero) {
  const Outcome r = run({scenario_path("fig4_one_unlimited_uniform.json"), "--iterations", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  ASSERT_EQ(out.at("trajectory").size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(out["trajectory"][k]["iteration"], k);
  EXPECT_EQ(out["trajectory"][0]["cameras"][0]["id"], "c1");
  EXPECT_TRUE(r.err.empty()) << "no progress line when stderr is not a terminal";
}

TEST(SimulateCli, IsDeterministicByteForByteWhateverTheThreads) {
  const std::string sc = scenario_path("fig4_four_unlimited_mix32.json");
  const Outcome a = run({sc, "--iterations", "8"});
  const Outcome b = run({sc, "--iterations", "8"});
  const Outcome c = run({sc, "--iterations", "8", "--threads", "1"});
  ASSERT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(a.out, c.out);
}

TEST(SimulateCli, ContinuousLawTakesEulerOptions) {
  const Outcome r = run({scenario_path("fig4_one_limited_peak73.json"), "--law", "continuous",
                         "--dt", "0.05", "--kv", "2", "--ka", "4", "--iterations", "10"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["law"], "continuous");
  EXPECT_GT(out["trajectory"][10]["H"].get<double>(), out["trajectory"][0]["H"].get<double>());
}

TEST(SimulateCli, RendersAPng) {
  for (const char* name : {"fig4_four_limited_mix32.json", "fig4_one_unlimited_peak73.json"}) {
    const std::string png = (scratch() / (std::string(name) + ".png")).string();
    fs::remove(png);
    const Outcome r = run({scenario_path(name), "--iterations", "30", "--render", png});
    ASSERT_EQ(r.code, 0) << r.err;
    const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    EXPECT_EQ(img.cols, 800 + 48);
    // The first camera's colour (BGR 40, 40, 220) marks its position and field of view.
    int red = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) red += img.at<cv::Vec3b>(y, x) == cv::Vec3b(40, 40, 220);
    EXPECT_GT(red, 200) << name;
  }
}

struct BadInput {
  std::string name;
  std::function<void(json&)> edit;  // applied to a valid scenario
  std::string field;                // must be named on stderr
};

class SimulateCliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(SimulateCliBadInput, OneLineNamingTheFieldExitTwoNoStdout) {
  const auto& bad = GetParam();
  json sc = base_scenario();
  bad.edit(sc);
  const Outcome r = run({write_scenario(bad.name + ".json", sc.dump()), "--iterations", "2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(bad.field), std::string::npos) << r.err;
}

json box(double x0, double y0, double x1, double y1) {
  return {{"min", {x0, y0}}, {"max", {x1, y1}}};
}

const BadInput kBadInputs[] = {
    {"obstacles_not_a_list", [](json& j) { j["environment"]["obstacles"] = box(1, 1, 2, 2); },
     "environment.obstacles: "},
    {"obstacle_wrong_dimension",
     [](json& j) {
       j["environment"]["obstacles"] = {{{"min", {1, 1, 1}}, {"max", {2, 2}}}};
     },
     "environment.obstacles[0].min: "},
    {"obstacle_min_above_max",
     [](json& j) {
       j["environment"]["obstacles"] = {box(1, 1, 2, 2), box(3, 4, 5, 3)};
     },
     "environment.obstacles[1].max[1]: must be >= min[1]"},
    {"obstacle_not_finite",
     [](json& j) {
       j["environment"]["obstacles"] = {box(1, 1, 2, 2)};
       j["environment"]["obstacles"][0]["max"][0] = "inf";
     },
     "environment.obstacles[0].max[0]: "},
    {"obstacle_unknown_field",
     [](json& j) {
       j["environment"]["obstacles"] = {box(1, 1, 2, 2)};
       j["environment"]["obstacles"][0]["height"] = 2;
     },
     "environment.obstacles[0].height: "},
    {"camera_inside_obstacle",
     [](json& j) {
       j["environment"]["obstacles"] = {box(4, 4, 5, 5), box(9, -1, 11, 1)};
     },
     "cameras[1].position: inside environment.obstacles[1]"},
    {"obstacles_cover_every_cell",
     [](json& j) {
       j["environment"]["obstacles"] = {box(0.01, 0.01, 9.99, 5), box(0.01, 5, 9.99, 9.99)};
     },
     "environment.obstacles: cover every cell centre"},
    {"missing_model", [](json& j) { j.erase("model"); }, "model: missing"},
    {"mistyped_R", [](json& j) { j["model"]["R"] = "seven"; }, "model.R: expected a number"},
    {"unknown_sensing", [](json& j) { j["model"]["sensing"] = "fisheye"; }, "model.sensing"},
    {"position_3d",
     [](json& j) {
       j["cameras"][0]["position"] = {0, 0, 0};
     },
     "cameras[0].position: expected 2"},
    {"mean_1d",
     [](json& j) {
       j["density"]["gaussians"] = {{{"mean", {1}}, {"sigma", 1}, {"weight", 1}}};
     },
     "density.gaussians[0].mean"},
    {"nan_as_string", [](json& j) { j["cameras"][1]["direction"][0] = "NaN"; },
     "cameras[1].direction[0]"},
    {"zero_direction",
     [](json& j) {
       j["cameras"][2]["direction"] = {0, 0};
     },
     "cameras[2].direction: must not be the zero"},
    {"half_angle_0", [](json& j) { j["cameras"][0]["half_angle_deg"] = 0; },
     "cameras[0].half_angle_deg: must be in (0, 90)"},
    {"half_angle_90", [](json& j) { j["cameras"][0]["half_angle_deg"] = 90; },
     "cameras[0].half_angle_deg"},
    {"R_zero", [](json& j) { j["model"]["R"] = 0; }, "model.R: must be > 0"},
    {"sigma_negative", [](json& j) { j["model"]["sigma"] = -2; }, "model.sigma: must be > 0"},
    {"kappa_negative", [](json& j) { j["model"]["kappa"] = -1; }, "model.kappa"},
    {"lambda_negative", [](json& j) { j["model"]["lambda"] = -0.5; }, "model.lambda: must be >= 0"},
    {"camera_sigma_zero", [](json& j) { j["cameras"][3]["sigma"] = 0; }, "cameras[3].sigma"},
    {"resolution_zero",
     [](json& j) {
       j["environment"]["resolution"] = {0, 10};
     },
     "environment.resolution[0]: must be > 0"},
    {"resolution_fraction",
     [](json& j) {
       j["environment"]["resolution"] = {10.5, 10};
     },
     "environment.resolution[0]: expected an integer"},
    {"over_cell_budget",
     [](json& j) {
       j["environment"]["resolution"] = {100000, 100000};
     },
     "environment.resolution: grid exceeds the cell budget"},
    {"empty_box",
     [](json& j) {
       j["environment"]["max"] = {0, 10};
     },
     "environment.max[0]: must exceed min"},
    {"unknown_field", [](json& j) { j["model"]["resoltion"] = 3; },
     "model.resoltion: unknown field"},
    {"duplicate_id", [](json& j) { j["cameras"][1]["id"] = "c1"; }, "cameras[1].id: duplicate"},
    {"epsilon_one", [](json& j) { j["model"]["epsilon"] = 1; }, "model.epsilon"},
    {"cameras_not_array",
     [](json& j) {
       j["cameras"] = {{"id", "x"}};
     },
     "cameras: expected an array"},
};

INSTANTIATE_TEST_SUITE_P(Table, SimulateCliBadInput, ::testing::ValuesIn(kBadInputs),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(SimulateCli, RejectsUnreadableAndMalformedFiles) {
  Outcome r = run({(scratch() / "does-not-exist.json").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("does-not-exist.json: cannot read"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = run({write_scenario("truncated.json", base_scenario().dump().substr(0, 40))});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("malformed JSON"), std::string::npos) << r.err;
  r = run({write_scenario("overflow.json", R"({"environment": {"min": [0, 1e999]}})")});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(SimulateCli, RejectsBadOptions) {
  const std::string sc = scenario_path("fig4_one_limited_uniform.json");
  for (const auto& args : std::vector<std::vector<std::string>>{
           {sc, "--law", "fast"},
           {sc, "--iterations", "-1"},
           {sc, "--dt", "0"},
           {sc, "--law", "continuous", "--dt", "0.5", "--ka", "3"},
           {sc, "--bogus"},
           {}}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// "obstacles": [] is the paper's model: the same bytes as a scenario without the key.
TEST(SimulateCli, AnEmptyObstacleListChangesNoBit) {
  json sc = json::parse(slurp(scenario_path("fig4_four_unlimited_mix32.json")));
  const Outcome open = run({write_scenario("no_key.json", sc.dump()), "--iterations", "6"});
  sc["environment"]["obstacles"] = json::array();
  const Outcome empty = run({write_scenario("empty_list.json", sc.dump()), "--iterations", "6"});
  ASSERT_EQ(open.code, 0) << open.err;
  ASSERT_EQ(empty.code, 0) << empty.err;
  EXPECT_EQ(open.out, empty.out);
}

// Obstacles are drawn filled, and the part of a camera's cell a box hides is hatched in the
// camera's colour: behind the wall stub at x = 7 .. 7.2, seen from c1 at the origin.
TEST(SimulateCli, RendersObstaclesAndTheShadowsTheyCast) {
  const std::string boxed =
      std::string(PTZCOV_SOURCE_DIR) + "/tests/coverage/obstacles/room2d_limited.json";
  json open = json::parse(slurp(boxed));
  open["environment"].erase("obstacles");
  const std::string open_path = write_scenario("room2d_open.json", open.dump());
  const auto red_behind_wall = [&](const std::string& scenario, cv::Vec3b& box_centre) {
    const std::string png = (scratch() / (fs::path(scenario).stem().string() + ".png")).string();
    const Outcome r = run({scenario, "--iterations", "0", "--render", png});
    EXPECT_EQ(r.code, 0) << r.err;
    const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
    EXPECT_FALSE(img.empty());
    // 800 px over 10 m, a 24 px margin, y up: world (x, y) is pixel (24 + 80 x, 824 - 80 y).
    const auto at = [&](double x, double y) {
      return cv::Point(static_cast<int>(24 + 80 * x), static_cast<int>(824 - 80 * y));
    };
    box_centre = img.at<cv::Vec3b>(at(4.5, 5.0));
    int red = 0;
    for (int y = at(0, 3.4).y; y < at(0, 1.0).y; ++y)
      for (int x = at(7.5, 0).x; x < at(9.3, 0).x; ++x)
        red += img.at<cv::Vec3b>(y, x) == cv::Vec3b(40, 40, 220);
    return red;
  };
  cv::Vec3b open_centre, boxed_centre;
  const int open_red = red_behind_wall(open_path, open_centre);
  const int boxed_red = red_behind_wall(boxed, boxed_centre);
  EXPECT_EQ(boxed_centre, cv::Vec3b(70, 70, 70));  // the pillar's fill
  EXPECT_NE(open_centre, cv::Vec3b(70, 70, 70));
  EXPECT_GT(boxed_red, 2000);
  EXPECT_GT(boxed_red, 4 * open_red + 500) << "open " << open_red;
}

// What a camsim scene's camera can reach, read straight from its JSON (degrees): the lens's
// half-angles and, for the level mounts these tests use, pan about z from +x and tilt as the
// elevation.
struct Reach {
  double alpha_lo, alpha_hi, pan_lo, pan_hi, tilt_lo, tilt_hi;
};

std::vector<Reach> reach_of(const json& scene) {
  std::vector<Reach> out;
  for (const json& c : scene.at("cameras")) {
    for (const char* axis : {"yaw_deg", "pitch_deg", "roll_deg"})
      EXPECT_EQ(c["mount"].value(axis, 0.0), 0.0) << "these checks assume a level mount";
    const json& pan = c["pan"]["angle_deg"];
    const json& tilt = c["tilt"]["angle_deg"];
    out.push_back({c["lens"]["tele_vfov_deg"].get<double>() / 2,
                   c["lens"]["wide_vfov_deg"].get<double>() / 2,
                   std::min(pan[0].get<double>(), pan[1].get<double>()),
                   std::max(pan[0].get<double>(), pan[1].get<double>()),
                   std::min(tilt[0].get<double>(), tilt[1].get<double>()),
                   std::max(tilt[0].get<double>(), tilt[1].get<double>())});
  }
  return out;
}

// The poses of the trajectory that the scene's cameras cannot take, one line each.
std::vector<std::string> out_of_reach(const json& scene, const json& trajectory) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  constexpr double kSlackDeg = 1e-6;
  const auto reach = reach_of(scene);
  std::vector<std::string> problems;
  const auto check = [&](double x, double lo, double hi, const std::string& what) {
    if (x < lo - kSlackDeg || x > hi + kSlackDeg) {
      problems.push_back(what + " " + std::to_string(x) + " outside [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
    }
  };
  for (const json& point : trajectory) {
    for (std::size_t i = 0; i < reach.size(); ++i) {
      const json& c = point["cameras"][i];
      const Reach& r = reach[i];
      const std::string where = "iteration " + std::to_string(point["iteration"].get<int>()) + " " +
                                c["id"].get<std::string>();
      check(c["half_angle_deg"].get<double>(), r.alpha_lo, r.alpha_hi, where + " half-angle");
      const json& d = c["direction"];
      const double x = d[0].get<double>(), y = d[1].get<double>(), z = d[2].get<double>();
      check(std::atan2(z, std::hypot(x, y)) * kDeg, r.tilt_lo, r.tilt_hi, where + " tilt");
      if (r.pan_hi - r.pan_lo < 360.0) {
        check(std::atan2(y, x) * kDeg, r.pan_lo, r.pan_hi, where + " pan");
      }
    }
  }
  return problems;
}

std::string first_of(const std::vector<std::string>& problems) {
  return problems.empty()
             ? ""
             : problems.front() + " (and " + std::to_string(problems.size() - 1) + " more)";
}

json demo_scene() {
  return json::parse(slurp(test::demo_scene_path()));
}

// The demo room as camsim serves it: lenses that stop at 14 degrees. The offline prediction
// must be one these cameras can reach, from the pose they start in.
TEST(SimulateCli, SceneCamerasKeepTheirLensAndMountLimits) {
  const json scene = demo_scene();
  const Outcome r = run({test::demo_scene_path(), "--scene", "--iterations", "100"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json trajectory = json::parse(r.out).at("trajectory");
  ASSERT_EQ(trajectory.size(), 101u);
  const auto problems = out_of_reach(scene, trajectory);
  EXPECT_TRUE(problems.empty()) << first_of(problems);
  // The law wants wider views than the lenses give: some camera ends at its wide end.
  double widest = 0.0;
  for (const json& c : trajectory.back()["cameras"])
    widest = std::max(widest, c["half_angle_deg"].get<double>());
  EXPECT_NEAR(widest, reach_of(scene)[0].alpha_hi, 1e-9);
}

// Narrower ranges than the demo's: the scene's initial view is out of reach (half-angle 14 on a
// 10-degree lens, tilts above -60), so the cameras start from the nearest reachable pose, as
// camsim does, and every step stays within pan [-10, 10] and tilt [-80, -60].
TEST(SimulateCli, SceneCamerasStartFromTheirReachableInitialPose) {
  json scene = demo_scene();
  for (json& c : scene["cameras"]) {
    c["pan"]["angle_deg"] = {-10, 10};
    c["tilt"]["angle_deg"] = {-80, -60};
    c["lens"]["wide_vfov_deg"] = 20;
  }
  const std::string path = write_scenario("narrow-scene.json", scene.dump());
  const Outcome r = run({path, "--scene", "--iterations", "30"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json trajectory = json::parse(r.out).at("trajectory");
  const auto problems = out_of_reach(scene, trajectory);
  EXPECT_TRUE(problems.empty()) << first_of(problems);
  for (const json& c : trajectory[0]["cameras"]) {
    EXPECT_NEAR(c["half_angle_deg"].get<double>(), 10.0, 1e-9) << c["id"];
  }
  // cam2 looks along (2.5, 0, -3.85) in the scene, 57 degrees down: it starts at -60.
  const json& d = trajectory[0]["cameras"][1]["direction"];
  EXPECT_NEAR(std::atan2(d[2].get<double>(), std::hypot(d[0].get<double>(), d[1].get<double>())) *
                  180.0 / std::numbers::pi,
              -60.0, 1e-6);
}

// A scene camera the simulator cannot model is refused by camsim's parser, naming the field.
TEST(SimulateCli, SceneWithABadLensIsRefusedNamingTheField) {
  json scene = demo_scene();
  scene["cameras"][2]["lens"]["tele_vfov_deg"] = 40;
  const Outcome r = run({write_scenario("bad-lens.json", scene.dump()), "--scene"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("cameras[2].lens.tele_vfov_deg"), std::string::npos) << r.err;
}

TEST(SimulateCli, CellBudgetFlagRaisesTheLimit) {
  json sc = base_scenario();
  sc["environment"]["resolution"] = {50, 40};
  const std::string path = write_scenario("budget.json", sc.dump());
  EXPECT_EQ(run({path, "--max-cells", "1999", "--iterations", "1"}).code, 2);
  EXPECT_EQ(run({path, "--max-cells", "2000", "--iterations", "1"}).code, 0);
}

}  // namespace
