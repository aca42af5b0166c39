// A tiny HTTP/1.1 server on 127.0.0.1 (ephemeral port) for driver tests, scripted per request.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace ptzcov::test {

struct ServerRequest {
  std::string method;
  std::string target;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  std::string soap_op;  // local name of the SOAP Body's first element, "" if none
  std::string header(const std::string& name) const;
};

struct ServerReply {
  enum class Kind { kHttp, kStall, kRaw, kClose };
  Kind kind = Kind::kHttp;
  int status = 200;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;  // for kRaw: the exact bytes written before closing
  static ServerReply soap(std::string body, int status = 200);
  static ServerReply stall() { return {Kind::kStall, 0, {}, {}}; }
  static ServerReply raw(std::string bytes) { return {Kind::kRaw, 0, {}, std::move(bytes)}; }
};

using ServerHandler = std::function<ServerReply(const ServerRequest&)>;

class TestServer {
 public:
  explicit TestServer(ServerHandler handler);
  ~TestServer();
  std::uint16_t port() const;
  std::string url(const std::string& path = "/onvif/device_service") const;
  // Requests seen so far (copies; thread-safe).
  std::vector<ServerRequest> requests() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptzcov::test
