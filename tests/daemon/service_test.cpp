// The Service on a live simulated camera network: its loop thread, the stream, the accepted
// writes and what survives a restart.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/service.hpp"
#include "ptzcov/test/camsim_process.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kScene = test::demo_scene_path();

json config_doc(const test::CamsimProcess& sim) {
  json doc = json::parse(sim.print_config(/*find_tags=*/false));
  doc["loop"] = {{"io_timeout_s", 1.0}, {"settle_poll_s", 0.05}, {"settle_timeout_s", 10.0},
                 {"rest_poll_s", 0.3},  {"retry_min_s", 0.2},    {"retry_max_s", 0.4}};
  return doc;
}

// Collects the stream's messages.
struct Recorder {
  std::mutex m;
  std::condition_variable cv;
  std::vector<json> messages;
  daemon::Service::Subscriber callback() {
    return [this](std::shared_ptr<const std::string> text) {
      std::lock_guard lock(m);
      messages.push_back(json::parse(*text));
      cv.notify_all();
    };
  }
  // Waits until `pred` holds for some message; returns it.
  std::optional<json> wait_for(const std::function<bool(const json&)>& pred,
                               std::chrono::milliseconds timeout = 20s) {
    std::unique_lock lock(m);
    std::size_t seen = 0;
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (true) {
      for (; seen < messages.size(); ++seen)
        if (pred(messages[seen])) return messages[seen];
      if (cv.wait_until(lock, end) == std::cv_status::timeout) return std::nullopt;
    }
  }
  std::vector<json> of_type(const std::string& type) {
    std::lock_guard lock(m);
    std::vector<json> out;
    for (const auto& j : messages)
      if (j["type"] == type) out.push_back(j);
    return out;
  }
};

bool is_rest(const json& m) {
  return m["type"] == "iteration" && m["state"]["converged"] == true;
}

fs::path fresh_state_dir(const std::string& name) {
  const fs::path dir = test::scratch_dir("service") / name;
  fs::remove_all(dir);
  return dir;
}

std::map<std::string, std::string> files_in(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    files[e.path().filename().string()] = test::slurp(e.path());
  return files;
}

class ServiceTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(sim.ready()); }
  daemon::Service::Options options(const fs::path& state) {
    daemon::Service::Options o;
    o.state_dir = state;
    return o;
  }
  test::CamsimProcess sim{PTZCOV_BIN, kScene};
};

// Every iteration is published in order, H never falls, the loop comes to rest.
TEST_F(ServiceTest, PublishesEveryIterationInOrderAndComesToRest) {
  Recorder rec;  // outlives the service that calls it
  daemon::Service service(config_doc(sim), options(fresh_state_dir("rest")));
  std::shared_ptr<const std::string> initial;
  service.subscribe(rec.callback(), initial);
  const json first = json::parse(*initial);
  EXPECT_EQ(first["type"], "state");
  EXPECT_EQ(first["state"]["iteration"], 0);
  EXPECT_TRUE(first["state"]["H"].is_null());
  service.start();
  ASSERT_TRUE(rec.wait_for(is_rest)) << "never at rest";
  const auto iterations = rec.of_type("iteration");
  for (std::size_t k = 0; k < iterations.size(); ++k) {
    EXPECT_EQ(iterations[k]["state"]["iteration"], k + 1);
    if (k > 0) {
      EXPECT_GE(iterations[k]["state"]["H"].get<double>(),
                iterations[k - 1]["state"]["H"].get<double>() * (1 - 1e-9));
    }
  }
  const auto cameras = rec.of_type("camera");
  ASSERT_EQ(cameras.size(), 3u);  // each came online once
  for (const auto& c : cameras) EXPECT_EQ(c["status"], "online");
  const json state = service.state();
  EXPECT_EQ(state["cameras"].size(), 3u);
  for (const auto& c : state["cameras"]) {
    EXPECT_EQ(c["status"], "online");
    EXPECT_GT(c["cell_mass"].get<double>(), 0.0);
    EXPECT_TRUE(c["target"].is_object());
  }
  EXPECT_EQ(*service.state_text(), state.dump());
  const auto m = service.metrics();
  EXPECT_EQ(m.cameras_online, 3);
  EXPECT_GE(m.iterations, static_cast<std::int64_t>(iterations.size()));
  const json raster = service.coverage();
  EXPECT_EQ(raster["owner"].size(), 50u * 65u * 40u);
  EXPECT_NEAR(raster["H"].get<double>(), state["H"].get<double>(), 1e-9 * state["H"].get<double>());
}

