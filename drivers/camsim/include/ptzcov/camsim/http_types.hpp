// Plain HTTP request/response values, so the ONVIF logic stays free of Beast.
#pragma once

#include <chrono>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ptzcov::camsim {

struct HttpRequest {
  std::string method;  // "GET", "POST", ...
  std::string target;  // path and query, as sent
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;

  // First header of that name (case-insensitive), or nullptr.
  const std::string* header(std::string_view name) const;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/soap+xml; charset=utf-8";
  std::vector<std::pair<std::string, std::string>> headers;  // extra, e.g. WWW-Authenticate
  std::string body;
};

// What the server should do with a response: send it (maybe late) or never answer.
struct Delivery {
  HttpResponse response;
  std::chrono::milliseconds delay{0};
  bool silent = false;
};

}  // namespace ptzcov::camsim
