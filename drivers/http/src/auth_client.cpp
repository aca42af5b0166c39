// AuthClient: the challenge/response round trips of HTTP authentication over HttpClient.
#include "ptzcov/http/auth_client.hpp"

#include "ptzcov/soap/xml.hpp"

namespace ptzcov::http {
using drivers::Status;
using drivers::StatusCode;

Status transport_status(const HttpResult& r, std::string_view what) {
  const std::string msg = std::string(what) + ": " + r.message;
  switch (r.error) {
    case HttpError::kTimeout:
      return Status::Failure(StatusCode::kTimeout, msg);
    case HttpError::kConnect:
      return Status::Failure(StatusCode::kUnreachable, msg);
    case HttpError::kProtocol:
    case HttpError::kTooLarge:
    case HttpError::kNone:
      break;
  }
  return Status::Failure(StatusCode::kBadResponse, msg);
}

std::string describe_body(std::string_view body) {
  if (soap::trim(body).empty()) return "an empty body";
  const auto head = body.substr(0, 200);
  if (head.find("<html") != std::string_view::npos ||
      head.find("<HTML") != std::string_view::npos ||
      head.find("<!DOCTYPE html") != std::string_view::npos ||
      head.find("<!DOCTYPE HTML") != std::string_view::npos)
    return "an HTML page";
  return "a body of " + std::to_string(body.size()) + " bytes";
}

AuthClient::AuthClient(AuthOptions options, LogSink log, HttpLimits limits)
    : options_(std::move(options)),
      log_(std::move(log)),
      http_(limits),
      session_(options_.digest, options_.basic) {}

void AuthClient::log(LogLevel level, std::string_view message) const {
  if (log_) log_(level, message);
}

HttpResult AuthClient::attempt(const Url& url, const std::string& method, const std::string& body,
                               std::string_view content_type, drivers::Deadline deadline) {
  HttpRequest req;
  req.method = method;
  req.host = url.host;
  req.port = url.port;
  req.target = url.target;
  req.body = body;
  if (!content_type.empty()) req.headers.emplace_back("Content-Type", std::string(content_type));
  if (session_.ready() && !options_.username.empty()) {
    req.headers.emplace_back(
        "Authorization",
        session_.authorization(options_.username, options_.password, method, url.target));
  }
  return http_.send(req, deadline);
}

Status AuthClient::send(std::string_view what, const Url& url, const std::string& method,
                        const std::string& body, std::string_view content_type, HttpResponse& out,
                        drivers::Deadline deadline) {
  HttpResult r = attempt(url, method, body, content_type, deadline);
  std::string refused;  // why a challenge went unanswered, for the error
  bool answered = false;
  for (int round = 0; round < 2 && r.ok() && r.response.status == 401 && !options_.username.empty();
       ++round) {
    std::string why;
    if (!session_.take(r.response, why)) {
      refused = std::move(why);
      break;
    }
    answered = true;
    r = attempt(url, method, body, content_type, deadline);
  }
  if (!r.ok()) {
    Status s = transport_status(r, what);
    log(LogLevel::kWarning, s.message);
    return s;
  }
  out = std::move(r.response);
  Status s;
  s.http_status = out.status;
  if (out.status == 401) {
    s.code = StatusCode::kAuthFailed;
    s.message = std::string(what) + ": HTTP 401 " +
                (!refused.empty() ? "(" + refused + ")"
                 : answered       ? "after answering the " + session_.in_use() +
                                  " challenge: credentials rejected"
                 : options_.username.empty() ? "and no credentials are configured"
                                             : "without a challenge we can answer");
  } else if (out.status < 200 || out.status > 299) {
    s.code = StatusCode::kHttpError;
    s.message = std::string(what) + ": HTTP " + std::to_string(out.status) + " with " +
                describe_body(out.body);
  } else {
    return s;
  }
  log(LogLevel::kWarning, s.message);
  return s;
}

}  // namespace ptzcov::http
