// Auth: a simulated camera's credential checks, WS-Security UsernameToken and HTTP Digest,
// with the freshness and replay policy that the soap primitives leave to the server.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "ptzcov/soap/http_digest.hpp"
#include "ptzcov/soap/wsse.hpp"

namespace ptzcov::camsim {

enum class AuthOutcome {
  kOk,
  kMissing,    // no credentials at all
  kMalformed,  // credentials present but unparsable
  kWrongUser,
  kBadPassword,  // digest mismatch
  kStale,        // WS-Security Created outside the window / Digest nonce expired or unknown
  kReplay,       // WS-Security nonce or Digest nonce-count seen before
};

const char* to_string(AuthOutcome outcome) noexcept;

class Authenticator {
 public:
  // Same window for both the Created skew (gSOAP's default clock skew) and digest nonces.
  static constexpr std::chrono::seconds kWindow{300};

  Authenticator(std::string user, std::string password, std::string realm);

  // camera_now: the camera's own clock (true time plus its offset), Created is judged by it.
  AuthOutcome check_wsse(const soap::UsernameToken& token,
                         std::chrono::system_clock::time_point camera_now);
  AuthOutcome check_digest(std::string_view authorization, std::string_view method,
                           std::string_view target, std::chrono::steady_clock::time_point now);
  // WWW-Authenticate values for a 401: SHA-256 first (preferred), then MD5, same fresh nonce.
  std::vector<std::string> challenges(bool stale, std::chrono::steady_clock::time_point now);

 private:
  struct DigestNonce {
    std::chrono::steady_clock::time_point issued;
    std::uint64_t last_nc = 0;
  };
  void prune(std::chrono::steady_clock::time_point now);

  std::string user_, password_, realm_, opaque_;
  std::mutex mutex_;
  // WS-Security nonces by Created time (camera clock), kept while their Created is in window.
  std::map<std::string, std::chrono::system_clock::time_point> wsse_nonces_;
  std::map<std::string, DigestNonce> digest_nonces_;
};

}  // namespace ptzcov::camsim
