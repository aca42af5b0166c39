// ptzcovd's obstacles: GET|PUT /api/v1/obstacles against the real daemon and camsim over
// loopback: the round trip, refusals that name the field and change nothing, roles, the state
// directory across a restart, the loop woken by an edit, and the coverage raster on the new site.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "daemon_client.hpp"
#include "ptzcov/coverage/obstacle.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kScene = test::demo_scene_path();
const std::string kObstacles = "/api/v1/obstacles";

// JSON arrays and objects built explicitly: a braced list of one json is a copy, not an array.
template <class... Boxes>
json list(const Boxes&... boxes) {
  json a = json::array();
  (a.push_back(boxes), ...);
  return a;
}
json body_of(const json& boxes) {
  json body = json::object();
  body["obstacles"] = boxes;
  return body;
}
json box(const json& lo, const json& hi) {
  json b = json::object();
  b["min"] = lo;
  b["max"] = hi;
  return b;
}

// A shelf in the demo room (5 x 6.5 x 4 m, 0.1 m cells, cameras at x = 0.15 m, z = 3.85 m):
// 10 x 25 x 20 cell centres lie in it.
const json kShelf = box({2.0, 2.0, 0.0}, {3.0, 4.5, 2.0});
constexpr int kShelfCells = 10 * 25 * 20;
const json kPillar = box({4.0, 0.5, 0.0}, {4.3, 0.8, 4.0});

std::vector<coverage::Obstacle> boxes_of(const json& list) {
  std::vector<coverage::Obstacle> boxes;
  for (const auto& b : list) {
    coverage::Obstacle box{Eigen::VectorXd(3), Eigen::VectorXd(3)};
    for (std::size_t d = 0; d < 3; ++d) {
      box.min[static_cast<Eigen::Index>(d)] = b["min"][d].get<double>();
      box.max[static_cast<Eigen::Index>(d)] = b["max"][d].get<double>();
    }
    boxes.push_back(std::move(box));
  }
  return boxes;
}

// The raster's cell centres (cell index = ix + nx * (iy + ny * iz)).
Eigen::VectorXd centre_of(const json& raster, std::size_t index) {
  const auto n = raster["resolution"].get<std::vector<std::size_t>>();
  const std::size_t ix = index % n[0], iy = (index / n[0]) % n[1], iz = index / (n[0] * n[1]);
  Eigen::VectorXd x(3);
  const std::size_t i[3] = {ix, iy, iz};
  for (std::size_t d = 0; d < 3; ++d) {
    const double lo = raster["min"][d].get<double>(), hi = raster["max"][d].get<double>();
    x[static_cast<Eigen::Index>(d)] =
        lo + (static_cast<double>(i[d]) + 0.5) * (hi - lo) / static_cast<double>(n[d]);
  }
  return x;
}

struct Refusal {
  json body;
  std::string field;
  std::string says;  // part of the message
};

