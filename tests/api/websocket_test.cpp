// The stream against a running loop on camsim cameras: five clients each receive the initial
// state and then every message in order (iteration numbers consecutive, density revisions
// consecutive, all five sequences identical), while a stalled client (tiny receive buffer,
// never reads) is dropped once it falls ws_max_queue messages behind, without holding anyone up.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxQueue = 8;

struct Reader {
  std::unique_ptr<WsClient> ws;
  std::mutex mutex;
  std::vector<std::string> messages;
  std::thread thread;

  std::vector<std::string> copy() {
    std::lock_guard lock(mutex);
    return messages;
  }
};

// The greatest iteration number a reader has seen.
std::int64_t last_iteration(Reader& r) {
  std::int64_t last = -1;
  for (const auto& m : r.copy()) {
    const json j = json::parse(m);
    if (j.at("type") == "iteration") last = j.at("state").at("iteration").get<std::int64_t>();
  }
  return last;
}

double metric(const std::string& text, const std::string& name) {
  const auto at = text.find("\n" + name + " ");
  if (at == std::string::npos) return -1;
  return std::stod(text.substr(at + name.size() + 2));
}

// A density document with many Gaussians: large stream messages fill a stalled socket quickly.
json big_density(int salt) {
  json g = json::array();
  for (int i = 0; i < 100; ++i) {
    g.push_back(
        {{"mean", {0.05 * i, 0.03 * i + 0.001 * salt, 0.0}}, {"sigma", 0.8}, {"weight", 1}});
  }
  return {{"base", 1.0}, {"gaussians", g}};
}

