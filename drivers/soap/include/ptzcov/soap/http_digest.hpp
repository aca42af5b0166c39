// RFC 7616 HTTP Digest access authentication: client answers and server challenges/checks.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ptzcov::soap {

// One challenge of a WWW-Authenticate header: scheme plus its parameters (unquoted, unescaped).
struct AuthChallenge {
  std::string scheme;                                       // as sent; compare case-insensitively
  std::vector<std::pair<std::string, std::string>> params;  // names lower-cased
  std::string token68;  // e.g. Negotiate blobs; empty for Digest/Basic
  const std::string* param(std::string_view name) const;
};

// Parses one or more comma-separated challenges (join several header lines with ", ").
// Returns nothing on malformed input rather than a half-parsed list.
std::optional<std::vector<AuthChallenge>> parse_www_authenticate(std::string_view header,
                                                                 std::string& error);

enum class DigestAlgorithm { kMd5, kMd5Sess, kSha256, kSha256Sess };
std::string_view to_string(DigestAlgorithm a) noexcept;
std::optional<DigestAlgorithm> parse_digest_algorithm(std::string_view name) noexcept;

struct DigestChallenge {
  std::string realm;
  std::string nonce;
  std::string opaque;
  DigestAlgorithm algorithm = DigestAlgorithm::kMd5;
  bool qop_auth = false;  // server offered qop=auth (we never do auth-int)
  bool qop_present = false;
  bool stale = false;
};

// Picks the strongest Digest challenge we can answer (SHA-256 over MD5, then qop=auth over
// none); nullopt if none.
std::optional<DigestChallenge> select_digest_challenge(const std::vector<AuthChallenge>& challenges,
                                                       std::string& error);

// A challenge's strength as people read it: "MD5 without qop", "SHA-256 with qop=auth".
std::string describe_strength(const DigestChallenge& challenge);
// Why `challenge` is weaker than SHA-256 (or SHA-256-sess) with qop=auth, RFC 7616's strong form
// (MD5 is broken, and without qop the client's cnonce is not in the hash); empty when it is not.
std::string weaker_than_sha256_auth(const DigestChallenge& challenge);
// Why `later` is weaker than `before` from the same server (MD5 after SHA-256, no qop after
// qop=auth): what a man in the middle who strips the stronger challenges achieves. Empty if not.
std::string digest_downgrade(const DigestChallenge& before, const DigestChallenge& later);

// The hex "response" value (RFC 7616 3.4.1). For qop=auth pass nc as "00000001" etc.
std::string digest_response(DigestAlgorithm algorithm, std::string_view username,
                            std::string_view realm, std::string_view password,
                            std::string_view method, std::string_view uri, std::string_view nonce,
                            std::string_view nc, std::string_view cnonce, std::string_view qop);

// The full Authorization header value. cnonce empty = generate a random one.
std::string digest_authorization(const DigestChallenge& challenge, std::string_view username,
                                 std::string_view password, std::string_view method,
                                 std::string_view uri, std::uint32_t nc, std::string cnonce = {});

// --- server side ---

// "Digest realm=..., qop="auth", algorithm=..., nonce=..., opaque=..." (stale when asked).
std::string make_digest_challenge(std::string_view realm, std::string_view nonce,
                                  DigestAlgorithm algorithm, std::string_view opaque = {},
                                  bool stale = false);

struct DigestAuthorization {
  std::string username, realm, nonce, uri, response, cnonce, opaque, qop, nc;
  DigestAlgorithm algorithm = DigestAlgorithm::kMd5;
};

std::optional<DigestAuthorization> parse_digest_authorization(std::string_view header,
                                                              std::string& error);
// Recomputes the response for the method and password; nonce freshness is the caller's policy.
bool verify_digest_authorization(const DigestAuthorization& auth, std::string_view method,
                                 std::string_view password);

}  // namespace ptzcov::soap
