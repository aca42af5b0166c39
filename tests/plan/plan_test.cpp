// The placement planner: its search against exhaustive search over every subset, and ptzcov plan
// as a user runs it (a real process, its JSON, its errors).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>

#include <nlohmann/json.hpp>

#include "planner.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/fields/reader.hpp"
#include "ptzcov/scenario/scenario.hpp"
#include "ptzcov/test/process.hpp"

namespace {

namespace test = ptzcov::test;
namespace fs = std::filesystem;
namespace plan = ptzcov::plan;
namespace coverage = ptzcov::coverage;
namespace scenario = ptzcov::scenario;
using nlohmann::json;

std::string example(const std::string& name) {
  return std::string(PTZCOV_SOURCE_DIR) + "/docs/examples/" + name;
}

fs::path scratch() {
  return test::scratch_dir("plan");
}

std::string write_text(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string write(const std::string& name, const json& doc) {
  return write_text(name, doc.dump(1));
}

test::Outcome run(std::vector<std::string> args) {
  args.insert(args.begin(), {PTZCOV_BIN, "plan"});
  return test::run(std::move(args));
}

// A site and its candidates read as ptzcov plan reads them, with its scorer (the CLI's defaults:
// 30 iterations, rest at 0.01 degrees).
struct Planning {
  scenario::Scenario sc;
  coverage::Engine engine{{.threads = 2}};
  std::unique_ptr<plan::Scorer> scorer;

  Planning(const std::string& scenario_path, const std::string& candidates_path)
      : sc(scenario::parse_scenario_text(test::slurp(scenario_path))) {
    const json doc = json::parse(test::slurp(scenario_path));
    coverage::SensingParams defaults;
    scenario::parse_model(doc.at("model"), "model", defaults);
    auto candidates = plan::parse_candidates(json::parse(test::slurp(candidates_path)), sc.site,
                                             defaults, sc.ids);
    plan::start_poses(engine, sc.site, candidates);
    scorer = std::make_unique<plan::Scorer>(engine, sc.site, sc.model, sc.cameras,
                                            std::move(candidates), plan::ConvergeOptions{});
  }
  int index_of(const std::string& id) const {
    const auto& c = scorer->candidates();
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c[k].id == id) return static_cast<int>(k);
    return -1;
  }
  std::vector<int> indices(const json& chosen) const {
    std::vector<int> out;
    for (const json& c : chosen) out.push_back(index_of(c.at("id").get<std::string>()));
    return out;
  }
  std::string names(const std::vector<int>& subset) const {
    std::string out;
    for (int c : subset)
      out += (out.empty() ? "" : ",") + scorer->candidates()[static_cast<std::size_t>(c)].id;
    return out;
  }
};

// ---------------------------------------------------------------------------------------------
// The score.

TEST(Planner, ConvergedScoreIsTheHOfItsPoseAtRestAndNoLessThanAtTheStart) {
  Planning p(example("plan_store.json"), example("plan_store_candidates.json"));
  const std::vector<int> subset = {0, 3, 5};
  const plan::Converged& r = p.scorer->score(subset);
  ASSERT_TRUE(r.at_rest) << r.iterations << " iterations";
  EXPECT_GT(r.iterations, 1);
  std::vector<coverage::Camera> start;
  for (int c : subset) start.push_back(p.scorer->candidates()[static_cast<std::size_t>(c)].camera);
  const double H0 = p.engine.diagram(p.sc.site, p.sc.model, start).H;
  EXPECT_GT(r.H, H0);
  // H is the diagram's at the returned pose, and one more step moves no camera past the
  // tolerance.
  EXPECT_EQ(p.engine.diagram(p.sc.site, p.sc.model, r.cameras).H, r.H);
  const auto step = coverage::discrete_step(p.engine, p.sc.site, p.sc.model, r.cameras);
  for (std::size_t i = 0; i < r.cameras.size(); ++i) {
    EXPECT_LT(std::abs(r.cameras[i].half_angle - step.next[i].half_angle), 1.75e-4);
    EXPECT_LT((r.cameras[i].direction - step.next[i].direction).norm(), 1.75e-4);
  }
  // The subset's order does not matter, and a subset met again is not run again.
  const std::int64_t runs = p.scorer->evaluations();
  EXPECT_EQ(p.scorer->score({5, 0, 3}).H, r.H);
  EXPECT_EQ(p.scorer->evaluations(), runs);
  EXPECT_EQ(p.scorer->reused(), 1);
}

// Each mount starts looking at the weighted centre of the cells it has a line of sight to,
// computed here cell by cell with the spec's segment test. From the west wall's middle, between
// the two shelf rows, that is not the store's weighted centre.
Eigen::VectorXd seen_centre(const coverage::Site& site, const Eigen::VectorXd& p) {
  Eigen::VectorXd moment = Eigen::VectorXd::Zero(site.grid().dim());
  double mass = 0.0;
  for (std::int64_t j = 0; j < site.grid().cell_count(); ++j) {
    const Eigen::VectorXd x = site.grid().centre(j);
    if (!coverage::clear_line_of_sight(site.obstacles(), p, x)) continue;
    moment += site.weights()[static_cast<std::size_t>(j)] * x;
    mass += site.weights()[static_cast<std::size_t>(j)];
  }
  return moment / mass;
}

TEST(Planner, StartDirectionLooksAtTheWeightedCentreOfWhatTheMountSees) {
  Planning shelves(example("plan_store.json"), example("plan_store_candidates.json"));
  Planning empty(example("plan_store_empty.json"), example("plan_store_candidates.json"));
  for (const Planning* p : {&shelves, &empty}) {
    for (const auto& c : p->scorer->candidates()) {
      const Eigen::VectorXd expected =
          (seen_centre(p->sc.site, c.camera.position) - c.camera.position).normalized();
      EXPECT_LT((c.camera.direction - expected).norm(), 1e-12) << c.id;
      // The half-angle starts at the middle of (0, 90) degrees.
      EXPECT_DOUBLE_EQ(c.camera.half_angle, std::numbers::pi / 4);
    }
  }
  const auto& with = shelves.scorer->candidates()[static_cast<std::size_t>(shelves.index_of("w"))];
  const auto& without = empty.scorer->candidates()[static_cast<std::size_t>(empty.index_of("w"))];
  EXPECT_GT((with.camera.direction - without.camera.direction).norm(), 0.05);
}

// ---------------------------------------------------------------------------------------------
// ptzcov plan against exhaustive search.

struct Site {
  std::string name, scenario, candidates;
  int cameras;
};

// The same score the CLI uses, computed here over all C(n, N) subsets.
void expect_within_two_percent_of_exhaustive(const Site& s) {
  const test::Outcome r =
      run({s.scenario, "--candidates", s.candidates, "--cameras", std::to_string(s.cameras)});
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  Planning p(s.scenario, s.candidates);
  const std::vector<int> best = plan::exhaustive_best(*p.scorer, s.cameras);
  const double best_H = p.scorer->score(best).H;
  const double H = out.at("H").get<double>();
  const std::vector<int> chosen = p.indices(out.at("chosen"));
  ASSERT_EQ(chosen.size(), static_cast<std::size_t>(s.cameras));
  // The CLI's H is this library's score of the set it printed.
  EXPECT_NEAR(p.scorer->score(chosen).H, H, 1e-12 * best_H);
  EXPECT_GE(H, 0.98 * best_H);
  EXPECT_LE(H, best_H * (1 + 1e-12));
  std::cout << "[ plan     ] " << s.name << ": N=" << s.cameras << " of " << p.scorer->size()
            << ", plan {" << p.names(chosen) << "} H=" << H << " (greedy "
            << out.at("greedy_H").get<double>() << "), exhaustive {" << p.names(best)
            << "} H=" << best_H << ", ratio " << H / best_H << ", " << out.at("evaluations")
            << " evaluations against " << p.scorer->evaluations() << " for exhaustive\n";
}

TEST(PlanCli, StoreWithShelvesWithinTwoPercentOfExhaustive) {
  for (int n : {2, 3}) {
    expect_within_two_percent_of_exhaustive({"store with shelves", example("plan_store.json"),
                                             example("plan_store_candidates.json"), n});
  }
}

// Why the swaps: on the empty store greedy's first pick (nw, the best single mount) is not in the
// best set of three, and greedy alone ends more than 2 % below it; one exchange reaches it.
TEST(PlanCli, GreedyAloneFallsShortOnTheEmptyStoreAndOneSwapRecoversIt) {
  const std::string sc = example("plan_store_empty.json");
  const std::string cands = example("plan_store_candidates.json");
  const test::Outcome greedy = run({sc, "--candidates", cands, "--cameras", "3", "--no-swap"});
  const test::Outcome swapped = run({sc, "--candidates", cands, "--cameras", "3"});
  ASSERT_EQ(greedy.code, 0) << greedy.err;
  ASSERT_EQ(swapped.code, 0) << swapped.err;
  Planning p(sc, cands);
  const double best_H = p.scorer->score(plan::exhaustive_best(*p.scorer, 3)).H;
  const json g = json::parse(greedy.out), s = json::parse(swapped.out);
  EXPECT_LT(g["H"].get<double>(), 0.98 * best_H);
  EXPECT_EQ(g["trace"][0]["add"], "nw");
  EXPECT_EQ(s["trace"].size(), 4u);
  EXPECT_EQ(s["trace"][3]["remove"], "nw");
  EXPECT_NEAR(s["H"].get<double>(), best_H, 1e-12 * best_H);
  std::cout << "[ plan     ] empty store, N=3: greedy " << g["H"] << " ("
            << g["H"].get<double>() / best_H << " of exhaustive), greedy+swap " << s["H"] << "\n";
}

TEST(PlanCli, EmptyStoreWithinTwoPercentOfExhaustive) {
  for (int n : {2, 3}) {
    expect_within_two_percent_of_exhaustive({"empty store", example("plan_store_empty.json"),
                                             example("plan_store_candidates.json"), n});
  }
}

// A 3-D hall, 10 x 8 x 4 m in 20 x 16 x 8 cells, with wall mounts at 3.5 m (some on pan/tilt
// heads), with and without a shelf block.
json hall(bool shelf) {
  json env = {{"min", {0, 0, 0}}, {"max", {10, 8, 4}}, {"resolution", {20, 16, 8}}};
  if (shelf) env["obstacles"] = json::parse(R"([{"min": [3, 3, 0], "max": [7, 4.5, 2.5]}])");
  return {{"environment", env},
          {"model",
           {{"sensing", "unlimited"},
            {"R", 7},
            {"kappa", 3},
            {"sigma", 2},
            {"lambda", 2},
            {"epsilon", 0.01}}},
          {"density", json::parse(R"({"base": 0.2, "gaussians": [
             {"mean": [5, 1.5, 1], "sigma": 1.2, "weight": 5},
             {"mean": [5, 6.5, 1], "sigma": 1.2, "weight": 5},
             {"mean": [8.5, 4, 0.5], "sigma": 1.0, "weight": 4}]})")},
          {"cameras", json::array()}};
}

