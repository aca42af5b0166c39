// One camera's SOAP transport: WS-Security and HTTP Digest negotiation, faults mapped to Status.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/http/digest_session.hpp"
#include "ptzcov/http/http_client.hpp"
#include "ptzcov/http/log.hpp"
#include "ptzcov/http/url.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/http_digest.hpp"

namespace ptzcov::onvif {

// The transport's names, shared with the vendor drivers (ptzcov_http).
using http::DigestRequirement;
using http::Headers;
using http::HttpClient;
using http::HttpError;
using http::HttpLimits;
using http::HttpRequest;
using http::HttpResponse;
using http::HttpResult;
using http::LogLevel;
using http::LogSink;
using http::parse_url;
using http::rebase;
using http::Url;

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

  std::string username_;
  std::string password_;
  LogSink log_;
  HttpClient http_;
  AuthPreference preference_;
  AuthMode mode_ = AuthMode::kUnknown;
  bool wsse_refused_ = false;
  http::DigestSession digest_;  // Digest only: ONVIF cameras are not sent Basic
  std::optional<std::chrono::system_clock::time_point> camera_utc_;
  drivers::Clock::time_point camera_observed_at_{};
};

}  // namespace ptzcov::onvif
