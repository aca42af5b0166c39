// SoapClient: the only place that knows how ONVIF authentication and error shapes look on the wire.
#include "ptzcov/onvif/soap_client.hpp"

#include "ptzcov/soap/wsse.hpp"

namespace ptzcov::onvif {
using drivers::Status;
using drivers::StatusCode;

namespace {

Status make(StatusCode code, std::string message, int http_status = 0) {
  Status s;
  s.code = code;
  s.message = std::move(message);
  s.http_status = http_status;
  return s;
}

Status from_transport(const HttpResult& r, std::string_view what) {
  const std::string msg = std::string(what) + ": " + r.message;
  switch (r.error) {
    case HttpError::kTimeout:
      return make(StatusCode::kTimeout, msg);
    case HttpError::kConnect:
      return make(StatusCode::kUnreachable, msg);
    case HttpError::kProtocol:
    case HttpError::kTooLarge:
    case HttpError::kNone:
      break;
  }
  return make(StatusCode::kBadResponse, msg);
}

bool is_auth_fault(const soap::SoapFault& f) {
  const std::string_view sub = soap::local_part(f.subcode);
  return sub == "NotAuthorized" || sub == "FailedAuthentication" || sub == "InvalidSecurity" ||
         sub == "InvalidSecurityToken" || sub == "FailedCheck";
}

std::string describe_body(const std::string& body) {
  if (soap::trim(body).empty()) return "an empty body";
  const auto head = body.substr(0, 200);
  if (head.find("<html") != std::string::npos || head.find("<HTML") != std::string::npos ||
      head.find("<!DOCTYPE html") != std::string::npos)
    return "an HTML page";
  return "a non-SOAP body of " + std::to_string(body.size()) + " bytes";
}

}  // namespace

const char* to_string(AuthMode m) noexcept {
  switch (m) {
    case AuthMode::kUnknown:
      return "unknown";
    case AuthMode::kWsse:
      return "ws-security";
    case AuthMode::kDigest:
      return "http-digest";
  }
  return "unknown";
}

const char* to_string(DigestRequirement r) noexcept {
  switch (r) {
    case DigestRequirement::kAny:
      return "any";
    case DigestRequirement::kSha256:
      return "sha256";
  }
  return "any";
}

SoapClient::SoapClient(std::string username, std::string password, LogSink log, HttpLimits limits,
                       AuthPreference preference, DigestRequirement digest)
    : username_(std::move(username)),
      password_(std::move(password)),
      log_(std::move(log)),
      http_(limits),
      preference_(preference),
      digest_requirement_(digest) {}

std::string SoapClient::digest_in_use() const {
  return challenge_ ? soap::describe_strength(*challenge_) : std::string();
}

void SoapClient::log(LogLevel level, std::string_view message) const {
  if (log_) log_(level, message);
}

void SoapClient::set_camera_clock(std::chrono::system_clock::time_point camera_utc,
                                  drivers::Clock::time_point observed_at) {
  camera_utc_ = camera_utc;
  camera_observed_at_ = observed_at;
}

std::chrono::system_clock::time_point SoapClient::camera_now() const {
  if (!camera_utc_) return std::chrono::system_clock::now();
  return *camera_utc_ + std::chrono::duration_cast<std::chrono::system_clock::duration>(
                            drivers::Clock::now() - camera_observed_at_);
}

bool SoapClient::take_challenge(const HttpResponse& r, std::string& error) {
  const std::string header = r.header("WWW-Authenticate");
  if (header.empty()) {
    error = "HTTP 401 without a WWW-Authenticate challenge";
    return false;
  }
  const auto list = soap::parse_www_authenticate(header, error);
  if (!list) return false;
  auto ch = soap::select_digest_challenge(*list, error);
  if (!ch) return false;
  if (digest_requirement_ == DigestRequirement::kSha256) {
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
  nc_ = 0;
  return true;
}

HttpResult SoapClient::send(const Url& url, const std::string& method, const std::string& body,
                            std::string_view content_type, drivers::Deadline deadline,
                            bool use_digest) {
  HttpRequest req;
  req.method = method;
  req.host = url.host;
  req.port = url.port;
  req.target = url.target;
  req.body = body;
  if (!content_type.empty()) req.headers.emplace_back("Content-Type", std::string(content_type));
  if (use_digest && challenge_) {
    req.headers.emplace_back(
        "Authorization",
        soap::digest_authorization(*challenge_, username_, password_, method, url.target, ++nc_));
  }
  return http_.send(req, deadline);
}

Status SoapClient::call(const Url& url, std::string_view operation, std::string_view body_xml,
                        bool authenticate, soap::SoapMessage& out, drivers::Deadline deadline) {
  const bool have_credentials = !username_.empty();
  bool wsse =
      authenticate && have_credentials && preference_ != AuthPreference::kDigest && !wsse_refused_;
  auto make_envelope = [&](bool with_wsse) {
    std::string header;
    if (with_wsse) {
      header =
          soap::security_header_xml(soap::make_username_token(username_, password_, camera_now()));
    }
    return soap::build_envelope(body_xml, header);
  };
  std::string envelope = make_envelope(wsse);
  const std::string content_type =
      "application/soap+xml; charset=utf-8; action=\"" + std::string(operation) + "\"";
  const std::string op(operation.substr(operation.rfind('/') + 1));

  bool digest =
      have_credentials && challenge_.has_value() && (mode_ == AuthMode::kDigest || !authenticate);
  HttpResult r = send(url, "POST", envelope, content_type, deadline, digest);
  // A 401 with a Digest challenge: answer it (again, if our nonce went stale), resending the
  // full body. Two rounds at most, so a camera that keeps refusing cannot loop us. A refused
  // UsernameToken that comes with a Digest challenge gets one digest-only retry.
  std::string refused;  // why a challenge went unanswered, for the error
  for (int round = 0; round < 2 && r.ok() && have_credentials; ++round) {
    const bool challenged = r.response.status == 401;
    const bool wsse_refused = wsse && !digest && r.response.status != 401 &&
                              !r.response.header("WWW-Authenticate").empty() &&
                              r.response.status >= 400;
    if (!challenged && !wsse_refused) break;
    std::string why;
    if (!take_challenge(r.response, why)) {
      refused = std::move(why);
      break;
    }
    if (wsse_refused) {
      wsse = false;
      wsse_refused_ = true;  // remembered: this camera wants Digest alone
      envelope = make_envelope(false);
      log(LogLevel::kInfo, op + ": WS-Security refused; trying HTTP Digest alone");
    }
    digest = true;
    log(LogLevel::kDebug, op + ": answering an HTTP Digest challenge (" +
                              std::string(soap::to_string(challenge_->algorithm)) + ")");
    r = send(url, "POST", envelope, content_type, deadline, true);
  }
  if (!r.ok()) {
    Status s = from_transport(r, op);
    log(LogLevel::kWarning, s.message);
    return s;
  }
  const int http = r.response.status;
  out = soap::parse_envelope(r.response.body);
  Status s;
  s.http_status = http;
  if (out.kind == soap::SoapKind::kFault) {
    s.fault_code = out.fault.code;
    s.fault_subcode = out.fault.subcode;
    const bool auth = is_auth_fault(out.fault) || http == 401;
    s.code = auth ? StatusCode::kAuthFailed : StatusCode::kSoapFault;
    s.message = op + ": SOAP fault " + out.fault.code +
                (out.fault.subcode.empty() ? "" : "/" + out.fault.subcode) +
                (out.fault.reason.empty() ? "" : ": " + out.fault.reason);
    if (auth) {
      s.message += std::string(" (credentials rejected, ") +
                   (digest ? "http-digest"
                    : wsse ? "ws-security"
                           : "none sent") +
                   ")";
    }
    if (!refused.empty()) s.message += "; " + refused;
  } else if (http == 401) {
    s.code = StatusCode::kAuthFailed;
    s.message = op + ": HTTP 401 " +
                (digest && refused.empty() ? "after answering the Digest challenge"
                                           : "and no Digest challenge we can answer") +
                (refused.empty() ? "" : " (" + refused + ")");
  } else if (http < 200 || http > 299) {
    s.code = StatusCode::kHttpError;
    s.message =
        op + ": HTTP " + std::to_string(http) +
        (out.kind == soap::SoapKind::kNotSoap ? " with " + describe_body(r.response.body) : "");
  } else if (out.kind == soap::SoapKind::kNotSoap) {
    s.code = StatusCode::kBadResponse;
    s.message = op + ": HTTP " + std::to_string(http) + " with " + describe_body(r.response.body) +
                " (" + out.error + ")";
  } else {
    if (authenticate && have_credentials) {
      const AuthMode now = digest ? AuthMode::kDigest : AuthMode::kWsse;
      if (now != mode_) {
        log(LogLevel::kInfo, std::string("authenticated with ") + to_string(now) +
                                 (digest ? " (" + digest_in_use() + ")" : std::string()));
      }
      mode_ = now;
    }
    return Status::Ok();
  }
  log(LogLevel::kWarning, s.message);
  return s;
}

Status SoapClient::get(const Url& url, HttpResponse& out, drivers::Deadline deadline) {
  HttpResult r = send(url, "GET", "", "", deadline, challenge_.has_value());
  std::string refused;
  for (int round = 0; round < 2 && r.ok() && r.response.status == 401 && !username_.empty();
       ++round) {
    std::string why;
    if (!take_challenge(r.response, why)) {
      refused = std::move(why);
      break;
    }
    r = send(url, "GET", "", "", deadline, true);
  }
  if (!r.ok()) {
    Status s = from_transport(r, "snapshot GET");
    log(LogLevel::kWarning, s.message);
    return s;
  }
  out = std::move(r.response);
  if (out.status == 401) {
    Status s = make(StatusCode::kAuthFailed,
                    "snapshot GET: HTTP 401" + (refused.empty() ? "" : " (" + refused + ")"), 401);
    log(LogLevel::kWarning, s.message);
    return s;
  }
  if (out.status < 200 || out.status > 299) {
    Status s = make(StatusCode::kHttpError, "snapshot GET: HTTP " + std::to_string(out.status),
                    out.status);
    log(LogLevel::kWarning, s.message);
    return s;
  }
  Status s;
  s.http_status = out.status;
  return s;
}

}  // namespace ptzcov::onvif
