// ptzcovd against connection exhaustion, over loopback with the real process: one peer's
// half-sent request heads must not lock other peers out, a head must arrive within the head
// deadline, and a body the head's token may not send is refused without being read.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "daemon_client.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kScene = test::demo_scene_path();

// Sets members of the config's "api" section (the daemon's defaults otherwise).
void set_api(const fs::path& config, const json& api) {
  json doc = json::parse(std::ifstream(config));
  for (const auto& [k, v] : api.items()) doc["api"][k] = v;
  std::ofstream(config) << doc.dump(2);
}

// GET `target` from `source` on a fresh connection: the status (0: no answer in 10 s).
int get_from(int port, const std::string& source, const std::string& target,
             std::string* received = nullptr, const std::string& token = "") {
  test::RawConnection c(port, source);
  const std::string auth = token.empty() ? "" : "Authorization: Bearer " + token + "\r\n";
  if (!c.connected() ||
      !c.send("GET " + target + " HTTP/1.1\r\nHost: x\r\n" + auth + "Connection: close\r\n\r\n"))
    return 0;
  std::string got;
  const int status = c.response_within(10s, &got);
  if (received != nullptr) *received = got;
  return status;
}

int health_from(int port, const std::string& source, std::string* received = nullptr) {
  return get_from(port, source, "/api/v1/health", received);
}

// The issue's attack: as many half-sent heads as max_connections (256), all from 127.0.0.1.
// They used to take every slot for idle_timeout_s (30 s), so every other client got 503. Now
// one peer holds at most max_connections_per_peer (32) and 127.0.0.2 is served.
TEST(PtzcovdConnections, OnePeersHalfSentHeadsDoNotLockOtherPeersOut) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "half-sent-heads");
  test::write_daemon_files(sim, dir);  // the api section's defaults
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  ASSERT_EQ(health_from(daemon.port(), "127.0.0.2"), 200) << "127.0.0.2 is not reachable";

  std::vector<std::unique_ptr<test::RawConnection>> held;
  for (int i = 0; i < 256; ++i) {
    held.push_back(std::make_unique<test::RawConnection>(daemon.port(), "127.0.0.1"));
    ASSERT_TRUE(held.back()->connected()) << i;
    // May fail: a connection the daemon refused at once is already closed.
    (void)held.back()->send("POST /api/v1/events HTTP/1.1\r\nHost: x\r\n");
  }
  // Once a new connection from 127.0.0.1 itself is refused, the daemon has taken every
  // connection it will take from it (the kernel's backlog is drained): the state the attack
  // aims at. The probe sends nothing, so that the refusal's close cannot turn into a reset
  // that loses the 503.
  int attempts = 0;
  std::string refusal;
  for (; attempts < 200; ++attempts) {
    refusal.clear();
    test::RawConnection probe(daemon.port(), "127.0.0.1");
    if (probe.connected() && probe.response_within(1s, &refusal) == 503) break;
  }
  ASSERT_LT(attempts, 200) << "127.0.0.1 was never refused";
  EXPECT_NE(refusal.find("too_many_connections"), std::string::npos) << refusal;

  // Another peer is served at once.
  std::string other;
  EXPECT_EQ(health_from(daemon.port(), "127.0.0.2", &other), 200) << other;
  std::string metrics;
  ASSERT_EQ(get_from(daemon.port(), "127.0.0.2", "/api/v1/metrics", &metrics, test::kViewerToken),
            200)
      << metrics;
  // At most 32 of the 256 are held, the rest refused. 127.0.0.2's own connections may count too:
  // this request's, and the two /health ones, which the server may still be closing (its close
  // is asynchronous to the client's).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(metrics, m, std::regex("\nptzcov_http_connections ([0-9]+)\n")))
      << metrics;
  EXPECT_LE(std::stoi(m[1]), 32 + 3) << metrics;
  ASSERT_TRUE(std::regex_search(metrics, m,
                                std::regex("\nptzcov_http_connections_refused_total ([0-9]+)\n")))
      << metrics;
  EXPECT_GE(std::stoi(m[1]), 256 - 32) << metrics;
  EXPECT_TRUE(daemon.process().running());
}