json hall_candidates() {
  return json::parse(R"({"candidates": [
    {"id": "s1", "position": [2.5, 0, 3.5]},
    {"id": "s2", "position": [7.5, 0, 3.5],
     "limits": {"pan_tilt": {"forward": [0, 1, 0], "up": [0, 0, 1], "pan_deg": [-80, 80],
                             "tilt_deg": [-80, 0]}, "half_angle_deg": [5, 40]}},
    {"id": "n1", "position": [2.5, 8, 3.5]},
    {"id": "n2", "position": [7.5, 8, 3.5], "half_angle_deg": 30},
    {"id": "w", "position": [0, 4, 3.5]},
    {"id": "e", "position": [10, 4, 3.5],
     "limits": {"cone": {"axis": [-1, 0, -0.3], "half_angle_deg": 70}}},
    {"id": "c", "position": [5, 4, 4], "R": 5}]})");
}

TEST(PlanCli, HallIn3DWithAndWithoutAShelfWithinTwoPercentOfExhaustive) {
  const std::string candidates = write("hall_candidates.json", hall_candidates());
  expect_within_two_percent_of_exhaustive(
      {"3-D hall", write("hall.json", hall(false)), candidates, 2});
  expect_within_two_percent_of_exhaustive(
      {"3-D hall with a shelf", write("hall_shelf.json", hall(true)), candidates, 2});
  expect_within_two_percent_of_exhaustive(
      {"3-D hall with a shelf", write("hall_shelf.json", hall(true)), candidates, 3});
}

