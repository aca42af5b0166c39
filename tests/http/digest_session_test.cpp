// DigestSession: which challenge is answered, Basic only when allowed and never after Digest,
// the SHA-256 requirement, and Authorization values a server-side check accepts.
#include <gtest/gtest.h>

#include "ptzcov/http/digest_session.hpp"
#include "ptzcov/soap/crypto.hpp"
#include "ptzcov/soap/http_digest.hpp"

namespace {

using namespace ptzcov;
using http::BasicPolicy;
using http::DigestRequirement;
using http::DigestSession;

http::HttpResponse unauthorized(std::vector<std::string> challenges) {
  http::HttpResponse r;
  r.status = 401;
  for (auto& c : challenges) r.headers.emplace_back("WWW-Authenticate", std::move(c));
  return r;
}

std::string md5_challenge(const char* nonce = "n1") {
  return soap::make_digest_challenge("cam", nonce, soap::DigestAlgorithm::kMd5, "op");
}
std::string sha_challenge(const char* nonce = "n1") {
  return soap::make_digest_challenge("cam", nonce, soap::DigestAlgorithm::kSha256, "op");
}

TEST(DigestSession, AnswersTheStrongestDigestAndTheServerAcceptsIt) {
  DigestSession s;
  std::string error;
  ASSERT_TRUE(s.take(unauthorized({md5_challenge(), sha_challenge()}), error)) << error;
  EXPECT_EQ(s.in_use(), "SHA-256 with qop=auth");
  const std::string value = s.authorization("admin", "pw", "GET", "/axis-cgi/param.cgi?x=1");
  const auto parsed = soap::parse_digest_authorization(value, error);
  ASSERT_TRUE(parsed) << error;
  EXPECT_EQ(parsed->nc, "00000001");
  EXPECT_EQ(parsed->uri, "/axis-cgi/param.cgi?x=1");
  EXPECT_TRUE(soap::verify_digest_authorization(*parsed, "GET", "pw"));
  EXPECT_FALSE(soap::verify_digest_authorization(*parsed, "GET", "other"));
  // The nonce count goes up with each request on the same challenge.
  const auto second =
      soap::parse_digest_authorization(s.authorization("admin", "pw", "PUT", "/"), error);
  ASSERT_TRUE(second) << error;
  EXPECT_EQ(second->nc, "00000002");
}

TEST(DigestSession, BasicOnlyIsRefusedByDefaultWithTheWayOutNamed) {
  DigestSession s;
  std::string error;
  EXPECT_FALSE(s.take(unauthorized({"Basic realm=\"AXIS_ACCC8E000000\""}), error));
  EXPECT_FALSE(s.ready());
  EXPECT_NE(error.find("only HTTP Basic"), std::string::npos) << error;
  EXPECT_NE(error.find("\"basic_auth\": true"), std::string::npos) << error;
}

TEST(DigestSession, BasicWhenAllowedSendsTheCredentialsBase64) {
  DigestSession s(DigestRequirement::kAny, BasicPolicy::kAllow);
  std::string error;
  ASSERT_TRUE(s.take(unauthorized({"Basic realm=\"AXIS\""}), error)) << error;
  EXPECT_TRUE(s.basic());
  EXPECT_EQ(s.in_use(), "Basic");
  EXPECT_EQ(s.authorization("root", "pass", "GET", "/"),
            "Basic " + soap::base64_encode("root:pass"));
}

TEST(DigestSession, DigestIsPreferredOverBasicEvenWhenBasicIsAllowed) {
  DigestSession s(DigestRequirement::kAny, BasicPolicy::kAllow);
  std::string error;
  ASSERT_TRUE(s.take(unauthorized({"Basic realm=\"cam\"", md5_challenge()}), error)) << error;
  EXPECT_FALSE(s.basic());
  EXPECT_EQ(s.in_use(), "MD5 with qop=auth");
}

TEST(DigestSession, BasicAfterDigestIsADowngradeAndRefused) {
  DigestSession s(DigestRequirement::kAny, BasicPolicy::kAllow);
  std::string error;
  ASSERT_TRUE(s.take(unauthorized({md5_challenge()}), error)) << error;
  EXPECT_FALSE(s.take(unauthorized({"Basic realm=\"cam\""}), error));
  EXPECT_NE(error.find("downgrade"), std::string::npos) << error;
  // The session keeps answering the Digest challenge it had.
  EXPECT_EQ(s.in_use(), "MD5 with qop=auth");
}

TEST(DigestSession, Md5AfterSha256IsRefusedAndSha256RequirementRefusesMd5AndBasic) {
  DigestSession s;
  std::string error;
  ASSERT_TRUE(s.take(unauthorized({sha_challenge()}), error)) << error;
  EXPECT_FALSE(s.take(unauthorized({md5_challenge("n2")}), error));
  EXPECT_NE(error.find("downgrade"), std::string::npos) << error;

  DigestSession strict(DigestRequirement::kSha256, BasicPolicy::kAllow);
  EXPECT_FALSE(strict.take(unauthorized({md5_challenge()}), error));
  EXPECT_NE(error.find("sha256"), std::string::npos) << error;
  EXPECT_FALSE(strict.take(unauthorized({"Basic realm=\"cam\""}), error));
  EXPECT_NE(error.find("sha256"), std::string::npos) << error;
  EXPECT_FALSE(strict.ready());
}

TEST(DigestSession, A401WithoutChallengeOrWithGarbageIsAnErrorNotACrash) {
  DigestSession s;
  std::string error;
  EXPECT_FALSE(s.take(unauthorized({}), error));
  EXPECT_NE(error.find("without a WWW-Authenticate"), std::string::npos) << error;
  EXPECT_FALSE(s.take(unauthorized({"Digest realm=\"unterminated"}), error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(s.take(unauthorized({"Negotiate abc=="}), error));
  EXPECT_FALSE(s.ready());
}

}  // namespace
