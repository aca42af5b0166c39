// HTTP Digest: RFC 7616 section 3.9.1 and RFC 2617 section 3.5 vectors, header grammar, server
// side.
#include <gtest/gtest.h>

#include "ptzcov/soap/http_digest.hpp"

using namespace ptzcov::soap;

namespace {

constexpr const char* kRfc7616Challenge =
    R"(Digest realm="http-auth@example.org", qop="auth, auth-int", algorithm=SHA-256, )"
    R"(nonce="7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v", )"
    R"(opaque="FQhe/qaU925kfnzjCev0ciny7QMkPqMAFRtzCUYo5tdS", )"
    R"(Digest realm="http-auth@example.org", qop="auth, auth-int", algorithm=MD5, )"
    R"(nonce="7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v", )"
    R"(opaque="FQhe/qaU925kfnzjCev0ciny7QMkPqMAFRtzCUYo5tdS")";
constexpr const char* kCnonce7616 = "f2/wE4q74E6zIJEtWaHKaf5wv/H5QzzpXusqGemxURZJ";

}  // namespace

TEST(HttpDigest, Rfc7616Md5AndSha256Responses) {
  EXPECT_EQ(
      digest_response(DigestAlgorithm::kMd5, "Mufasa", "http-auth@example.org", "Circle of Life",
                      "GET", "/dir/index.html", "7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v",
                      "00000001", kCnonce7616, "auth"),
      "8ca523f5e9506fed4657c9700eebdbec");
  EXPECT_EQ(
      digest_response(DigestAlgorithm::kSha256, "Mufasa", "http-auth@example.org", "Circle of Life",
                      "GET", "/dir/index.html", "7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v",
                      "00000001", kCnonce7616, "auth"),
      "753927fa0e85d155564e2e272a28d1802ca10daf4496794697cf8db5856cb6c1");
}

TEST(HttpDigest, Rfc2617Response) {
  EXPECT_EQ(digest_response(DigestAlgorithm::kMd5, "Mufasa", "testrealm@host.com", "Circle Of Life",
                            "GET", "/dir/index.html", "dcd98b7102dd2f0e8b11d0f600bfb0c093",
                            "00000001", "0a4f113b", "auth"),
            "6629fae49393a05397450978507c4ef1");
}

TEST(HttpDigest, ParsesTwoChallengesAndPrefersSha256) {
  std::string error;
  const auto list = parse_www_authenticate(kRfc7616Challenge, error);
  ASSERT_TRUE(list) << error;
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ(*(*list)[0].param("algorithm"), "SHA-256");
  EXPECT_EQ(*(*list)[1].param("algorithm"), "MD5");
  EXPECT_EQ(*(*list)[1].param("qop"), "auth, auth-int");
  const auto ch = select_digest_challenge(*list, error);
  ASSERT_TRUE(ch) << error;
  EXPECT_EQ(ch->algorithm, DigestAlgorithm::kSha256);
  EXPECT_TRUE(ch->qop_auth);
  EXPECT_EQ(ch->realm, "http-auth@example.org");
  EXPECT_EQ(ch->opaque, "FQhe/qaU925kfnzjCev0ciny7QMkPqMAFRtzCUYo5tdS");

  const std::string h = digest_authorization(*ch, "Mufasa", "Circle of Life", "GET",
                                             "/dir/index.html", 1, kCnonce7616);
  EXPECT_NE(
      h.find(R"(response="753927fa0e85d155564e2e272a28d1802ca10daf4496794697cf8db5856cb6c1")"),
      std::string::npos)
      << h;
  EXPECT_NE(h.find("nc=00000001"), std::string::npos);
  EXPECT_NE(h.find("qop=auth,"), std::string::npos);
}

