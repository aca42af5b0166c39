// A deadline-bound HTTP/1.1 client: one request at a time on its own io_context.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::http {

using Headers = std::vector<std::pair<std::string, std::string>>;

struct HttpRequest {
  std::string method = "POST";
  std::string host;  // literal address or name; tests and defaults use 127.0.0.1
  std::uint16_t port = 80;
  std::string target = "/";
  Headers headers;  // Host, Content-Length and User-Agent are added
  std::string body;
};

struct HttpResponse {
  int status = 0;
  Headers headers;
  std::string body;
  // All values of a header, case-insensitive name, joined with ", " (RFC 9110 list rule).
  std::string header(std::string_view name) const;
};

enum class HttpError {
  kNone,
  kTimeout,   // deadline passed before a complete response
  kConnect,   // refused, reset, closed before answering, name not resolved
  kProtocol,  // the bytes were not HTTP/1.x
  kTooLarge,  // headers or body above the limits
};

struct HttpResult {
  HttpError error = HttpError::kNone;
  std::string message;  // one line, when error != kNone
  HttpResponse response;
  bool ok() const noexcept { return error == HttpError::kNone; }
};

struct HttpLimits {
  std::size_t max_body = 8u << 20;  // snapshots are the largest thing we fetch
  std::uint32_t max_header = 16u << 10;
};

class HttpClient {
 public:
  explicit HttpClient(HttpLimits limits = {});
  ~HttpClient();
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  // Never blocks past the deadline (plus scheduling noise), never throws.
  HttpResult send(const HttpRequest& request, drivers::Deadline deadline) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptzcov::http
