// The dashboard's files carry a strict Content-Security-Policy and framing, sniffing and
// referrer headers: the bearer token sits in the page's localStorage, so no other origin may
// frame the page and no script may come from anywhere but the daemon itself.
#include <gtest/gtest.h>

#include "harness.hpp"

namespace ptzcov::api_test {
namespace {

// The directive `name` of a policy ("" when absent).
std::string directive(const std::string& policy, const std::string& name) {
  std::size_t at = 0;
  while (at < policy.size()) {
    const auto end = std::min(policy.find(';', at), policy.size());
    std::string d = policy.substr(at, end - at);
    d.erase(0, d.find_first_not_of(' '));
    if (d.rfind(name + " ", 0) == 0) return d.substr(name.size() + 1);
    at = end + 1;
  }
  return "";
}

TEST(ApiSecurityHeaders, StaticFilesCarryAStrictPolicy) {
  Harness h({});
  for (const char* target : {"/", "/index.html", "/app.js", "/style.css", "/no-such-file"}) {
    SCOPED_TRACE(target);
    const HttpReply r = request(h.port(), "GET", target);
    ASSERT_NE(r.status, 0);
    const std::string* csp = r.header("Content-Security-Policy");
    ASSERT_NE(csp, nullptr);
    EXPECT_EQ(directive(*csp, "default-src"), "'self'") << *csp;
    EXPECT_EQ(directive(*csp, "script-src"), "'self'") << *csp;
    EXPECT_EQ(directive(*csp, "style-src"), "'self'") << *csp;
    EXPECT_EQ(directive(*csp, "frame-ancestors"), "'none'") << *csp;
    EXPECT_EQ(directive(*csp, "object-src"), "'none'") << *csp;
    EXPECT_EQ(directive(*csp, "base-uri"), "'none'") << *csp;
    EXPECT_EQ(csp->find("unsafe"), std::string::npos) << *csp;  // no unsafe-inline or -eval
    EXPECT_EQ(csp->find('*'), std::string::npos) << *csp;
    ASSERT_NE(r.header("X-Frame-Options"), nullptr);
    EXPECT_EQ(*r.header("X-Frame-Options"), "DENY");
    ASSERT_NE(r.header("X-Content-Type-Options"), nullptr);
    EXPECT_EQ(*r.header("X-Content-Type-Options"), "nosniff");
    ASSERT_NE(r.header("Referrer-Policy"), nullptr);
    EXPECT_EQ(*r.header("Referrer-Policy"), "no-referrer");
  }
  // The API's answers too: a JSON document opened in a tab is no more frameable.
  const HttpReply health = request(h.port(), "GET", "/api/v1/health");
  ASSERT_NE(health.header("X-Frame-Options"), nullptr);
  EXPECT_EQ(*health.header("X-Frame-Options"), "DENY");
  ASSERT_NE(health.header("Content-Security-Policy"), nullptr);
}

// The dashboard offers ["ptzcov.v1", "bearer.TOKEN"]: the 101 answers ptzcov.v1 and no header
// of it carries the token.
TEST(ApiSecurityHeaders, TheStreamHandshakeNeverEchoesTheToken) {
  Harness h({});
  WsClient ws(h.port(), {.protocols = {"ptzcov.v1", "bearer." + kViewer}});
  ASSERT_TRUE(ws.open()) << ws.error();
  EXPECT_EQ(ws.accepted_protocol(), "ptzcov.v1");
  EXPECT_EQ(ws.accepted_protocol().find(kViewer), std::string::npos);
}

}  // namespace
}  // namespace ptzcov::api_test
