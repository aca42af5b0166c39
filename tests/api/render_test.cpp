// /coverage's heavy work against a real loop on camsim: PNG renders run on their own bounded
// queue, so /health, /state and writes are answered while renders are still pending; a full
// queue answers 503 with Retry-After; identical requests for one publication are rendered once;
// and the JSON raster is sampled down to a bounded number of cells.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The value of an unlabelled (or fully labelled) sample, or -1 when absent.
double metric(const std::string& text, const std::string& name) {
  const auto at = text.find("\n" + name + " ");
  if (at == std::string::npos) return -1;
  return std::stod(text.substr(at + name.size() + 2));
}

double metric(Harness& h, const std::string& name) {
  return metric(h.get("/api/v1/metrics").body, name);
}

// One iteration with every camera online, so that /coverage has something to show.
void iterate_once(Harness& h) {
  const auto before = h.service().metrics().iterations;
  h.service().step();
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < deadline) {
    const auto m = h.service().metrics();
    if (m.iterations > before && m.cameras_online == m.cameras_total) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  FAIL() << "no iteration with every camera online within 60 s";
}

std::string png_target(int width) {
  return "/api/v1/coverage?format=png&width=" + std::to_string(width);
}

// `n` GET requests in flight at once, one connection and thread each.
class Flood {
 public:
  Flood(unsigned short port, const std::vector<std::string>& targets) {
    replies_.resize(targets.size());
    for (std::size_t i = 0; i < targets.size(); ++i) {
      threads_.emplace_back([this, port, i, target = targets[i]] {
        try {
          replies_[i] =
              request(port, "GET", target, {}, bearer(kViewer), std::chrono::seconds(120));
        } catch (const std::exception& e) {
          replies_[i].body = e.what();
        }
        ++answered_;
      });
    }
  }
  ~Flood() { join(); }
  int answered() const { return answered_.load(); }
  const std::vector<HttpReply>& join() {
    for (auto& t : threads_) {
      if (t.joinable()) t.join();
    }
    return replies_;
  }

 private:
  std::vector<HttpReply> replies_;
  std::vector<std::thread> threads_;
  std::atomic<int> answered_{0};
};

// Polls until `n` render requests are waiting or running (all of a flood have arrived).
void await_pending(Harness& h, double n) {
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < deadline && metric(h, "ptzcov_render_requests_pending") < n) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(metric(h, "ptzcov_render_requests_pending"), n);
}

TEST(ApiRender, HealthStateAndWritesAreAnsweredWhileRendersArePending) {
  Harness h({.cameras = true, .paused = true, .server = [](api::ServerOptions& o) {
               o.render_queue = 32;
             }});
  iterate_once(h);
  constexpr int kRenders = 20;
  std::vector<std::string> targets;
  for (int i = 0; i < kRenders; ++i) targets.push_back(png_target(1024 - 8 * i));  // no cache
  Flood flood(h.port(), targets);
  await_pending(h, kRenders);

  EXPECT_EQ(h.get("/api/v1/health", "").status, 200);
  EXPECT_EQ(h.get("/api/v1/state").status, 200);
  EXPECT_EQ(h.send("POST", "/api/v1/control/pause", nullptr, kOperator).status, 200);
  const int answered = flood.answered();
  // Read after those three were answered: renders were still pending when they were.
  const double pending = metric(h, "ptzcov_render_requests_pending");
  EXPECT_GE(pending, 1) << "every render was done before the cheap requests were answered";
  EXPECT_LT(answered, kRenders / 2);

  for (const auto& r : flood.join()) {
    EXPECT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }
  EXPECT_EQ(metric(h, "ptzcov_render_requests_pending"), 0);
  EXPECT_EQ(metric(h, "ptzcov_renders_total{format=\"png\"}"), kRenders);
}

