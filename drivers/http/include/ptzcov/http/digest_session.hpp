// DigestSession: one camera's HTTP authentication state (the challenge answered, its nonce
// count, the strongest challenge the camera has offered) shared by every driver's transport.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ptzcov/http/http_client.hpp"
#include "ptzcov/soap/http_digest.hpp"

namespace ptzcov::http {

// Which HTTP Digest challenges are answered. Either way a camera that once offered SHA-256 (or
// qop=auth) is refused a later weaker challenge: only someone between us and the camera gains
// from a downgrade. kAny: the strongest the camera offers, MD5 and no-qop included (what most
// cameras offer). kSha256: only SHA-256 (or SHA-256-sess) with qop=auth; anything else is
// refused before a response is computed, so nothing crackable is ever sent.
enum class DigestRequirement { kAny, kSha256 };
const char* to_string(DigestRequirement r) noexcept;

// Whether a camera that offers only HTTP Basic gets the password (in the clear, on plain HTTP).
enum class BasicPolicy { kRefuse, kAllow };

class DigestSession {
 public:
  explicit DigestSession(DigestRequirement requirement = DigestRequirement::kAny,
                         BasicPolicy basic = BasicPolicy::kRefuse)
      : requirement_(requirement), basic_(basic) {}

  // Takes a 401's challenge for the next requests: the strongest Digest we answer, or Basic
  // when that is all the camera offers and the policy allows it. False, with why, when there
  // is none we answer or it is weaker than required or than the camera offered before.
  bool take(const HttpResponse& unauthorized, std::string& error);
  bool ready() const noexcept { return challenge_.has_value() || basic_in_use_; }
  bool basic() const noexcept { return basic_in_use_; }
  // The Authorization header value for the next request; call only when ready().
  std::string authorization(std::string_view username, std::string_view password,
                            std::string_view method, std::string_view uri);
  // What is being answered ("SHA-256 with qop=auth", "Basic"); empty before any challenge.
  std::string in_use() const;
  const std::optional<soap::DigestChallenge>& challenge() const noexcept { return challenge_; }

 private:
  DigestRequirement requirement_;
  BasicPolicy basic_;
  std::optional<soap::DigestChallenge> strongest_offered_;
  std::optional<soap::DigestChallenge> challenge_;
  bool basic_in_use_ = false;
  std::uint32_t nc_ = 0;
};

}  // namespace ptzcov::http
