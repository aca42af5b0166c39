// DigestSession: challenge selection with the downgrade and SHA-256 policies, Basic as a last,
// opt-in resort.
#include "ptzcov/http/digest_session.hpp"

#include "ptzcov/soap/crypto.hpp"
#include "ptzcov/soap/xml.hpp"

namespace ptzcov::http {

const char* to_string(DigestRequirement r) noexcept {
  switch (r) {
    case DigestRequirement::kAny:
      return "any";
    case DigestRequirement::kSha256:
      return "sha256";
  }
  return "any";
}

bool DigestSession::take(const HttpResponse& r, std::string& error) {
  const std::string header = r.header("WWW-Authenticate");
  if (header.empty()) {
    error = "HTTP 401 without a WWW-Authenticate challenge";
    return false;
  }
  const auto list = soap::parse_www_authenticate(header, error);
  if (!list) return false;
  std::string digest_error;
  auto ch = soap::select_digest_challenge(*list, digest_error);
  if (!ch) {
    bool offers_basic = false;
    for (const auto& c : *list) offers_basic = offers_basic || soap::iequals(c.scheme, "Basic");
    if (!offers_basic) {
      error = digest_error;
      return false;
    }
    if (strongest_offered_) {
      error = "refusing HTTP Basic after the camera offered Digest (" +
              soap::describe_strength(*strongest_offered_) +
              "): a downgrade, possibly forged by someone on the camera network";
      return false;
    }
    if (basic_ == BasicPolicy::kRefuse) {
      error =
          "the camera offers only HTTP Basic, which sends the password in the clear; allow it "
          "with \"basic_auth\": true, or turn Digest on in the camera";
      return false;
    }
    if (requirement_ == DigestRequirement::kSha256) {
      error = "the camera offers only HTTP Basic, and \"digest\": \"sha256\" requires SHA-256";
      return false;
    }
    basic_in_use_ = true;
    challenge_.reset();
    return true;
  }
  if (requirement_ == DigestRequirement::kSha256) {
    if (const std::string weak = soap::weaker_than_sha256_auth(*ch); !weak.empty()) {
      error = "refusing HTTP Digest: " + weak +
              ", and this camera's \"digest\": \"sha256\" requires SHA-256 with qop=auth";
      return false;
    }
  }
  if (strongest_offered_) {
    if (const std::string down = soap::digest_downgrade(*strongest_offered_, *ch); !down.empty()) {
      error = "refusing HTTP Digest: " + down +
              ": a downgrade, possibly forged by someone on the camera network";
      return false;
    }
  }
  // Never weaker than before (refused above), so this one is now the strongest seen.
  strongest_offered_ = *ch;
  challenge_ = std::move(ch);
  basic_in_use_ = false;
  nc_ = 0;
  return true;
}

std::string DigestSession::authorization(std::string_view username, std::string_view password,
                                         std::string_view method, std::string_view uri) {
  if (basic_in_use_) {
    return "Basic " + soap::base64_encode(std::string(username) + ":" + std::string(password));
  }
  return soap::digest_authorization(*challenge_, username, password, method, uri, ++nc_);
}

std::string DigestSession::in_use() const {
  if (basic_in_use_) return "Basic";
  return challenge_ ? soap::describe_strength(*challenge_) : std::string();
}

}  // namespace ptzcov::http