TEST(ApiRender, AFullRenderQueueAnswers503WithRetryAfter) {
  Harness h({.cameras = true, .paused = true, .server = [](api::ServerOptions& o) {
               o.render_threads = 1;
               o.render_queue = 2;
             }});
  iterate_once(h);
  constexpr int kRequests = 8;
  std::vector<std::string> targets;
  for (int i = 0; i < kRequests; ++i) targets.push_back(png_target(1024 - 8 * i));
  Flood flood(h.port(), targets);
  int ok = 0, busy = 0;
  for (const auto& r : flood.join()) {
    if (r.status == 200) {
      ++ok;
      EXPECT_EQ(r.body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
      continue;
    }
    ASSERT_EQ(r.status, 503) << r.body;
    ++busy;
    const auto error = r.json().at("error");
    EXPECT_EQ(error.at("code"), "busy");
    EXPECT_EQ(error.at("field"), "");
    EXPECT_NE(error.at("message").get<std::string>().find("render_queue 2"), std::string::npos)
        << error;
    ASSERT_NE(r.header("Retry-After"), nullptr);
    const int retry = std::stoi(*r.header("Retry-After"));
    EXPECT_GE(retry, 1);
    EXPECT_LE(retry, 60);
  }
  // Two waiting at least (three when the first had started before the third arrived); every
  // request answered one way or the other.
  EXPECT_GE(ok, 2);
  EXPECT_GE(busy, 1);
  EXPECT_EQ(ok + busy, kRequests);
  EXPECT_EQ(metric(h, "ptzcov_renders_refused_total"), busy);
  EXPECT_EQ(metric(h, "ptzcov_renders_total{format=\"png\"}"), ok);
  // Once the queue has drained, a refused width is served.
  EXPECT_EQ(h.get(png_target(1024 - 8 * (kRequests - 1))).status, 200);
}

TEST(ApiRender, IdenticalRequestsForOnePublicationAreRenderedOnce) {
  Harness h({.cameras = true, .paused = true});
  iterate_once(h);
  constexpr int kRequests = 10;
  Flood flood(h.port(), std::vector<std::string>(kRequests, png_target(2048)));
  const auto& replies = flood.join();
  for (const auto& r : replies) {
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.body, replies.front().body);
  }
  const auto again = h.get(png_target(2048));
  ASSERT_EQ(again.status, 200);
  EXPECT_EQ(again.body, replies.front().body);
  const std::string m = h.get("/api/v1/metrics").body;
  EXPECT_EQ(metric(m, "ptzcov_renders_total{format=\"png\"}"), 1) << m;
  EXPECT_GE(metric(m, "ptzcov_render_cache_hits_total"), 1) << m;

  // Another width is another render; a new publication renders the first width again.
  ASSERT_EQ(h.get(png_target(1024)).status, 200);
  EXPECT_EQ(metric(h, "ptzcov_renders_total{format=\"png\"}"), 2);
  iterate_once(h);
  ASSERT_EQ(h.get(png_target(2048)).status, 200);
  EXPECT_EQ(metric(h, "ptzcov_renders_total{format=\"png\"}"), 3);
}

TEST(ApiRender, TheJsonRasterIsSampledDownToTheCellLimit) {
  Harness h({.cameras = true, .paused = true, .server = [](api::ServerOptions& o) {
               o.max_raster_cells = 1000;
             }});
  iterate_once(h);
  const auto cells = [](const json& c) {
    std::size_t n = 1;
    for (const auto& k : c.at("resolution")) n *= k.get<std::size_t>();
    return n;
  };
  // The harness's site has 25 x 32 x 20 = 16000 cells.
  const auto full = h.get("/api/v1/coverage");
  ASSERT_EQ(full.status, 200) << full.body;
  const json c = full.json();
  EXPECT_EQ(c.at("site_resolution"), json({25, 32, 20}));
  EXPECT_LE(cells(c), 1000u);
  EXPECT_GE(cells(c), 1000u / 8);  // coarsened by the smallest integer factor that fits
  EXPECT_EQ(c.at("owner").size(), cells(c));
  EXPECT_EQ(c.at("quality").size(), cells(c));
  EXPECT_EQ(c.at("min"), json({0.0, 0.0, 0.0})) << "the sampled box is the site's";

  const auto small = h.get("/api/v1/coverage?max_cells=100");
  ASSERT_EQ(small.status, 200) << small.body;
  EXPECT_LE(cells(small.json()), 100u);
  EXPECT_EQ(small.json().at("owner").size(), cells(small.json()));

  const auto one = h.get("/api/v1/coverage?max_cells=1");
  ASSERT_EQ(one.status, 200) << one.body;
  EXPECT_EQ(one.json().at("resolution"), json({1, 1, 1}));

  for (const std::string bad : {"1001", "0", "-5", "many"}) {
    const auto r = h.get("/api/v1/coverage?max_cells=" + bad);
    ASSERT_EQ(r.status, 400) << bad << ": " << r.body;
    EXPECT_EQ(r.json().at("error").at("field"), "max_cells");
    if (bad == "1001") {
      EXPECT_NE(r.json().at("error").at("message").get<std::string>().find("1000"),
                std::string::npos)
          << r.body;
    }
  }
}

}  // namespace
}  // namespace ptzcov::api_test