// Mounts on pan/tilt heads and cones start within their limits and the law keeps them there.
TEST(Planner, LimitedMountsStartAndStayWithinTheirLimits) {
  Planning p(write("hall_limits.json", hall(true)),
             write("hall_limits_candidates.json", hall_candidates()));
  const int s2 = p.index_of("s2"), e = p.index_of("e");
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const auto check = [&](const coverage::Camera& cam, int which, const std::string& when) {
    const Eigen::VectorXd& d = cam.direction;
    if (which == s2) {  // forward +y, up +z (left is -x): pan [-80, 80], tilt [-80, 0]
      EXPECT_LE(std::abs(std::atan2(-d[0], d[1]) * kDeg), 80 + 1e-9) << when;
      EXPECT_LE(std::asin(d[2]) * kDeg, 1e-9) << when;
      EXPECT_GE(std::asin(d[2]) * kDeg, -80 - 1e-9) << when;
      EXPECT_GE(cam.half_angle * kDeg, 5 - 1e-9) << when;
      EXPECT_LE(cam.half_angle * kDeg, 40 + 1e-9) << when;
    } else {  // within 70 degrees of (-1, 0, -0.3)
      const Eigen::Vector3d axis = Eigen::Vector3d(-1, 0, -0.3).normalized();
      EXPECT_LE(std::acos(std::min(1.0, axis.dot(Eigen::Vector3d(d)))) * kDeg, 70 + 1e-9) << when;
    }
  };
  const auto& c = p.scorer->candidates();
  check(c[static_cast<std::size_t>(s2)].camera, s2, "s2 start");
  check(c[static_cast<std::size_t>(e)].camera, e, "e start");
  // s2's start half-angle is the middle of its limits; n2 keeps the one its file gives.
  EXPECT_NEAR(c[static_cast<std::size_t>(s2)].camera.half_angle * kDeg, 22.5, 1e-12);
  EXPECT_NEAR(c[static_cast<std::size_t>(p.index_of("n2"))].camera.half_angle * kDeg, 30, 1e-12);
  const plan::Converged& r = p.scorer->score({s2, e});
  ASSERT_EQ(r.cameras.size(), 2u);
  check(r.cameras[0], std::min(s2, e), "converged");
  check(r.cameras[1], std::max(s2, e), "converged");
}

