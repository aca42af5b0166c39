// AuthClient: plain HTTP requests to one camera (the vendor CGI/REST drivers), answering its
// Digest (or allowed Basic) challenge, with every failure mapped to a drivers::Status.
#pragma once

#include <string>
#include <string_view>

#include "ptzcov/drivers/ptz_camera.hpp"
#include "ptzcov/http/digest_session.hpp"
#include "ptzcov/http/http_client.hpp"
#include "ptzcov/http/log.hpp"
#include "ptzcov/http/url.hpp"

namespace ptzcov::http {

struct AuthOptions {
  std::string username;  // empty: no credentials are ever sent
  std::string password;
  DigestRequirement digest = DigestRequirement::kAny;
  BasicPolicy basic = BasicPolicy::kRefuse;
};

class AuthClient {
 public:
  AuthClient(AuthOptions options, LogSink log, HttpLimits limits = {});

  // Sends one request; a 401 with a challenge is answered (twice at most, for a stale nonce).
  // kOk needs a 2xx; `out` holds the response whatever the status. `what` names the operation
  // in messages ("param.cgi", "PTZ status").
  drivers::Status send(std::string_view what, const Url& url, const std::string& method,
                       const std::string& body, std::string_view content_type, HttpResponse& out,
                       drivers::Deadline deadline);
  drivers::Status get(std::string_view what, const Url& url, HttpResponse& out,
                      drivers::Deadline deadline) {
    return send(what, url, "GET", "", "", out, deadline);
  }

  std::string auth_in_use() const { return session_.in_use(); }
  void log(LogLevel level, std::string_view message) const;

 private:
  HttpResult attempt(const Url& url, const std::string& method, const std::string& body,
                     std::string_view content_type, drivers::Deadline deadline);

  AuthOptions options_;
  LogSink log_;
  HttpClient http_;
  DigestSession session_;
};

// A transport failure as a Status: timeout, unreachable, or a bad response (not HTTP, too big).
drivers::Status transport_status(const HttpResult& r, std::string_view what);
// "an empty body", "an HTML page", "a body of N bytes": what came instead of the expected one.
std::string describe_body(std::string_view body);

}  // namespace ptzcov::http