TEST(ApiStream, EveryClientGetsEveryMessageInOrderAndAStalledOneIsDropped) {
  Harness h({.cameras = true, .paused = true, .server = [](api::ServerOptions& o) {
               o.ws_max_queue = kMaxQueue;
               o.ws_send_buffer_bytes = 16 << 10;  // a stalled socket is full after a few writes
             }});
  const std::string protocol = "bearer." + kViewer;

  WsClient stalled(h.port(), {.protocols = {protocol}, .receive_buffer_bytes = 2048});
  ASSERT_TRUE(stalled.open()) << stalled.error();

  std::atomic<bool> stop{false};
  std::vector<std::unique_ptr<Reader>> readers;
  // However the test ends, the reader threads are stopped and joined before they are destroyed.
  const auto join_readers = [&stop, &readers](void*) {
    stop = true;
    for (auto& r : readers)
      if (r->thread.joinable()) r->thread.join();
  };
  std::unique_ptr<void, decltype(join_readers)> stop_readers(&stop, join_readers);
  for (int i = 0; i < 5; ++i) {
    auto r = std::make_unique<Reader>();
    r->ws = std::make_unique<WsClient>(h.port(), WsClient::Options{.protocols = {protocol}});
    ASSERT_TRUE(r->ws->open()) << r->ws->error();
    r->thread = std::thread([&stop, rp = r.get()] {
      while (!stop) {
        if (auto m = rp->ws->read(std::chrono::milliseconds(100))) {
          std::lock_guard lock(rp->mutex);
          rp->messages.push_back(std::move(*m));
        } else if (rp->ws->ended()) {
          return;
        }
      }
    });
    readers.push_back(std::move(r));
  }
  const auto wait_all = [&](const std::function<bool(Reader&)>& ok, std::chrono::seconds limit) {
    const auto deadline = Clock::now() + limit;
    for (auto& r : readers) {
      while (!ok(*r)) {
        if (Clock::now() > deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    return true;
  };
  ASSERT_TRUE(wait_all([](Reader& r) { return !r.copy().empty(); }, std::chrono::seconds(30)));

  // Iterations one step at a time with a few density writes after each, until the stalled
  // client is gone: the first iterations reach everyone while it is still connected and its
  // socket is filling up.
  const int kSteps = 6;
  const int kWritesPerStep = 3;
  int writes = 0;
  int steps_while_stalled = 0;
  bool dropped = false;
  std::int64_t first = -1;
  for (int k = 0; k < kSteps || !dropped; ++k) {
    ASSERT_LT(k, kSteps + 60) << "the stalled client was never dropped";
    const std::int64_t before = last_iteration(*readers.front());
    h.service().step();
    ASSERT_TRUE(
        wait_all([&](Reader& r) { return last_iteration(r) > before; }, std::chrono::seconds(60)))
        << "iteration after " << before << " did not reach every client";
    if (first < 0) first = last_iteration(*readers.front());
    if (!dropped) ++steps_while_stalled;
    for (int i = 0; i < kWritesPerStep && !dropped; ++i) {
      const auto put = h.send("PUT", "/api/v1/density", big_density(writes++), kOperator);
      ASSERT_EQ(put.status, 200) << put.body;
      dropped = metric(h.get("/api/v1/metrics").body, "ptzcov_websocket_dropped_total") >= 1;
    }
  }
  EXPECT_GE(steps_while_stalled, 2);
  std::printf("stalled client dropped after %d density writes, %d iterations\n", writes,
              steps_while_stalled);
  // One more iteration marks the end: the stream is in order, so a client that has it has every
  // message published before it. (Counting messages would not do: a client that subscribed
  // earlier may hold one more message from before the others connected.)
  const std::int64_t last = last_iteration(*readers.front()) + 1;
  h.service().step();
  ASSERT_TRUE(
      wait_all([&](Reader& r) { return last_iteration(r) == last; }, std::chrono::seconds(60)))
      << "the final iteration " << last << " did not reach every client";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  stop_readers.reset();

  EXPECT_GE(last - first + 1, kSteps);
  std::vector<std::string> reference;
  for (std::size_t i = 0; i < readers.size(); ++i) {
    const auto messages = readers[i]->copy();
    ASSERT_FALSE(messages.empty());
    EXPECT_EQ(json::parse(messages.front()).at("type"), "state") << "client " << i;
    // From the first iteration on, every client has the same messages in the same order.
    std::vector<std::string> tail;
    std::int64_t iteration = -1, revision = -1;
    bool started = false;
    for (const auto& m : messages) {
      const json j = json::parse(m);
      const std::string type = j.at("type");
      if (type == "iteration") {
        const auto n = j.at("state").at("iteration").get<std::int64_t>();
        if (iteration >= 0) {
          EXPECT_EQ(n, iteration + 1) << "client " << i;
        }
        iteration = n;
        started = started || n == first;
      }
      if (type == "density") {
        const auto n = j.at("revision").get<std::int64_t>();
        if (revision >= 0) {
          EXPECT_EQ(n, revision + 1) << "client " << i;
        }
        revision = n;
      }
      if (started) tail.push_back(m);
    }
    EXPECT_EQ(iteration, last) << "client " << i;
    if (i == 0) {
      reference = tail;
      EXPECT_GE(reference.size(), static_cast<std::size_t>(kSteps + writes)) << "client 0";
    } else {
      EXPECT_EQ(tail, reference) << "client " << i << " saw a different sequence";
    }
  }

  // The stalled client finds its connection closed after what its buffers held.
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (!stalled.ended() && Clock::now() < deadline) stalled.read(std::chrono::milliseconds(200));
  EXPECT_TRUE(stalled.ended());
  const std::string metrics = h.get("/api/v1/metrics").body;
  EXPECT_GE(metric(metrics, "ptzcov_websocket_dropped_total"), 1);
  EXPECT_EQ(metric(metrics, "ptzcov_websocket_clients"), 5);
}

// With the loop running on camsim, the raster and its picture are served.
TEST(ApiStream, CoverageAfterAnIteration) {
  Harness h({.cameras = true, .paused = true});
  WsClient ws(h.port(), {.protocols = {"bearer." + kViewer}});
  ASSERT_TRUE(ws.open());
  h.service().step();
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  bool iterated = false;
  while (!iterated && Clock::now() < deadline) {
    if (auto m = ws.read(std::chrono::milliseconds(200)))
      iterated = json::parse(*m).at("type") == "iteration";
  }
  ASSERT_TRUE(iterated);
  const auto cov = h.get("/api/v1/coverage");
  ASSERT_EQ(cov.status, 200) << cov.body;
  const json c = cov.json();
  const auto& res = c.at("resolution");
  EXPECT_EQ(c.at("owner").size(), res.at(0).get<std::size_t>() * res.at(1).get<std::size_t>() *
                                      res.at(2).get<std::size_t>());
  const auto png = h.get("/api/v1/coverage?format=png&width=200");
  ASSERT_EQ(png.status, 200) << png.body;
  EXPECT_EQ(*png.header("Content-Type"), "image/png");
  EXPECT_EQ(png.body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(h.get("/api/v1/coverage?format=png&width=20").status, 400);
}

}  // namespace
}  // namespace ptzcov::api_test
