// Server::stop() while the Service broadcasts to many stream clients and new ones are still
// handshaking: stop() returns, every client's connection ends, and no session is left
// subscribed. Under ThreadSanitizer
// (scripts/test.sh --sanitize=thread) this is the test of the sessions' outbox hand-off: a
// session used to publish its outbox on its strand after it was registered, so stop()'s thread
// read the pointer unsynchronized while the session was still writing it.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

using nlohmann::json;

TEST(ApiStreamShutdown, StopWhileBroadcastingToManyClientsAndHandshakes) {
  constexpr int kRounds = 3;
  constexpr int kClients = 24;
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    Harness h({});
    const WsClient::Options options{.protocols = {"ptzcov.v1", "bearer." + kViewer}};
    std::vector<std::unique_ptr<WsClient>> clients;
    for (int i = 0; i < kClients; ++i) {
      clients.push_back(std::make_unique<WsClient>(h.port(), options));
      ASSERT_TRUE(clients.back()->open()) << clients.back()->error();
    }
    std::atomic<bool> done{false};
    std::atomic<int> published{0};
    std::atomic<int> handshakes{0};
    std::thread broadcaster([&] {
      for (int i = 0; !done; ++i) {
        try {
          h.service().add_gaussian(
              {{"mean", {0.5 + 0.01 * (i % 100), 1.0, 0.0}}, {"sigma", 0.5}, {"weight", 1.0}});
          ++published;
        } catch (const std::exception&) {
          // the density book is full: go on publishing nothing new
        }
      }
    });
    std::vector<std::thread> connectors;
    for (int t = 0; t < 2; ++t) {
      connectors.emplace_back([&] {
        while (!done) {
          WsClient c(h.port(), options, 2s);  // refused once stop() closed the listener
          if (c.open()) ++handshakes;
        }
      });
    }
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while ((published < 10 || handshakes < 4) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(10ms);
    EXPECT_GE(published.load(), 10);
    h.server().stop();  // while both threads go on
    done = true;
    broadcaster.join();
    for (auto& t : connectors) t.join();

    // Every held client's connection has ended (read its backlog until then).
    for (auto& c : clients) {
      const auto until = std::chrono::steady_clock::now() + 10s;
      while (!c->ended() && std::chrono::steady_clock::now() < until) (void)c->read(100ms);
      EXPECT_TRUE(c->ended());
    }
    // Publications after stop() find every session's outbox closed: nothing is posted onto the
    // stopped I/O context, whose queued handlers are destroyed with the Server.
    for (int i = 0; i < 3; ++i)
      h.service().add_gaussian({{"mean", {1.0, 1.0, 0.0}}, {"sigma", 0.5}, {"weight", 1.0}});
  }
}

}  // namespace
}  // namespace ptzcov::api_test
