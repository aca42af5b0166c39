// The Service's threading contracts, in process: unsubscribe() waits for a delivery in flight,
// and loop_responsive() tells a loop that turns from one stuck in a driver call.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "ptzcov/daemon/service.hpp"

namespace ptzcov {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

// A one-shot gate that threads wait on until the test opens it.
class Gate {
 public:
  void open() {
    std::lock_guard lock(m_);
    open_ = true;
    cv_.notify_all();
  }
  void wait() {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return open_; });
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = false;
};

// A driver that hangs in connect() until released: a call that ignores its deadline, the one
// thing the loop's own deadlines cannot bound.
class HangingCamera final : public drivers::PtzCamera {
 public:
  HangingCamera(Gate& release, std::atomic<int>& entered) : release_(release), entered_(entered) {}
  drivers::Status connect(drivers::Deadline) override {
    ++entered_;
    release_.wait();
    return {drivers::StatusCode::kUnreachable, "released"};
  }
  drivers::Status read(drivers::PtzReading&, drivers::Deadline) override { return unreachable(); }
  drivers::Status absolute_move(const drivers::MoveRequest&, drivers::Deadline) override {
    return unreachable();
  }
  drivers::Status stop(drivers::Deadline) override { return unreachable(); }
  drivers::Status snapshot(std::vector<std::uint8_t>&, drivers::Deadline) override {
    return unreachable();
  }
  const drivers::DeviceInfo& device_info() const override { return info_; }
  const drivers::PtzRanges& ranges() const override { return ranges_; }

 private:
  static drivers::Status unreachable() { return {drivers::StatusCode::kUnreachable, "down"}; }
  Gate& release_;
  std::atomic<int>& entered_;
  drivers::DeviceInfo info_;
  drivers::PtzRanges ranges_;
};

json site(bool with_camera) {
  json doc = json::parse(R"({
    "environment": {"min": [0, 0, 0], "max": [5, 6, 4], "resolution": [10, 12, 8]},
    "model": {"sensing": "unlimited", "R": 4, "kappa": 3, "sigma": 1, "lambda": 2, "epsilon": 0.01},
    "density": {"base": 1, "gaussians": []},
    "cameras": [],
    "loop": {"io_timeout_s": 0.2, "settle_timeout_s": 0.2, "retry_min_s": 0.05,
             "retry_max_s": 0.1, "stall_timeout_s": 1.0}
  })");
  if (with_camera) {
    doc["cameras"].push_back(json::parse(R"({
      "id": "a", "position": [0.2, 1, 3.8], "url": "http://127.0.0.1:9/onvif/device_service",
      "calibration": {"mount": {"yaw_deg": 0},
                      "pan": {"native": [-1, 1], "angle_deg": [-170, 170]},
                      "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
                      "zoom": {"table": [[0, 30], [1, 3]]}}})"));
  }
  return doc;
}

json fake_camera(const std::string& id, double x) {
  json cam = site(true)["cameras"][0];
  cam["id"] = id;
  cam["driver"] = "fake";
  cam["position"][0] = x;
  cam.erase("url");
  return cam;
}

std::size_t count_of_type(const std::vector<json>& all, const std::string& type) {
  return static_cast<std::size_t>(
      std::count_if(all.begin(), all.end(), [&](const json& j) { return j["type"] == type; }));
}

// What a subscriber received, by type, for the test thread to wait on.
class Messages {
 public:
  daemon::Service::Subscriber callback() {
    return [this](std::shared_ptr<const std::string> text) {
      std::lock_guard lock(m_);
      all_.push_back(json::parse(*text));
      cv_.notify_all();
    };
  }
  std::vector<json> of_type(const std::string& type) {
    std::lock_guard lock(m_);
    std::vector<json> out;
    for (const auto& j : all_)
      if (j["type"] == type) out.push_back(j);
    return out;
  }
  // Until `done` holds for the messages so far (false after 20 s); `done` runs under the lock,
  // so it looks at its argument, never at of_type().
  bool wait(const std::function<bool(const std::vector<json>&)>& done) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, 20s, [&] { return done(all_); });
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<json> all_;
};

const json kGaussian = {{"mean", {1.0, 1.0, 0.0}}, {"sigma", 0.5}, {"weight", 2.0}};

