// Loopback clients for the API tests, on Boost.Beast (compiled once, here): one-shot and
// keep-alive HTTP, raw bytes, and a WebSocket client whose reads have deadlines.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptzcov::api_test {

using namespace std::chrono_literals;
using Headers = std::vector<std::pair<std::string, std::string>>;

struct HttpReply {
  int status = 0;
  Headers headers;
  std::string body;
  // The first header of that name (case-insensitive), or nullptr.
  const std::string* header(std::string_view name) const;
  nlohmann::json json() const;  // throws when the body is not JSON
};

// Parses the first response in `raw` (status line, headers, Content-Length body).
std::optional<HttpReply> parse_reply(std::string_view raw);

// A keep-alive connection to 127.0.0.1:port. Every call has a deadline; network failures throw
// std::runtime_error.
class Connection {
 public:
  explicit Connection(unsigned short port, std::chrono::milliseconds timeout = 10s);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  HttpReply request(const std::string& method, const std::string& target,
                    const std::string& body = {}, const Headers& headers = {},
                    std::chrono::milliseconds timeout = 20s);
  void send_raw(std::string_view bytes);
  // Reads whatever arrives until the peer closes (true) or `timeout` passes (false).
  bool closed_within(std::chrono::milliseconds timeout, std::string* received = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One request on a fresh connection.
HttpReply request(unsigned short port, const std::string& method, const std::string& target,
                  const std::string& body = {}, const Headers& headers = {},
                  std::chrono::milliseconds timeout = 20s);

// Sends raw bytes on a fresh connection and returns what comes back before EOF or `timeout`.
std::string raw_exchange(unsigned short port, std::string_view bytes,
                         std::chrono::milliseconds timeout = 10s);

class WsClient {
 public:
  struct Options {
    std::string target = "/api/v1/stream";
    std::vector<std::string> protocols;  // Sec-WebSocket-Protocol entries
    Headers headers;
    int receive_buffer_bytes = 0;  // SO_RCVBUF set before connecting (a stalled client); 0: default
  };
  WsClient(unsigned short port, Options options, std::chrono::milliseconds timeout = 10s);
  ~WsClient();
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  bool open() const noexcept;
  int refused_status() const noexcept;  // the HTTP status of a refused handshake, else 0
  const std::string& accepted_protocol() const noexcept;
  const std::string& error() const noexcept;

  // The next message; nothing on timeout (the read stays pending for the next call) or when the
  // connection has ended (then ended() is true).
  std::optional<std::string> read(std::chrono::milliseconds timeout);
  bool ended() const noexcept;
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptzcov::api_test
