// Fuzzes the HTTP Digest header grammar both ways: WWW-Authenticate challenges a camera sends
// us, and Authorization headers a client sends the simulator.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ptzcov/soap/http_digest.hpp"

using namespace ptzcov::soap;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view header(reinterpret_cast<const char*>(data), size);
  std::string error;
  if (const auto list = parse_www_authenticate(header, error)) {
    for (const auto& c : *list) (void)c.param("realm");
    if (const auto ch = select_digest_challenge(*list, error)) {
      const std::string auth = digest_authorization(*ch, "admin", "pw", "POST", "/onvif", 1, "c");
      // What we send must parse back and verify: a cheap round-trip oracle.
      const auto parsed = parse_digest_authorization(auth, error);
      if (!parsed || !verify_digest_authorization(*parsed, "POST", "pw")) __builtin_trap();
      // A challenge is never a downgrade of itself; anything but MD5 without qop is one to that.
      if (!digest_downgrade(*ch, *ch).empty()) __builtin_trap();
      DigestChallenge weakest = *ch;
      weakest.algorithm = DigestAlgorithm::kMd5;
      weakest.qop_auth = false;
      const bool is_weakest =
          weaker_than_sha256_auth(*ch).find("MD5") != std::string::npos && !ch->qop_auth;
      if (digest_downgrade(*ch, weakest).empty() != is_weakest) __builtin_trap();
    }
  }
  if (const auto a = parse_digest_authorization(header, error)) {
    (void)verify_digest_authorization(*a, "GET", "pw");
  }
  return 0;
}