// A callback in flight when unsubscribe() is called finishes before unsubscribe() returns, and
// none comes after: what the subscriber's owner needs to free what the callback touches.
TEST(ServiceContract, UnsubscribeWaitsForTheDeliveryInFlight) {
  daemon::Service service(site(false), {});
  Gate release;
  std::promise<void> entered;
  std::atomic<bool> in_callback{false};
  std::atomic<int> calls{0};
  std::shared_ptr<const std::string> initial;
  const auto id = service.subscribe(
      [&](std::shared_ptr<const std::string>) {
        if (calls++ == 0) {
          in_callback = true;
          entered.set_value();
          release.wait();
          in_callback = false;
        }
      },
      initial);
  // A density write broadcasts on the writer's thread; the callback blocks in it.
  auto writer = std::async(std::launch::async, [&] { service.add_gaussian(kGaussian); });
  entered.get_future().wait();
  std::atomic<bool> returned{false};
  bool callback_running_at_return = true;
  std::thread unsubscriber([&] {
    service.unsubscribe(id);
    callback_running_at_return = in_callback.load();
    returned = true;
  });
  // One poll's grace for a wrong unsubscribe() to return early; a right one cannot.
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(returned.load()) << "unsubscribe() returned while its callback was running";
  release.open();
  unsubscriber.join();
  writer.get();
  EXPECT_FALSE(callback_running_at_return);
  const int calls_at_unsubscribe = calls.load();
  service.add_gaussian(kGaussian);  // published after the unsubscription: not delivered
  EXPECT_EQ(calls.load(), calls_at_unsubscribe);
}

// A callback may unsubscribe itself without deadlocking on its own delivery.
TEST(ServiceContract, ACallbackMayUnsubscribeItself) {
  daemon::Service service(site(false), {});
  std::uint64_t id = 0;
  std::atomic<int> calls{0};
  std::shared_ptr<const std::string> initial;
  id = service.subscribe(
      [&](std::shared_ptr<const std::string>) {
        ++calls;
        service.unsubscribe(id);
      },
      initial);
  service.add_gaussian(kGaussian);
  service.add_gaussian(kGaussian);
  EXPECT_EQ(calls.load(), 1);
}

// A "camera" message tells a transition: each camera is announced online once, and a new
// configuration that keeps its connection (here a new loop tolerance) does not announce it again.
TEST(ServiceContract, CameraMessagesTellTransitionsNotReconfigurations) {
  json doc = site(false);
  doc["loop"]["rest_poll_s"] = 0.05;
  doc["cameras"] = {fake_camera("a", 0.2), fake_camera("b", 4.8)};
  daemon::Service service(doc, {});
  Messages rec;
  std::shared_ptr<const std::string> initial;
  service.subscribe(rec.callback(), initial);
  service.start();
  const auto iterations_of_revision = [](const std::vector<json>& all, std::int64_t revision) {
    int n = 0;
    for (const auto& j : all)
      n += j["type"] == "iteration" && j["state"]["config_revision"] == revision;
    return n;
  };
  const std::int64_t revision = json::parse(*initial)["state"]["config_revision"];
  ASSERT_TRUE(
      rec.wait([&](const auto& all) { return iterations_of_revision(all, revision) >= 3; }));
  const auto before = rec.of_type("camera");
  ASSERT_EQ(before.size(), 2u);
  for (const auto& c : before) EXPECT_EQ(c["status"], "online") << c;
  doc["loop"]["tolerance_deg"] = 0.5;
  service.put_config(doc);
  ASSERT_TRUE(
      rec.wait([&](const auto& all) { return iterations_of_revision(all, revision + 1) >= 3; }));
  EXPECT_EQ(rec.of_type("camera").size(), 2u) << "cameras re-announced by a reconfiguration";
  service.stop();
}

// The state document says why an online camera has a last_error: here a calibration that asks
// for zoom the camera does not advertise (the settle rule's state is there too).
TEST(ServiceContract, StateTellsAnOnlineCamerasStandingProblem) {
  json doc = site(false);
  doc["cameras"] = {fake_camera("a", 0.2), fake_camera("b", 4.8)};
  doc["cameras"][0]["fake"] = {{"ranges", {{"zoom", {0.2, 1.0}}}}, {"initial", {{"zoom", 0.3}}}};
  doc["loop"]["settle_timeout_s"] = 10.0;  // real time: the fakes take a moment to get there
  doc["loop"]["stall_timeout_s"] = 30.0;
  daemon::Service service(doc, {});
  Messages rec;
  std::shared_ptr<const std::string> initial;
  service.subscribe(rec.callback(), initial);
  service.start();
  ASSERT_TRUE(rec.wait([&](const auto& all) { return count_of_type(all, "iteration") >= 2; }));
  service.stop();
  const json state = service.state();
  const json& a = state["cameras"][0];
  const json& b = state["cameras"][1];
  EXPECT_EQ(a["status"], "online");
  EXPECT_EQ(a["settle"], "normal");
  ASSERT_EQ(a["range_mismatches"].size(), 1u) << a;
  EXPECT_NE(a["range_mismatches"][0].get<std::string>().find("zoom"), std::string::npos) << a;
  EXPECT_EQ(a["last_error"], a["range_mismatches"][0]) << a;
  EXPECT_EQ(b["status"], "online");
  EXPECT_TRUE(b["range_mismatches"].empty()) << b;
  EXPECT_EQ(b["last_error"], "") << b;
}

