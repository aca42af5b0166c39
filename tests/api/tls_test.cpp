// With a certificate and key the server speaks HTTPS and WSS only, through the same session
// code as plain HTTP; a missing key file is an error at start() that names it.
#include <gtest/gtest.h>

#include "harness.hpp"
#include "ptzcov/test/process.hpp"
#include "tls_client.hpp"

namespace ptzcov::api_test {
namespace {

using nlohmann::json;

std::filesystem::path tls_dir() {
  static const auto dir = [] {
    const auto d = test::scratch_dir("api") / "tls";
    write_self_signed(d);
    return d;
  }();
  return dir;
}

Harness::Options with_tls() {
  return {.server = [](api::ServerOptions& o) {
    o.tls_certificate = (tls_dir() / "cert.pem").string();
    o.tls_key = (tls_dir() / "key.pem").string();
  }};
}

TEST(ApiTls, ServesHttpsAndWss) {
  Harness h(with_tls());
  const auto health = tls_request(h.port(), "GET", "/api/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  const auto state = tls_request(h.port(), "GET", "/api/v1/state", bearer(kViewer));
  ASSERT_TRUE(state);
  EXPECT_EQ(state->status, 200);
  EXPECT_EQ(state->body, *h.service().state_text());
  const auto refused = tls_request(h.port(), "GET", "/api/v1/state");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 401);
  EXPECT_EQ(json::parse(refused->body).at("error").at("code"), "unauthorized");

  const auto first = wss_first_message(h.port(), {"bearer." + kViewer});
  ASSERT_TRUE(first);
  EXPECT_EQ(json::parse(*first).at("type"), "state");
  EXPECT_FALSE(wss_first_message(h.port(), {"bearer.not-the-right-token-123"}));
}

TEST(ApiTls, PlainHttpGetsNoAnswer) {
  Harness h(with_tls());
  const std::string received = raw_exchange(
      h.port(), "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", 10s);
  EXPECT_EQ(received.find("HTTP/1.1 200"), std::string::npos) << received;
}

TEST(ApiTls, AMissingKeyIsNamedAtStart) {
  Harness h({});
  api::ServerOptions options;
  options.port = 0;
  options.tls_certificate = (tls_dir() / "cert.pem").string();
  options.tls_key = (tls_dir() / "missing-key.pem").string();
  api::Server tls(h.service(), options);
  try {
    tls.start();
    FAIL() << "started without its key";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing-key.pem"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ptzcov::api_test