TEST(PtzcovdObstacles, PutReplacesValidatesAndPersistsAcrossARestart) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "obstacles-api");
  test::write_daemon_files(sim, dir);
  {
    test::DaemonProcess daemon(dir);
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    const int port = daemon.port();
    EXPECT_EQ(test::http(port, "GET", kObstacles, {}, test::kViewerToken).json(),
              body_of(json::array()));

    // Roles: reading is the viewer's, replacing the admin's alone.
    const std::string one = body_of(list(kShelf)).dump();
    EXPECT_EQ(test::http(port, "GET", kObstacles, {}, "").status, 401);
    EXPECT_EQ(test::http(port, "PUT", kObstacles, one, "").status, 401);
    EXPECT_EQ(test::http(port, "PUT", kObstacles, one, test::kViewerToken).status, 403);
    EXPECT_EQ(test::http(port, "PUT", kObstacles, one, test::kOperatorToken).status, 403);

    // Refusals name the field, and nothing changes: not the answer, not the state on disk.
    const json bad_max = box({1.0, 1.0, 0.0}, {2.0, 0.5, 1.0});
    const json on_cam1 = box({0.0, 0.5, 3.0}, {1.0, 1.5, 4.0});  // cam1 at y 1.08
    const json everything = box({0.0, 0.0, 0.0}, {5.0, 6.5, 4.0});
    json coloured = box({1.0, 1.0, 0.0}, {2.0, 2.0, 1.0});
    coloured["colour"] = "red";
    json many = json::array();
    for (int k = 0; k < 257; ++k)
      many.push_back(box({4.0, 0.01 * k, 0.0}, {4.005, 0.01 * k + 0.005, 0.5}));
    const std::vector<Refusal> refusals = {
        {body_of(list(kShelf, kPillar, bad_max)), "obstacles[2].max[1]", "must be >= min[1]"},
        {body_of(list(kShelf, on_cam1)), "obstacles[1]", "cameras[0].position"},
        {body_of(list(everything)), "obstacles", "cover every cell centre"},
        {body_of(many), "obstacles", "at most 256 boxes, got 257"},
        {body_of(list(box({1.0, 1.0}, {2.0, 2.0, 1.0}))), "obstacles[0].min", ""},
        {body_of(list(box({1.0, "a", 0.0}, {2.0, 2.0, 1.0}))), "obstacles[0].min[1]", ""},
        {body_of(list(coloured)), "obstacles[0].colour", ""},
        {json::parse(R"({"boxes": []})"), "boxes", "unknown field"},
        {json::object(), "obstacles", "missing"},
        {body_of(kShelf), "obstacles", "expected an array"},
    };
    const auto files_before = test::state_files(dir / "state");
    const json state_before = test::http(port, "GET", "/api/v1/state").json();
    for (const auto& r : refusals) {
      const auto reply = test::http(port, "PUT", kObstacles, r.body.dump());
      EXPECT_EQ(reply.status, 400) << r.body << ": " << reply.body;
      const json error = json::parse(reply.body)["error"];
      EXPECT_EQ(error["code"], "invalid") << reply.body;
      EXPECT_EQ(error["field"], r.field) << reply.body;
      EXPECT_NE(error["message"].get<std::string>().find(r.says), std::string::npos) << reply.body;
    }
    EXPECT_EQ(test::http(port, "GET", kObstacles).json(), body_of(json::array()));
    EXPECT_EQ(test::state_files(dir / "state"), files_before);
    EXPECT_EQ(test::http(port, "GET", "/api/v1/state").json()["config_revision"],
              state_before["config_revision"]);

    // Accepted: the answer, GET /obstacles and GET /config's environment all hold the boxes.
    test::StreamClient stream(port);
    ASSERT_TRUE(stream.connected());
    const auto put = test::http(port, "PUT", kObstacles, body_of(list(kShelf, kPillar)).dump());
    ASSERT_EQ(put.status, 200) << put.body;
    EXPECT_EQ(put.json(), body_of(list(kShelf, kPillar)));
    EXPECT_EQ(test::http(port, "GET", kObstacles, {}, test::kViewerToken).json(), put.json());
    EXPECT_EQ(test::http(port, "GET", "/api/v1/config").json()["environment"]["obstacles"],
              list(kShelf, kPillar));
    // The stream announces them (after the config message).
    std::optional<json> announced;
    for (int k = 0; k < 50 && !announced; ++k) {
      const auto m = stream.next(5s);
      if (!m) break;
      if ((*m)["type"] == "obstacles") announced = m;
    }
    ASSERT_TRUE(announced) << "no obstacles message on the stream";
    EXPECT_EQ((*announced)["obstacles"], list(kShelf, kPillar));
    EXPECT_EQ((*announced)["revision"], state_before["config_revision"].get<int>() + 1);
    // The loop runs on them: the state says so.
    const auto running = test::wait_for_state(
        port,
        [&](const json& s) {
          return s["obstacles"] == list(kShelf, kPillar) &&
                 s["config_revision"] == state_before["config_revision"].get<int>() + 1;
        },
        15s);
    EXPECT_TRUE(running) << daemon.process().output();
    EXPECT_NE(test::state_files(dir / "state"), files_before);
    daemon.process().signal(SIGTERM);
    EXPECT_EQ(daemon.process().wait_exit(10s), 0);
  }
  test::DaemonProcess restarted(dir, "restarted");
  ASSERT_TRUE(restarted.ready()) << restarted.process().output();
  EXPECT_EQ(test::http(restarted.port(), "GET", kObstacles).json(), body_of(list(kShelf, kPillar)));
  EXPECT_EQ(test::http(restarted.port(), "GET", "/api/v1/state").json()["obstacles"],
            list(kShelf, kPillar));
  // And [] takes them all away again.
  EXPECT_EQ(test::http(restarted.port(), "PUT", kObstacles, body_of(json::array()).dump()).json(),
            body_of(json::array()));
}