// A driver that throws from read() (a bug; drivers report a Status): the iteration fails.
class ThrowingCamera final : public drivers::PtzCamera {
 public:
  drivers::Status connect(drivers::Deadline) override { return drivers::Status::Ok(); }
  drivers::Status read(drivers::PtzReading&, drivers::Deadline) override {
    throw std::runtime_error("driver bug\n<0>forged line");
  }
  drivers::Status absolute_move(const drivers::MoveRequest&, drivers::Deadline) override {
    return drivers::Status::Ok();
  }
  drivers::Status stop(drivers::Deadline) override { return drivers::Status::Ok(); }
  drivers::Status snapshot(std::vector<std::uint8_t>&, drivers::Deadline) override {
    return drivers::Status::Ok();
  }
  const drivers::DeviceInfo& device_info() const override { return info_; }
  const drivers::PtzRanges& ranges() const override { return ranges_; }

 private:
  drivers::DeviceInfo info_;
  drivers::PtzRanges ranges_;
};

// Whatever makes an iteration fail is visible where users look: the state's loop_error (with
// how many failed in a row), a "loop_error" stream message, the metrics; not only the log.
TEST(ServiceContract, AFailingIterationIsVisibleInTheStateTheStreamAndTheMetrics) {
  daemon::Service::Options options;
  options.factory = [](const daemon::CameraConfig&) { return std::make_unique<ThrowingCamera>(); };
  json doc = site(true);
  doc["loop"]["rest_poll_s"] = 0.05;
  daemon::Service service(doc, std::move(options));
  Messages rec;
  std::shared_ptr<const std::string> initial;
  service.subscribe(rec.callback(), initial);
  EXPECT_TRUE(json::parse(*initial)["state"]["loop_error"].is_null());
  service.start();
  ASSERT_TRUE(rec.wait([&](const auto& all) { return count_of_type(all, "loop_error") >= 2; }));
  service.stop();
  const auto errors = rec.of_type("loop_error");
  EXPECT_EQ(errors[0]["error"]["failures"], 1);
  EXPECT_EQ(errors[1]["error"]["failures"], 2);
  EXPECT_EQ(errors[1]["error"]["since"], errors[0]["error"]["since"]);
  const std::string message = errors[0]["error"]["message"];
  EXPECT_EQ(message, "driver bug\\n<0>forged line");  // one line, escaped
  EXPECT_EQ(errors[1]["state"]["loop_error"], errors[1]["error"]);
  const json state = service.state();
  EXPECT_EQ(state["loop_error"]["message"], message);
  EXPECT_GE(service.metrics().iteration_failures, 2);
}

// The loop's heartbeat: responsive while it turns (idle, with no camera), not while a driver call
// hangs past every deadline, and responsive again once the call returns.
TEST(ServiceContract, LoopResponsiveOnlyWhileTheLoopTurns) {
  {
    daemon::Service idle(site(false), {});
    EXPECT_FALSE(idle.loop_responsive()) << "no loop thread yet";
    idle.start();
    // At rest the loop waits between turns; each wait is bounded well inside the 1 s limit, so
    // the heartbeat holds across many waits.
    for (int k = 0; k < 15; ++k) {
      EXPECT_TRUE(idle.loop_responsive()) << "poll " << k;
      std::this_thread::sleep_for(100ms);
    }
    idle.stop();
    EXPECT_FALSE(idle.loop_responsive()) << "stopped";
  }
  Gate release;
  std::atomic<int> entered{0};
  daemon::Service::Options options;
  options.factory = [&](const daemon::CameraConfig&) {
    return std::make_unique<HangingCamera>(release, entered);
  };
  daemon::Service hung(site(true), std::move(options));
  hung.start();
  while (entered.load() == 0) std::this_thread::sleep_for(10ms);
  bool went_silent = false;
  for (int k = 0; k < 500 && !went_silent; ++k) {
    went_silent = !hung.loop_responsive();
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(went_silent) << "still responsive while stuck in a driver call";
  release.open();
  bool back = false;
  for (int k = 0; k < 500 && !back; ++k) {
    back = hung.loop_responsive();
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(back) << "not responsive again after the call returned";
  hung.stop();
}

}  // namespace
}  // namespace ptzcov
