// Credential checks: digest maths from ptzcov_soap, freshness and replay policy here.
#include "ptzcov/camsim/auth.hpp"

#include <charconv>

#include "ptzcov/soap/crypto.hpp"
#include "ptzcov/soap/namespaces.hpp"

namespace ptzcov::camsim {

namespace {
// Bounds memory under a flood of distinct nonces; beyond it the oldest are forgotten first
// for digest, and new WS-Security tokens are refused (a replay must never slip through).
constexpr std::size_t kMaxNonces = 20000;
}  // namespace

const char* to_string(AuthOutcome outcome) noexcept {
  switch (outcome) {
    case AuthOutcome::kOk:
      return "ok";
    case AuthOutcome::kMissing:
      return "no credentials";
    case AuthOutcome::kMalformed:
      return "malformed credentials";
    case AuthOutcome::kWrongUser:
      return "unknown user";
    case AuthOutcome::kBadPassword:
      return "wrong password";
    case AuthOutcome::kStale:
      return "stale credentials";
    case AuthOutcome::kReplay:
      return "replayed credentials";
  }
  return "?";
}

Authenticator::Authenticator(std::string user, std::string password, std::string realm)
    : user_(std::move(user)),
      password_(std::move(password)),
      realm_(std::move(realm)),
      opaque_(soap::to_hex(soap::random_bytes(8))) {}

void Authenticator::prune(std::chrono::steady_clock::time_point now) {
  for (auto it = digest_nonces_.begin(); it != digest_nonces_.end();) {
    it = now - it->second.issued > kWindow ? digest_nonces_.erase(it) : std::next(it);
  }
}

AuthOutcome Authenticator::check_wsse(const soap::UsernameToken& token,
                                      std::chrono::system_clock::time_point camera_now) {
  if (token.password_type != soap::ns::kPasswordDigest) return AuthOutcome::kMalformed;
  const auto created = soap::parse_utc(token.created);
  if (!created || token.nonce_b64.empty()) return AuthOutcome::kMalformed;
  if (token.username != user_) return AuthOutcome::kWrongUser;
  if (!soap::verify_username_token(token, password_)) return AuthOutcome::kBadPassword;
  const auto skew = *created > camera_now ? *created - camera_now : camera_now - *created;
  if (skew > kWindow) return AuthOutcome::kStale;
  std::lock_guard lock(mutex_);
  for (auto it = wsse_nonces_.begin(); it != wsse_nonces_.end();) {
    const auto age = camera_now - it->second;
    it = age > kWindow || age < -kWindow ? wsse_nonces_.erase(it) : std::next(it);
  }
  if (wsse_nonces_.count(token.nonce_b64) != 0) return AuthOutcome::kReplay;
  if (wsse_nonces_.size() >= kMaxNonces) return AuthOutcome::kStale;
  wsse_nonces_.emplace(token.nonce_b64, *created);
  return AuthOutcome::kOk;
}

AuthOutcome Authenticator::check_digest(std::string_view authorization, std::string_view method,
                                        std::string_view target,
                                        std::chrono::steady_clock::time_point now) {
  std::string error;
  const auto auth = soap::parse_digest_authorization(authorization, error);
  if (!auth) return AuthOutcome::kMalformed;
  if (auth->qop != "auth" || auth->uri != target || auth->realm != realm_ || auth->cnonce.empty()) {
    return AuthOutcome::kMalformed;
  }
  std::uint64_t nc = 0;
  const auto* end = auth->nc.data() + auth->nc.size();
  if (auth->nc.size() != 8 || std::from_chars(auth->nc.data(), end, nc, 16).ptr != end) {
    return AuthOutcome::kMalformed;
  }
  if (auth->username != user_) return AuthOutcome::kWrongUser;
  if (!soap::verify_digest_authorization(*auth, method, password_))
    return AuthOutcome::kBadPassword;
  std::lock_guard lock(mutex_);
  prune(now);
  auto it = digest_nonces_.find(auth->nonce);
  if (it == digest_nonces_.end()) return AuthOutcome::kStale;
  if (nc <= it->second.last_nc) return AuthOutcome::kReplay;
  it->second.last_nc = nc;
  return AuthOutcome::kOk;
}

std::vector<std::string> Authenticator::challenges(bool stale,
                                                   std::chrono::steady_clock::time_point now) {
  const std::string nonce = soap::to_hex(soap::random_bytes(16));
  {
    std::lock_guard lock(mutex_);
    prune(now);
    while (digest_nonces_.size() >= kMaxNonces) {
      auto oldest = digest_nonces_.begin();
      for (auto it = digest_nonces_.begin(); it != digest_nonces_.end(); ++it) {
        if (it->second.issued < oldest->second.issued) oldest = it;
      }
      digest_nonces_.erase(oldest);
    }
    digest_nonces_[nonce] = {now, 0};
  }
  return {
      soap::make_digest_challenge(realm_, nonce, soap::DigestAlgorithm::kSha256, opaque_, stale),
      soap::make_digest_challenge(realm_, nonce, soap::DigestAlgorithm::kMd5, opaque_, stale)};
}

}  // namespace ptzcov::camsim
