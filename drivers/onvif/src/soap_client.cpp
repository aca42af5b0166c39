// SoapClient: the only place that knows how ONVIF authentication and error shapes look on the wire.
#include "ptzcov/onvif/soap_client.hpp"

#include "ptzcov/http/auth_client.hpp"
#include "ptzcov/soap/wsse.hpp"

namespace ptzcov::onvif {
using drivers::Status;
using drivers::StatusCode;

namespace {

bool is_auth_fault(const soap::SoapFault& f) {
  const std::string_view sub = soap::local_part(f.subcode);
  return sub == "NotAuthorized" || sub == "FailedAuthentication" || sub == "InvalidSecurity" ||
         sub == "InvalidSecurityToken" || sub == "FailedCheck";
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

SoapClient::SoapClient(std::string username, std::string password, LogSink log, HttpLimits limits,
                       AuthPreference preference, DigestRequirement digest)
    : username_(std::move(username)),
      password_(std::move(password)),
      log_(std::move(log)),
      http_(limits),
      preference_(preference),
      digest_(digest) {}

std::string SoapClient::digest_in_use() const {
  return digest_.in_use();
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
  if (use_digest && digest_.ready()) {
    req.headers.emplace_back("Authorization",
                             digest_.authorization(username_, password_, method, url.target));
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
      have_credentials && digest_.ready() && (mode_ == AuthMode::kDigest || !authenticate);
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
    if (!digest_.take(r.response, why)) {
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
    log(LogLevel::kDebug, op + ": answering an HTTP Digest challenge (" + digest_.in_use() + ")");
    r = send(url, "POST", envelope, content_type, deadline, true);
  }
  if (!r.ok()) {
    Status s = http::transport_status(r, op);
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
        (out.kind == soap::SoapKind::kNotSoap ? " with " + http::describe_body(r.response.body)
                                              : "");
  } else if (out.kind == soap::SoapKind::kNotSoap) {
    s.code = StatusCode::kBadResponse;
    s.message = op + ": HTTP " + std::to_string(http) + " with " +
                http::describe_body(r.response.body) + " (" + out.error + ")";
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
  HttpResult r = send(url, "GET", "", "", deadline, digest_.ready());
  std::string refused;
  for (int round = 0; round < 2 && r.ok() && r.response.status == 401 && !username_.empty();
       ++round) {
    std::string why;
    if (!digest_.take(r.response, why)) {
      refused = std::move(why);
      break;
    }
    r = send(url, "GET", "", "", deadline, true);
  }
  if (!r.ok()) {
    Status s = http::transport_status(r, "snapshot GET");
    log(LogLevel::kWarning, s.message);
    return s;
  }
  out = std::move(r.response);
  if (out.status == 401) {
    Status s = Status::Failure(
        StatusCode::kAuthFailed,
        "snapshot GET: HTTP 401" + (refused.empty() ? "" : " (" + refused + ")"), 401);
    log(LogLevel::kWarning, s.message);
    return s;
  }
  if (out.status < 200 || out.status > 299) {
    Status s = Status::Failure(StatusCode::kHttpError,
                               "snapshot GET: HTTP " + std::to_string(out.status), out.status);
    log(LogLevel::kWarning, s.message);
    return s;
  }
  Status s;
  s.http_status = out.status;
  return s;
}

}  // namespace ptzcov::onvif