// An edit wakes a loop at rest (rest_poll_s far longer than the wait), and the coverage raster it
// publishes leaves the shelf's cells to nobody and gives no camera a cell it cannot see.
TEST(PtzcovdObstacles, AnEditWakesTheLoopAndTheRasterHonoursTheBoxes) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "obstacles-wake");
  test::write_daemon_files(sim, dir, {{"rest_poll_s", 60.0}});
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const int port = daemon.port();
  const auto at_rest = test::wait_for_state(
      port, [](const json& s) { return s["converged"] == true; }, 90s);
  ASSERT_TRUE(at_rest) << daemon.process().output();
  const int rested = (*at_rest)["iteration"].get<int>();

  // Before: cameras own some of the cells the shelf will take.
  const json before = test::http(port, "GET", "/api/v1/coverage").json();
  const auto shelf = boxes_of(list(kShelf));
  int owned_in_shelf = 0;
  for (std::size_t j = 0; j < before["owner"].size(); ++j)
    if (coverage::contains(shelf[0], centre_of(before, j)) && before["owner"][j] >= 0)
      ++owned_in_shelf;
  EXPECT_GT(owned_in_shelf, 0);

  ASSERT_EQ(test::http(port, "PUT", kObstacles, body_of(list(kShelf)).dump()).status, 200);
  const auto woken = test::wait_for_state(
      port,
      [&](const json& s) {
        return s["iteration"].get<int>() > rested && s["obstacles"] == list(kShelf);
      },
      15s);
  ASSERT_TRUE(woken) << "the loop did not iterate after the PUT (at rest since iteration " << rested
                     << ")\n"
                     << daemon.process().output();

  const json raster = test::http(port, "GET", "/api/v1/coverage").json();
  ASSERT_GE(raster["iteration"].get<int>(), (*woken)["iteration"].get<int>());
  const json state = test::http(port, "GET", "/api/v1/state").json();
  std::map<std::string, Eigen::VectorXd> position;
  for (const auto& c : state["cameras"]) position[c["id"]] = test::vec(c["position"]);
  const auto ids = raster["camera_ids"].get<std::vector<std::string>>();
  int in_shelf = 0, unowned_in_shelf = 0, owned = 0, hidden_from_some = 0;
  for (std::size_t j = 0; j < raster["owner"].size(); ++j) {
    const Eigen::VectorXd x = centre_of(raster, j);
    const int owner = raster["owner"][j].get<int>();
    if (coverage::contains(shelf[0], x)) {
      ++in_shelf;
      if (owner == -1) ++unowned_in_shelf;
      continue;
    }
    for (const auto& id : ids)
      if (!coverage::clear_line_of_sight(shelf, position[id], x)) {
        ++hidden_from_some;
        break;
      }
    if (owner < 0) continue;
    ++owned;
    const auto& id = ids.at(static_cast<std::size_t>(owner));
    EXPECT_TRUE(coverage::clear_line_of_sight(shelf, position[id], x))
        << "cell " << j << " at " << x.transpose() << " owned by " << id << " behind the shelf";
  }
  EXPECT_EQ(in_shelf, kShelfCells);
  EXPECT_EQ(unowned_in_shelf, kShelfCells);
  EXPECT_GT(owned, 0);
  EXPECT_GT(hidden_from_some, 0);  // the shelf casts shadows: the check above had cells to test
  std::cout << "at rest at iteration " << rested << ", woken to " << (*woken)["iteration"]
            << "; shelf cells " << in_shelf << ", cells owned " << owned
            << ", cells hidden from some camera " << hidden_from_some << "\n";

  // A raster sampled so coarsely that its one cell centre lies in a box is a 400 naming
  // max_cells, not a failure of the server.
  const Eigen::VectorXd lo = test::vec(raster["min"]), hi = test::vec(raster["max"]);
  const Eigen::VectorXd mid = 0.5 * (lo + hi);
  json pillar = json::array({{{"min", {mid[0] - 0.2, mid[1] - 0.2, lo[2]}},
                              {"max", {mid[0] + 0.2, mid[1] + 0.2, hi[2]}}}});
  ASSERT_EQ(test::http(port, "PUT", kObstacles, body_of(pillar).dump()).status, 200);
  ASSERT_TRUE(test::wait_for_state(
      port, [&](const json& s) { return s["obstacles"] == pillar; }, 15s));
  const auto coarse = test::http(port, "GET", "/api/v1/coverage?max_cells=1");
  EXPECT_EQ(coarse.status, 400) << coarse.body;
  EXPECT_NE(coarse.body.find("max_cells"), std::string::npos) << coarse.body;
  EXPECT_EQ(test::http(port, "GET", "/api/v1/coverage").status, 200);
}