// ---------------------------------------------------------------------------------------------
// What the shelves change.

json plan_of(const std::string& scenario_path, int n) {
  const test::Outcome r = run({scenario_path, "--candidates", example("plan_store_candidates.json"),
                               "--cameras", std::to_string(n)});
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? json::parse(r.out) : json::object();
}

std::set<std::string> ids(const json& chosen) {
  std::set<std::string> out;
  for (const json& c : chosen) out.insert(c.at("id").get<std::string>());
  return out;
}

// The shelves take weight out of the store and hide the aisles from one another: the best H
// drops, and the plan changes from mounts facing the open floor to mounts that each look down
// an aisle, so that every aisle's hot spot is in some chosen camera's line of sight.
TEST(PlanCli, ShelvesLowerHAndSpreadTheMountsOverTheAisles) {
  for (int n : {2, 3}) {
    const json empty = plan_of(example("plan_store_empty.json"), n);
    const json shelves = plan_of(example("plan_store.json"), n);
    ASSERT_FALSE(empty.empty());
    ASSERT_FALSE(shelves.empty());
    EXPECT_LT(shelves["H"].get<double>(), empty["H"].get<double>()) << n;
    EXPECT_NE(ids(shelves["chosen"]), ids(empty["chosen"])) << n;
    std::cout << "[ plan     ] N=" << n << ": empty store H=" << empty["H"]
              << ", with shelves H=" << shelves["H"] << "\n";
  }
  // Three cameras, three aisles: each hot spot (the density's means) is seen by a chosen mount.
  // (The README's table shows these two plans.)
  const json shelves = plan_of(example("plan_store.json"), 3);
  EXPECT_EQ(ids(shelves["chosen"]), (std::set<std::string>{"sw", "e", "ne"}));
  EXPECT_EQ(ids(plan_of(example("plan_store_empty.json"), 3)["chosen"]),
            (std::set<std::string>{"sw", "s", "ne"}));
  const auto sc = scenario::parse_scenario_text(test::slurp(example("plan_store.json")));
  for (const auto& g : sc.site.density().gaussians) {
    bool seen = false;
    for (const json& c : shelves["chosen"]) {
      const Eigen::Vector2d p(c["position"][0].get<double>(), c["position"][1].get<double>());
      seen = seen || coverage::clear_line_of_sight(sc.site.obstacles(), p, g.mean);
    }
    EXPECT_TRUE(seen) << "hot spot (" << g.mean.transpose() << ") hidden from every chosen mount";
  }
}