// A head that never completes is closed after header_timeout_s (here 1 s), long before
// idle_timeout_s (here 120 s, the body's deadline) - and it gets no answer.
TEST(PtzcovdConnections, AHalfSentHeadIsClosedAfterTheHeadDeadline) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "head-deadline");
  const fs::path config = test::write_daemon_files(sim, dir);
  set_api(config, {{"header_timeout_s", 1.0}, {"idle_timeout_s", 120.0}});
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();

  test::RawConnection half(daemon.port());
  ASSERT_TRUE(half.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n"));
  test::RawConnection silent(daemon.port());  // connected, nothing sent
  ASSERT_TRUE(silent.connected());
  std::string received;
  EXPECT_TRUE(half.closed_within(30s, &received)) << "a half-sent head was kept 30 s";
  EXPECT_EQ(received, "");
  EXPECT_TRUE(silent.closed_within(30s, &received)) << "a silent connection was kept 30 s";
  EXPECT_EQ(received, "");

  // A head sent in time with a body that takes longer than the head deadline is still read:
  // the body has idle_timeout_s.
  const std::string body = R"({"position": [2, 3, 0], "sigma": 0.5, "weight": 3, "ttl_s": 60})";
  test::RawConnection slow_body(daemon.port());
  ASSERT_TRUE(slow_body.send("POST /api/v1/events HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                             test::kOperatorToken +
                             "\r\nContent-Type: application/json\r\nConnection: close\r\n"
                             "Content-Length: " +
                             std::to_string(body.size()) + "\r\n\r\n"));
  std::string early;
  EXPECT_FALSE(slow_body.closed_within(1500ms, &early)) << "closed while the body was due";
  EXPECT_EQ(early, "");
  ASSERT_TRUE(slow_body.send(body));
  std::string answer;
  EXPECT_EQ(slow_body.response_within(10s, &answer), 201) << answer;
}

// A declared body on a route the head's token cannot use is refused right after the head,
// without waiting for a byte of it (it used to be awaited for idle_timeout_s, 30 s).
TEST(PtzcovdConnections, ABodyIsNotReadWhenTheTokenCannotUseTheRoute) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "early-refusal");
  test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  const json density = test::http(daemon.port(), "GET", "/api/v1/density").json();

  struct Case {
    const char* what;
    std::string method, target, authorization, extra;
    int status;
    const char* code;
  };
  const std::vector<Case> cases = {
      {"no token", "POST", "/api/v1/events", "", "", 401, "unauthorized"},
      {"unknown token", "PUT", "/api/v1/density", "Authorization: Bearer not-a-token\r\n", "", 401,
       "unauthorized"},
      {"viewer on an operator route", "POST", "/api/v1/density/gaussians",
       "Authorization: Bearer " + test::kViewerToken + "\r\n", "", 403, "forbidden"},
      {"operator on an admin route, expecting 100-continue", "PUT", "/api/v1/config",
       "Authorization: Bearer " + test::kOperatorToken + "\r\n", "Expect: 100-continue\r\n", 403,
       "forbidden"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    test::RawConnection conn(daemon.port());
    ASSERT_TRUE(conn.send(c.method + " " + c.target + " HTTP/1.1\r\nHost: x\r\n" + c.authorization +
                          c.extra +
                          "Content-Type: application/json\r\nContent-Length: 900000\r\n\r\n"));
    std::string received;
    EXPECT_EQ(conn.response_within(10s, &received), c.status) << received;
    EXPECT_NE(received.find(std::string("\"code\":\"") + c.code + "\""), std::string::npos)
        << received;
    EXPECT_EQ(received.find("100 Continue"), std::string::npos) << received;
    EXPECT_NE(received.find("Connection: close"), std::string::npos) << received;
    EXPECT_TRUE(conn.closed_within(20s)) << "kept open after the refusal";
  }
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/density").json(), density);
  EXPECT_TRUE(daemon.process().running());
}

}  // namespace
}  // namespace ptzcov
