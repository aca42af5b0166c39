// Connection limits: idle and slowloris connections are closed after idle_timeout_s, and
// connections beyond max_connections are refused at once while the others go on.
#include <gtest/gtest.h>

#include <thread>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

Harness::Options quick_idle() {
  return {.server = [](api::ServerOptions& o) { o.idle_timeout_s = 0.5; }};
}

TEST(ApiLimits, AnIdleConnectionIsClosed) {
  Harness h(quick_idle());
  Connection silent(h.port());
  EXPECT_TRUE(silent.closed_within(std::chrono::seconds(20)));
  // Idle after a response too.
  Connection used(h.port());
  EXPECT_EQ(used.request("GET", "/api/v1/health").status, 200);
  EXPECT_TRUE(used.closed_within(std::chrono::seconds(20)));
}

TEST(ApiLimits, ATricklingRequestIsClosed) {
  Harness h(quick_idle());
  Connection c(h.port());
  c.send_raw("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n");
  // One header line every 100 ms: each read makes progress, but the request never completes.
  bool closed = false;
  std::string received;
  for (int i = 0; i < 200 && !closed; ++i) {
    try {
      c.send_raw("X-Slow-" + std::to_string(i) + ": 1\r\n");
    } catch (const std::runtime_error&) {
      closed = true;
      break;
    }
    closed = c.closed_within(std::chrono::milliseconds(100), &received);
  }
  EXPECT_TRUE(closed) << "still open after 20 s of trickling";
  EXPECT_EQ(received, "") << "a trickled request must not be answered";
}

TEST(ApiLimits, ConnectionsBeyondTheCapAreRefused) {
  Harness h({.server = [](api::ServerOptions& o) { o.max_connections = 3; }});
  std::vector<std::unique_ptr<Connection>> held;
  for (int i = 0; i < 3; ++i) {
    held.push_back(std::make_unique<Connection>(h.port()));
    ASSERT_EQ(held.back()->request("GET", "/api/v1/health").status, 200);  // accepted, counted
  }
  const std::string refused =
      raw_exchange(h.port(), "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  if (!refused.empty()) {
    const auto reply = parse_reply(refused);
    ASSERT_TRUE(reply) << refused;
    EXPECT_EQ(reply->status, 503);
    EXPECT_EQ(reply->json().at("error").at("code"), "too_many_connections");
  }
  // The held connections still work, and the refusal is counted.
  const auto metrics = held[0]->request("GET", "/api/v1/metrics", {}, bearer(kViewer));
  EXPECT_NE(metrics.body.find("\nptzcov_http_connections_refused_total 1\n"), std::string::npos)
      << metrics.body;
  EXPECT_NE(metrics.body.find("\nptzcov_http_connections 3\n"), std::string::npos);

  // A freed slot is usable again.
  held.pop_back();
  bool served = false;
  for (int attempt = 0; attempt < 100 && !served; ++attempt) {
    const auto answer = raw_exchange(
        h.port(), "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    const auto reply = parse_reply(answer);
    served = reply && reply->status == 200;
    if (!served) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(served);
}

}  // namespace
}  // namespace ptzcov::api_test
