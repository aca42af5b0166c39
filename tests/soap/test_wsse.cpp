// WS-Security UsernameToken: the known digest vector, header round trip, server verification.
#include <gtest/gtest.h>

#include "ptzcov/soap/crypto.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/wsse.hpp"

using namespace ptzcov::soap;

TEST(Wsse, PasswordDigestKnownVector) {
  const auto nonce = base64_decode("P5DCSat85nLR9gvGZ+vJpA==");
  ASSERT_TRUE(nonce);
  EXPECT_EQ(wsse_password_digest(*nonce, "2026-12-13T15:06:20.000Z", "admin"),
            "SCl1YTt0G3Swo0Y/DQaz+NKBv7o=");
}

TEST(Wsse, FormatsAndParsesUtc) {
  const auto t = parse_utc("2026-12-13T15:06:20.000Z");
  ASSERT_TRUE(t);
  EXPECT_EQ(format_utc(*t), "2026-12-13T15:06:20.000Z");
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::seconds>(t->time_since_epoch()).count(),
            1797174380);
  EXPECT_EQ(format_utc(*parse_utc("2023-05-24T21:25:05+02:00")), "2023-05-24T19:25:05.000Z");
  EXPECT_FALSE(parse_utc("2026-13-13T15:06:20Z"));
  EXPECT_FALSE(parse_utc("yesterday"));
  EXPECT_FALSE(parse_utc("0001-01-01T00:00:00Z"));  // found by fuzzing: overflowed the clock
  EXPECT_TRUE(parse_utc("1970-01-01T00:00:00Z"));   // what unset cameras report
  EXPECT_FALSE(parse_utc("2026-12-13T15:06:20Zjunk"));
}

TEST(Wsse, HeaderRoundTripsThroughServerVerification) {
  const auto created = *parse_utc("2026-12-13T15:06:20.000Z");
  const UsernameToken token = make_username_token("admin", "secret", created);
  EXPECT_EQ(token.created, "2026-12-13T15:06:20.000Z");
  EXPECT_EQ(base64_decode(token.nonce_b64).value_or("").size(), 16u);

  const std::string env = build_envelope("<tds:GetDeviceInformation/>", security_header_xml(token));
  SoapMessage m = parse_envelope(env);
  ASSERT_EQ(m.kind, SoapKind::kBody) << m.error;
  std::string error;
  const auto parsed = extract_username_token(m.envelope, error);
  ASSERT_TRUE(parsed) << error;
  EXPECT_EQ(parsed->username, "admin");
  EXPECT_EQ(parsed->created, token.created);
  EXPECT_EQ(parsed->nonce_b64, token.nonce_b64);
  EXPECT_EQ(parsed->password_type, ns::kPasswordDigest);
  EXPECT_TRUE(verify_username_token(*parsed, "secret"));
  EXPECT_FALSE(verify_username_token(*parsed, "Secret"));
}

TEST(Wsse, ExtractReportsMissingParts) {
  std::string error;
  SoapMessage m = parse_envelope(build_envelope("<tds:GetDeviceInformation/>"));
  EXPECT_FALSE(extract_username_token(m.envelope, error));
  EXPECT_EQ(error, "no SOAP Header");
}

TEST(Wsse, VerifiesTheBoschCapturedRequestShape) {
  // The Bosch capture's requests are re-serialised with default namespaces everywhere; the
  // extractor must find the token regardless of prefixes.
  const std::string env =
      R"(<Envelope xmlns="http://www.w3.org/2003/05/soap-envelope"><Header><Security xmlns="http://docs.oasis-open.org/wss/2004/01/oasis-200401-wss-wssecurity-secext-1.0.xsd"><UsernameToken><Username>service</Username><Password Type="http://docs.oasis-open.org/wss/2004/01/oasis-200401-wss-username-token-profile-1.0#PasswordDigest">x</Password><Nonce>z+9a5su+aP2uUzmelvXQ6g==</Nonce><Created xmlns="http://docs.oasis-open.org/wss/2004/01/oasis-200401-wss-wssecurity-utility-1.0.xsd">2025-11-10T17:32:58Z</Created></UsernameToken></Security></Header><Body/></Envelope>)";
  SoapMessage m = parse_envelope(env);
  std::string error;
  const auto t = extract_username_token(m.envelope, error);
  ASSERT_TRUE(t) << error;
  EXPECT_EQ(t->username, "service");
  EXPECT_EQ(t->created, "2025-11-10T17:32:58Z");
  EXPECT_FALSE(verify_username_token(*t, "anything"));
}