TEST(HttpDigest, QuotedStringsEscapesAndMixedSchemes) {
  std::string error;
  const auto list = parse_www_authenticate(
      R"(Basic realm="cam", Negotiate abc+/==, Digest realm="a \"quoted\" \\ realm",nonce=xyz,stale=TRUE,algorithm=MD5-sess)",
      error);
  ASSERT_TRUE(list) << error;
  ASSERT_EQ(list->size(), 3u);
  EXPECT_EQ((*list)[0].scheme, "Basic");
  EXPECT_EQ((*list)[1].token68, "abc+/==");
  EXPECT_EQ(*(*list)[2].param("realm"), R"(a "quoted" \ realm)");
  const auto ch = select_digest_challenge(*list, error);
  ASSERT_TRUE(ch) << error;
  EXPECT_EQ(ch->nonce, "xyz");
  EXPECT_TRUE(ch->stale);
  EXPECT_FALSE(ch->qop_present);
  EXPECT_EQ(ch->algorithm, DigestAlgorithm::kMd5Sess);
}

TEST(HttpDigest, RejectsMalformedHeaders) {
  std::string error;
  EXPECT_FALSE(parse_www_authenticate(R"(Digest realm="unterminated)", error));
  EXPECT_FALSE(parse_www_authenticate("", error));
  EXPECT_FALSE(parse_www_authenticate(R"(Digest "x")", error));
  const auto only_int = parse_www_authenticate(R"(Digest nonce="n", qop="auth-int")", error);
  ASSERT_TRUE(only_int);
  EXPECT_FALSE(select_digest_challenge(*only_int, error));
  const auto unknown = parse_www_authenticate(R"(Digest nonce="n", algorithm=SHA-512-256)", error);
  ASSERT_TRUE(unknown);
  EXPECT_FALSE(select_digest_challenge(*unknown, error));
  EXPECT_NE(error.find("SHA-512-256"), std::string::npos);
}

TEST(HttpDigest, ServerChallengeParseAndVerifyRoundTrip) {
  for (const auto alg : {DigestAlgorithm::kMd5, DigestAlgorithm::kSha256, DigestAlgorithm::kMd5Sess,
                         DigestAlgorithm::kSha256Sess}) {
    std::string error;
    const std::string challenge = make_digest_challenge("ptzcov", "n0nce", alg, "op", false);
    const auto list = parse_www_authenticate(challenge, error);
    ASSERT_TRUE(list) << error;
    const auto ch = select_digest_challenge(*list, error);
    ASSERT_TRUE(ch) << error;
    EXPECT_EQ(ch->algorithm, alg);
    const std::string auth =
        digest_authorization(*ch, "admin", "pw", "POST", "/onvif/device_service", 7);
    const auto parsed = parse_digest_authorization(auth, error);
    ASSERT_TRUE(parsed) << error;
    EXPECT_EQ(parsed->nc, "00000007");
    EXPECT_EQ(parsed->opaque, "op");
    EXPECT_TRUE(verify_digest_authorization(*parsed, "POST", "pw"));
    EXPECT_FALSE(verify_digest_authorization(*parsed, "POST", "wrong"));
    EXPECT_FALSE(verify_digest_authorization(*parsed, "GET", "pw"));
  }
}

TEST(HttpDigest, ParsesTheRfc2617AuthorizationExample) {
  std::string error;
  const auto a = parse_digest_authorization(
      R"(Digest username="Mufasa", realm="testrealm@host.com", nonce="dcd98b7102dd2f0e8b11d0f600bfb0c093", uri="/dir/index.html", qop=auth, nc=00000001, cnonce="0a4f113b", response="6629fae49393a05397450978507c4ef1", opaque="5ccc069c403ebaf9f0171e9517f40e41")",
      error);
  ASSERT_TRUE(a) << error;
  EXPECT_TRUE(verify_digest_authorization(*a, "GET", "Circle Of Life"));
  EXPECT_FALSE(parse_digest_authorization(R"(Digest username="x", realm="r")", error));
  EXPECT_NE(error.find("nonce"), std::string::npos);
}

TEST(HttpDigest, SessWithoutQopStillSendsTheCnonce) {
  // Found by fuzz_digest_challenge: -sess puts the cnonce into HA1, so it must travel even
  // when the server offered no qop, or the server cannot verify.
  std::string error;
  const auto list =
      parse_www_authenticate(R"(Digest realm="r", nonce="n", algorithm=MD5-sess)", error);
  ASSERT_TRUE(list);
  const auto ch = select_digest_challenge(*list, error);
  ASSERT_TRUE(ch);
  const auto parsed =
      parse_digest_authorization(digest_authorization(*ch, "u", "pw", "GET", "/", 1, "c"), error);
  ASSERT_TRUE(parsed) << error;
  EXPECT_EQ(parsed->cnonce, "c");
  EXPECT_TRUE(verify_digest_authorization(*parsed, "GET", "pw"));
}

TEST(HttpDigest, ChallengesWithControlCharactersAreRefused) {
  std::string error;
  const auto list = parse_www_authenticate("Digest realm=\"r\", nonce=\"a\rb\"", error);
  ASSERT_TRUE(list);
  EXPECT_FALSE(select_digest_challenge(*list, error));
  EXPECT_EQ(error, "Digest challenge contains control characters");
}

// The strength checks the driver's "digest" setting and downgrade detection rest on.
TEST(HttpDigest, StrengthChecksNameWhatIsWeaker) {
  std::string error;
  const auto pick = [&](const char* header) {
    const auto list = parse_www_authenticate(header, error);
    EXPECT_TRUE(list) << error;
    auto ch = select_digest_challenge(*list, error);
    EXPECT_TRUE(ch) << error;
    return *ch;
  };
  const DigestChallenge md5_implicit = pick(R"(Digest realm="cam", qop="auth", nonce="n")");
  const DigestChallenge md5_no_qop = pick(R"(Digest realm="cam", nonce="n")");
  const DigestChallenge sha_no_qop = pick(R"(Digest realm="cam", nonce="n", algorithm=SHA-256)");
  const DigestChallenge sha_sess =
      pick(R"(Digest realm="cam", qop="auth", nonce="n", algorithm=SHA-256-sess)");
  EXPECT_EQ(describe_strength(md5_implicit), "MD5 with qop=auth");
  EXPECT_EQ(describe_strength(md5_no_qop), "MD5 without qop");
  EXPECT_EQ(describe_strength(sha_sess), "SHA-256-sess with qop=auth");

  EXPECT_EQ(weaker_than_sha256_auth(md5_implicit), "the camera offers only MD5 Digest");
  EXPECT_EQ(weaker_than_sha256_auth(sha_no_qop),
            "the camera offers SHA-256 Digest without qop=auth");
  EXPECT_EQ(weaker_than_sha256_auth(sha_sess), "");

  EXPECT_EQ(digest_downgrade(sha_sess, md5_implicit),
            "the camera offered Digest SHA-256-sess with qop=auth before and now offers only MD5 "
            "with qop=auth");
  EXPECT_NE(digest_downgrade(md5_implicit, md5_no_qop), "");  // lost qop=auth
  EXPECT_NE(digest_downgrade(sha_sess, sha_no_qop), "");
  EXPECT_EQ(digest_downgrade(md5_no_qop, md5_implicit), "");  // stronger is fine
  EXPECT_EQ(digest_downgrade(md5_implicit, sha_sess), "");
  EXPECT_EQ(digest_downgrade(sha_sess, sha_sess), "");

  // Of two SHA-256 challenges the one with qop=auth is taken, whatever their order.
  const DigestChallenge both =
      pick(R"(Digest realm="a", nonce="x", algorithm=SHA-256, )"
           R"(Digest realm="b", qop="auth", nonce="y", algorithm=SHA-256)");
  EXPECT_TRUE(both.qop_auth);
  EXPECT_EQ(both.realm, "b");
}