TEST(PtzcovdObstacles, CheckConfigNamesTheObstacleField) {
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "obstacles-check");
  // The example config (its one camera, cam1, at [0.15, 1.0833, 3.85]) with obstacles added.
  std::string text = test::slurp(PTZCOV_SOURCE_DIR "/config/ptzcovd.example.json");
  const std::string env = R"("environment": {"min": [0, 0, 0], "max": [5, 6.5, 4],)";
  const auto at = text.find(env);
  ASSERT_NE(at, std::string::npos);
  const auto with = [&](const std::string& obstacles) {
    std::string t = text;
    t.insert(at + env.size(), " \"obstacles\": " + obstacles + ",");
    return t;
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"([{"min": [1, 1, 0], "max": [2, 2, 1]}, {"min": [0, 1, 3], "max": [1, 2, 4]}])",
       "cameras[0].position: inside environment.obstacles[1]"},
      // Two boxes that leave no cell centre free (the camera inside the second, too).
      {R"([{"min": [0, 0, 0], "max": [5, 3, 4]}, {"min": [0, 3, 0], "max": [5, 6.5, 4]}])",
       "environment.obstacles: cover every cell centre"},
      {R"([{"min": [1, 1, 0], "max": [2, 0.5, 1]}])",
       "environment.obstacles[0].max[1]: must be >= min[1]"},
  };
  for (const auto& [obstacles, expected] : cases) {
    std::ofstream(dir / "bad.json", std::ios::trunc) << with(obstacles);
    const auto r = test::run({PTZCOVD_BIN, "--check-config", (dir / "bad.json").string()});
    EXPECT_EQ(r.code, 2) << obstacles;
    EXPECT_NE(r.err.find(expected), std::string::npos) << expected << " not in:\n" << r.err;
  }
  std::ofstream(dir / "good.json", std::ios::trunc)
      << with(R"([{"min": [1, 1, 0], "max": [2, 2, 1]}])");
  const auto good = test::run({PTZCOVD_BIN, "--check-config", (dir / "good.json").string()});
  EXPECT_EQ(good.code, 0) << good.err;
}

}  // namespace
}  // namespace ptzcov
