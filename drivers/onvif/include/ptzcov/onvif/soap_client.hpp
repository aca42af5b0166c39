// One camera's SOAP transport: WS-Security and HTTP Digest negotiation, faults mapped to Status.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/onvif/http_client.hpp"
#include "ptzcov/onvif/log.hpp"
#include "ptzcov/onvif/url.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/http_digest.hpp"

namespace ptzcov::onvif {

// What authenticated the last successful call; remembered so later calls skip the dance.
enum class AuthMode {
  kUnknown,
  kWsse,    // WS-Security UsernameToken in the SOAP header was enough
  kDigest,  // HTTP Digest was demanded (the WS-Security header is still sent alongside)
};
const char* to_string(AuthMode m) noexcept;

// Which mechanism to offer first. kAuto: WS-Security, then HTTP Digest when challenged (or when
// WS-Security is refused and a Digest challenge comes with the refusal). kDigest: never send a
// UsernameToken (for cameras whose WS-Security check is broken, e.g. by clock trouble).
enum class AuthPreference { kAuto, kDigest };

// Which HTTP Digest challenges are answered. Either way a camera that once offered SHA-256 (or
// qop=auth) is refused a later weaker challenge: only someone between us and the camera gains
// from a downgrade. kAny: the strongest the camera offers, MD5 and no-qop included (what most
// cameras offer). kSha256: only SHA-256 (or SHA-256-sess) with qop=auth; anything else is
// refused before a response is computed, so nothing crackable is ever sent.
enum class DigestRequirement { kAny, kSha256 };
const char* to_string(DigestRequirement r) noexcept;

class SoapClient {
 public:
  SoapClient(std::string username, std::string password, LogSink log, HttpLimits limits = {},
             AuthPreference preference = AuthPreference::kAuto,
             DigestRequirement digest = DigestRequirement::kAny);

  // POSTs a SOAP 1.2 request. `authenticate` false sends no credentials unless the camera
  // demands HTTP Digest. On kOk, `out` holds the parsed envelope.
  drivers::Status call(const Url& url, std::string_view operation, std::string_view body_xml,
                       bool authenticate, soap::SoapMessage& out, drivers::Deadline deadline);
  // A GET answering a Digest challenge if one comes (snapshots). kOk needs a 2xx.
  drivers::Status get(const Url& url, HttpResponse& out, drivers::Deadline deadline);

  // Anchors the camera clock to our monotonic clock, so Created follows the camera even when
  // our wall clock jumps.
  void set_camera_clock(std::chrono::system_clock::time_point camera_utc,
                        drivers::Clock::time_point observed_at);
  std::chrono::system_clock::time_point camera_now() const;

  AuthMode auth_mode() const noexcept { return mode_; }
  // The Digest challenge being answered ("SHA-256 with qop=auth"); empty before any.
  std::string digest_in_use() const;
  void log(LogLevel level, std::string_view message) const;

 private:
  HttpResult send(const Url& url, const std::string& method, const std::string& body,
                  std::string_view content_type, drivers::Deadline deadline, bool use_digest);
  // Takes the response's Digest challenge for the next requests; false (and why) when there is
  // none we can answer or it is one this client refuses (weaker than required or than before).
  bool take_challenge(const HttpResponse& r, std::string& error);

  std::string username_;
  std::string password_;
  LogSink log_;
  HttpClient http_;
  AuthPreference preference_;
  DigestRequirement digest_requirement_;
  // The strongest challenge this camera has offered: a weaker one later is refused.
  std::optional<soap::DigestChallenge> strongest_offered_;
  AuthMode mode_ = AuthMode::kUnknown;
  bool wsse_refused_ = false;
  std::optional<soap::DigestChallenge> challenge_;
  std::uint32_t nc_ = 0;
  std::optional<std::chrono::system_clock::time_point> camera_utc_;
  drivers::Clock::time_point camera_observed_at_{};
};

}  // namespace ptzcov::onvif