// ---------------------------------------------------------------------------------------------
// The JSON and the options.

TEST(PlanCli, PrintsTheChosenMountsTheirPosesHTraceAndEvaluations) {
  const json out = plan_of(example("plan_store_empty.json"), 3);
  ASSERT_EQ(out["chosen"].size(), 3u);
  EXPECT_EQ(out["cameras"], 3);
  EXPECT_EQ(out["candidates"], 8);
  EXPECT_EQ(out["installed"].size(), 0u);
  EXPECT_EQ(out["search"], "greedy+swap");
  for (const json& c : out["chosen"]) {
    const double x = c["direction"][0], y = c["direction"][1];
    EXPECT_NEAR(std::hypot(x, y), 1.0, 1e-9);
    EXPECT_NEAR(c["azimuth_deg"].get<double>(), std::atan2(y, x) * 180 / std::numbers::pi, 1e-9);
    EXPECT_GT(c["half_angle_deg"].get<double>(), 0.0);
    EXPECT_LT(c["half_angle_deg"].get<double>(), 90.0);
  }
  // Three greedy steps, then swaps; each step's H is no less than the one before, and the last
  // is the plan's.
  const json& trace = out["trace"];
  ASSERT_GE(trace.size(), 3u);
  for (std::size_t k = 0; k < trace.size(); ++k) {
    EXPECT_EQ(trace[k]["step"], k < 3 ? "greedy" : "swap") << k;
    if (k > 0) {
      EXPECT_GE(trace[k]["H"].get<double>(), trace[k - 1]["H"].get<double>()) << k;
    }
  }
  EXPECT_EQ(trace.back()["H"].get<double>(), out["H"].get<double>());
  EXPECT_EQ(trace[2]["H"].get<double>(), out["greedy_H"].get<double>());
  // Greedy alone scores 8 + 7 + 6 sets.
  EXPECT_GE(out["evaluations"].get<int>(), 21);
  EXPECT_TRUE(out["law"]["at_rest"].get<bool>());
  EXPECT_GE(out["seconds"].get<double>(), 0.0);

  const test::Outcome greedy =
      run({example("plan_store_empty.json"), "--candidates", example("plan_store_candidates.json"),
           "--cameras", "3", "--no-swap"});
  ASSERT_EQ(greedy.code, 0) << greedy.err;
  const json g = json::parse(greedy.out);
  EXPECT_EQ(g["search"], "greedy");
  EXPECT_EQ(g["evaluations"], 21);
  EXPECT_EQ(g["H"].get<double>(), out["greedy_H"].get<double>());
}

