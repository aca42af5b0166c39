// A tiny blocking HTTP/1.1 client on POSIX sockets for the camsim tests (127.0.0.1 only).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace camsim_test {

struct Reply {
  int status = 0;
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  std::vector<std::string> all(std::string_view name) const;
  const std::string* header(std::string_view name) const;
};

// One request on a fresh connection (Connection: close). nullopt on connect failure, timeout
// or a malformed reply; `error` says which.
std::optional<Reply> request(int port, std::string_view method, std::string_view target,
                             std::string_view body = {},
                             const std::vector<std::pair<std::string, std::string>>& headers = {},
                             std::chrono::milliseconds timeout = std::chrono::seconds(5),
                             std::string* error = nullptr);

// Sends raw bytes and reads whatever comes back until EOF or timeout.
std::string raw_exchange(int port, std::string_view bytes, std::chrono::milliseconds timeout);

// A base port with `count` consecutive free loopback ports.
int free_port_base(int count);

}  // namespace camsim_test
