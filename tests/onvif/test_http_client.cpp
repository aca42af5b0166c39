// HttpClient over real loopback sockets: success, stalls, garbage, refusals, size limits.
#include <gtest/gtest.h>

#include "ptzcov/http/http_client.hpp"
#include "test_server.hpp"

using namespace ptzcov;
using namespace ptzcov::http;
using namespace std::chrono_literals;
using test::ServerReply;
using test::TestServer;

namespace {

HttpRequest get(const TestServer& s, std::string target = "/x") {
  HttpRequest r;
  r.method = "GET";
  r.host = "127.0.0.1";
  r.port = s.port();
  r.target = std::move(target);
  return r;
}

}  // namespace

TEST(HttpClient, RoundTripsARequest) {
  TestServer server([](const test::ServerRequest& r) {
    ServerReply rep;
    rep.body = r.method + " " + r.target + " " + r.header("Host");
    rep.headers = {{"WWW-Authenticate", "Basic realm=\"a\""},
                   {"www-authenticate", "Digest nonce=\"n\""}};
    return rep;
  });
  HttpClient client;
  const HttpResult r = client.send(get(server, "/a?b=c"), drivers::Clock::now() + 2s);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.response.status, 200);
  EXPECT_EQ(r.response.body, "GET /a?b=c 127.0.0.1:" + std::to_string(server.port()));
  EXPECT_EQ(r.response.header("WWW-Authenticate"), "Basic realm=\"a\", Digest nonce=\"n\"");
}

TEST(HttpClient, StalledServerTimesOutWithinTheDeadline) {
  TestServer server([](const test::ServerRequest&) { return ServerReply::stall(); });
  HttpClient client;
  const auto start = drivers::Clock::now();
  const HttpResult r = client.send(get(server), start + 300ms);
  const auto took = drivers::Clock::now() - start;
  EXPECT_EQ(r.error, HttpError::kTimeout) << r.message;
  EXPECT_LT(took, 300ms + 1s);  // generous slack; the point is "it returned"
  // The client stays usable after a timeout.
  TestServer ok([](const test::ServerRequest&) { return ServerReply::soap("fine"); });
  EXPECT_EQ(client.send(get(ok), drivers::Clock::now() + 2s).response.body, "fine");
}

TEST(HttpClient, GarbageIsAProtocolError) {
  TestServer server([](const test::ServerRequest&) {
    static constexpr char kBytes[] = "\x16\x03\x01\x00\xff garbage \0\r\n\r\n";  // TLS-ish junk
    return ServerReply::raw(std::string(kBytes, sizeof kBytes - 1));
  });
  HttpClient client;
  const HttpResult r = client.send(get(server), drivers::Clock::now() + 2s);
  EXPECT_EQ(r.error, HttpError::kProtocol) << r.message;
}

TEST(HttpClient, ClosedWithoutAnswerAndRefused) {
  TestServer server([](const test::ServerRequest&) {
    ServerReply r;
    r.kind = ServerReply::Kind::kClose;
    return r;
  });
  HttpClient client;
  HttpResult r = client.send(get(server), drivers::Clock::now() + 2s);
  EXPECT_EQ(r.error, HttpError::kConnect) << r.message;
  std::uint16_t port = 0;
  {
    TestServer gone([](const test::ServerRequest&) { return ServerReply::soap(""); });
    port = gone.port();
  }
  HttpRequest req = get(server);
  req.port = port;
  r = client.send(req, drivers::Clock::now() + 2s);
  EXPECT_EQ(r.error, HttpError::kConnect) << r.message;
  EXPECT_NE(r.message.find("connecting"), std::string::npos) << r.message;
}

TEST(HttpClient, BodyLimitIsEnforced) {
  TestServer server(
      [](const test::ServerRequest&) { return ServerReply::soap(std::string(5000, 'x')); });
  HttpClient client(HttpLimits{1000, 16384});
  const HttpResult r = client.send(get(server), drivers::Clock::now() + 2s);
  EXPECT_EQ(r.error, HttpError::kTooLarge) << r.message;
}

TEST(HttpClient, PastDeadlineFailsImmediately) {
  TestServer server([](const test::ServerRequest&) { return ServerReply::soap("x"); });
  HttpClient client;
  EXPECT_EQ(client.send(get(server), drivers::Clock::now() - 1ms).error, HttpError::kTimeout);
}