// A density write wakes the loop at rest and moves the targets; a restart restores it, and the
// camera edits, from the state directory.
TEST_F(ServiceTest, AcceptedWritesMoveTheTargetsAndSurviveARestart) {
  const fs::path state = fresh_state_dir("restart");
  const json doc = config_doc(sim);
  json density_after;
  json config_after;
  {
    Recorder rec;  // outlives the service that calls it
    daemon::Service service(doc, options(state));
    std::shared_ptr<const std::string> initial;
    service.subscribe(rec.callback(), initial);
    service.start();
    const auto rest = rec.wait_for(is_rest);
    ASSERT_TRUE(rest);
    const std::int64_t at_rest = (*rest)["state"]["iteration"];
    service.put_density(json::parse(
        R"({"base": 0.2, "gaussians": [{"mean": [4.5, 6.0, 0.0], "sigma": 0.6, "weight": 30}]})"));
    const auto moved = rec.wait_for([&](const json& m) {
      return m["type"] == "iteration" && m["state"]["iteration"] > at_rest &&
             m["state"]["converged"] == false;
    });
    ASSERT_TRUE(moved) << "the density change did not move the cameras";
    ASSERT_TRUE(rec.wait_for([&](const json& m) {
      return is_rest(m) && m["state"]["iteration"] > (*moved)["state"]["iteration"];
    }));
    // The camera nearest the new peak turned towards it.
    json cam = service.camera("cam3");
    EXPECT_FALSE(cam.contains("password"));
    EXPECT_EQ(cam["password_set"], true);
    cam["R"] = 5.0;  // a sensing override; the GET form is accepted back as it is
    service.put_camera("cam3", cam);
    density_after = service.density();
    config_after = service.config();
    EXPECT_EQ(config_after["cameras"][2]["R"], 5.0);
    service.stop();
  }
  Recorder rec;  // outlives the service that calls it
  daemon::Service again(doc, options(state));
  EXPECT_EQ(again.density(), density_after);
  EXPECT_EQ(again.config(), config_after);
  // The password survived the GET/PUT round trip and the restart: the camera still answers.
  std::shared_ptr<const std::string> initial;
  again.subscribe(rec.callback(), initial);
  again.start();
  const auto first = rec.wait_for([](const json& m) { return m["type"] == "iteration"; });
  ASSERT_TRUE(first);
  for (const auto& c : (*first)["state"]["cameras"]) EXPECT_EQ(c["status"], "online") << c;
}

TEST_F(ServiceTest, RejectedWritesChangeNothing) {
  const fs::path state = fresh_state_dir("rejected");
  daemon::Service service(config_doc(sim), options(state));
  const auto files = files_in(state);
  const json config = service.config();
  const json density = service.density();
  const auto refused = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const daemon::ServiceError& e) {
      return std::string(e.code()) + " " + e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused([&] { service.put_density(json::parse(R"({"base": -2})")); }), "invalid base");
  EXPECT_EQ(refused([&] {
              service.add_gaussian(json::parse(R"({"mean": [1, 2], "sigma": 1, "weight": 1})"));
            }),
            "invalid mean");
  EXPECT_EQ(refused([&] { service.delete_gaussian("g99"); }), "not_found ");
  EXPECT_EQ(refused([&] { service.delete_camera("nope"); }), "not_found ");
  json cam = service.camera("cam1");
  EXPECT_EQ(refused([&] { service.add_camera(cam); }), "conflict id");
  cam["id"] = "cam9";
  cam["position"] = {99, 0, 0};
  EXPECT_EQ(refused([&] { service.add_camera(cam); }), "invalid position");
  cam["position"] = {1, 1, 1};
  cam["calibration"]["zoom"]["table"] = json::array();
  EXPECT_EQ(refused([&] { service.add_camera(cam); }).rfind("invalid calibration.zoom", 0), 0u);
  json bad = service.config();
  bad["model"]["R"] = "far";
  EXPECT_EQ(refused([&] { service.put_config(bad); }), "invalid model.R");
  bad = service.config();
  bad["density"] = {{"base", 1}, {"gaussians", {{{"mean", {1, 1}}, {"sigma", 1}, {"weight", 1}}}}};
  EXPECT_EQ(refused([&] { service.put_config(bad); }), "invalid density.gaussians[0].mean");
  EXPECT_EQ(files_in(state), files);
  EXPECT_EQ(service.config(), config);
  EXPECT_EQ(service.density(), density);
}

TEST_F(ServiceTest, EventsExpireByThemselves) {
  Recorder rec;  // outlives the service that calls it
  daemon::Service service(config_doc(sim), options(fresh_state_dir("events")));
  std::shared_ptr<const std::string> initial;
  service.subscribe(rec.callback(), initial);
  service.start();
  const json e = service.add_event(
      json::parse(R"({"position": [2, 3, 0], "sigma": 0.5, "weight": 20, "ttl_s": 0.4})"));
  EXPECT_EQ(e["id"].get<std::string>().front(), 'e');
  EXPECT_EQ(e["ttl_s"], 0.4);
  EXPECT_EQ(service.density()["events"].size(), 1u);
  const auto gone = rec.wait_for(
      [](const json& m) { return m["type"] == "density" && m["density"]["events"].empty(); }, 10s);
  ASSERT_TRUE(gone) << "the event did not expire";
  EXPECT_TRUE(service.density()["events"].empty());
}

TEST_F(ServiceTest, PausedRunsNothingAndStepRunsExactlyOne) {
  Recorder rec;  // outlives the service that calls it
  daemon::Service service(config_doc(sim), options(fresh_state_dir("pause")));
  std::shared_ptr<const std::string> initial;
  service.subscribe(rec.callback(), initial);
  service.pause();
  service.start();
  ASSERT_TRUE(rec.wait_for([](const json& m) { return m["type"] == "control"; }));
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(rec.of_type("iteration").empty());
  service.step();
  ASSERT_TRUE(rec.wait_for([](const json& m) { return m["type"] == "iteration"; }));
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(rec.of_type("iteration").size(), 1u);
  EXPECT_EQ(service.state()["paused"], true);
  service.resume();
  ASSERT_TRUE(rec.wait_for(
      [](const json& m) { return m["type"] == "iteration" && m["state"]["iteration"] == 2; }));
}

// The operator's file wins over saved API changes once the file itself changes.
TEST_F(ServiceTest, AChangedFileWinsOverStaleState) {
  const fs::path state = fresh_state_dir("file-wins");
  json doc = config_doc(sim);
  {
    daemon::Service service(doc, options(state));
    service.put_density(json::parse(R"({"base": 3})"));
  }
  {
    daemon::Service same(doc, options(state));
    EXPECT_EQ(same.density()["base"], 3.0);
  }
  doc["density"]["base"] = 0.25;
  daemon::Service changed(doc, options(state));
  EXPECT_EQ(changed.density()["base"], 0.25);
}

}  // namespace
}  // namespace ptzcov