TEST(PlanCli, RendersThePlannedSite) {
  const fs::path png = scratch() / "store.png";
  fs::remove(png);
  const test::Outcome r =
      run({example("plan_store.json"), "--candidates", example("plan_store_candidates.json"),
           "--cameras", "2", "--render", png.string(), "--render-width", "300"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
}

TEST(PlanCli, OutputDoesNotDependOnTheThreads) {
  const auto plan_with = [](const std::string& threads) {
    const test::Outcome r =
        run({example("plan_store.json"), "--candidates", example("plan_store_candidates.json"),
             "--cameras", "3", "--threads", threads});
    EXPECT_EQ(r.code, 0) << r.err;
    json out = json::parse(r.out);
    out.erase("seconds");
    return out.dump();
  };
  EXPECT_EQ(plan_with("1"), plan_with("3"));
}

// The scenario's cameras are installed ones: they stay in every evaluation, and the law moves
// them too; the plan adds mounts around them.
TEST(PlanCli, ScenarioCamerasAreInstalledAndKept) {
  json sc = json::parse(test::slurp(example("plan_store_empty.json")));
  sc["cameras"] = json::parse(
      R"([{"id": "old", "position": [0, 8], "direction": [1, -1], "half_angle_deg": 30}])");
  const std::string path = write("store_installed.json", sc);
  const test::Outcome r =
      run({path, "--candidates", example("plan_store_candidates.json"), "--cameras", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);
  ASSERT_EQ(out["installed"].size(), 1u);
  EXPECT_EQ(out["installed"][0]["id"], "old");
  // Next to a camera at the north-west corner, the mount beside it adds least.
  EXPECT_NE(out["chosen"][0]["id"], "nw");
  Planning p(path, example("plan_store_candidates.json"));
  const std::vector<int> best = plan::exhaustive_best(*p.scorer, 1);
  EXPECT_EQ(out["chosen"][0]["id"], p.scorer->candidates()[static_cast<std::size_t>(best[0])].id);
  EXPECT_GT(out["H"].get<double>(),
            plan_of(example("plan_store_empty.json"), 1)["H"].get<double>());

  // An installed camera's id is taken.
  const json clash = json::parse(R"({"candidates": [{"id": "old", "position": [6, 0]}]})");
  const test::Outcome bad =
      run({path, "--candidates", write("clash.json", clash), "--cameras", "1"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("candidates[0].id: duplicate id \"old\""), std::string::npos) << bad.err;
}

struct BadCandidates {
  std::string name;
  std::function<void(json&)> edit;  // applied to the store's candidates
  std::string field;                // must be named on stderr
};

void PrintTo(const BadCandidates& bad, std::ostream* os) {
  *os << bad.name;
}

class PlanCliBadCandidates : public ::testing::TestWithParam<BadCandidates> {};

TEST_P(PlanCliBadCandidates, OneLineNamingTheFileAndFieldExitTwoNoStdout) {
  const auto& bad = GetParam();
  json doc = json::parse(test::slurp(example("plan_store_candidates.json")));
  bad.edit(doc);
  const std::string path = write(bad.name + ".json", doc);
  const test::Outcome r = run({example("plan_store.json"), "--candidates", path, "--cameras", "2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(path + ": " + bad.field), std::string::npos) << r.err;
}

const BadCandidates kBadCandidates[] = {
    {"missing_list", [](json& j) { j.erase("candidates"); }, "candidates: missing"},
    {"empty_list", [](json& j) { j["candidates"] = json::array(); },
     "candidates: must list at least one"},
    {"not_an_object", [](json& j) { j["candidates"][2] = 3; }, "candidates[2]: expected an object"},
    {"duplicate_id", [](json& j) { j["candidates"][3]["id"] = "sw"; },
     "candidates[3].id: duplicate id \"sw\""},
    {"empty_id", [](json& j) { j["candidates"][1]["id"] = ""; }, "candidates[1].id: must not be"},
    {"position_3d",
     [](json& j) {
       j["candidates"][0]["position"] = {0, 0, 3};
     },
     "candidates[0].position: expected 2"},
    {"outside_box",
     [](json& j) {
       j["candidates"][4]["position"] = {12.5, 8};
     },
     "candidates[4].position[0]: outside the environment box [0, 12]"},
    {"inside_shelf",
     [](json& j) {
       j["candidates"][5]["position"] = {6, 5};
     },
     "candidates[5].position: inside environment.obstacles[1]"},
    {"direction_given",
     [](json& j) {
       j["candidates"][6]["direction"] = {1, 0};
     },
     "candidates[6].direction: not a candidate field"},
    {"unknown_field", [](json& j) { j["candidates"][7]["mount_height"] = 3; },
     "candidates[7].mount_height: unknown field"},
    {"half_angle_95", [](json& j) { j["candidates"][0]["half_angle_deg"] = 95; },
     "candidates[0].half_angle_deg: must be in (0, 90)"},
    {"R_negative", [](json& j) { j["candidates"][1]["R"] = -1; }, "candidates[1].R: must be > 0"},
    {"bad_limit_range",
     [](json& j) {
       j["candidates"][2]["limits"] = {{"half_angle_deg", {40, 10}}};
     },
     "candidates[2].limits.half_angle_deg: need [min, max]"},
    {"half_angle_outside_limits",
     [](json& j) {
       j["candidates"][2]["limits"] = {{"half_angle_deg", {10, 20}}};
       j["candidates"][2]["half_angle_deg"] = 30;
     },
     "candidates[2].half_angle_deg: outside limits.half_angle_deg"},
    {"cone_zero_axis",
     [](json& j) {
       j["candidates"][3]["limits"] = {{"cone", {{"axis", {0, 0}}, {"half_angle_deg", 30}}}};
     },
     "candidates[3].limits.cone.axis: must not be the zero vector"},
};

INSTANTIATE_TEST_SUITE_P(Table, PlanCliBadCandidates, ::testing::ValuesIn(kBadCandidates),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(PlanCli, RejectsBadOptionsAndFiles) {
  const std::string sc = example("plan_store.json");
  const std::string cands = example("plan_store_candidates.json");
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  for (const Case& c : std::vector<Case>{
           {{sc, "--cameras", "2"}, "--candidates: required"},
           {{sc, "--candidates", cands}, "--cameras: required"},
           {{sc, "--candidates", cands, "--cameras", "0"}, "--cameras"},
           {{sc, "--candidates", cands, "--cameras", "9"}, "--cameras: 9 exceeds the 8 candidates"},
           {{sc, "--candidates", cands, "--cameras", "2", "--iterations", "0"}, "--iterations"},
           {{sc, "--candidates", cands, "--cameras", "2", "--tolerance-deg", "0"},
            "--tolerance-deg: must be > 0"},
           {{sc, "--candidates", (scratch() / "nope.json").string(), "--cameras", "2"},
            "nope.json: cannot read"},
           {{sc, "--candidates", write_text("not_json.json", "{\"candidates\": ["), "--cameras",
             "2"},
            "malformed JSON"},
           {{(scratch() / "nope.json").string(), "--candidates", cands, "--cameras", "2"},
            "nope.json: cannot read"},
           {{"--candidates", cands, "--cameras", "2"}, "expected one SCENARIO.json"},
       }) {
    const test::Outcome r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.needle;
    EXPECT_TRUE(r.out.empty()) << c.needle;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
  }
  // The scenario's own errors are named as ptzcov simulate names them.
  json bad = json::parse(test::slurp(sc));
  bad["environment"]["obstacles"][0]["max"][1] = 1;
  const test::Outcome r =
      run({write("bad_shelf.json", bad), "--candidates", cands, "--cameras", "2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("environment.obstacles[0].max[1]: must be >= min[1]"), std::string::npos)
      << r.err;
}

}  // namespace
