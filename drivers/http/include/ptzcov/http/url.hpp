// Minimal http:// URL handling, including re-basing camera-advertised addresses onto ours.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ptzcov::http {

struct Url {
  std::string scheme = "http";
  std::string host;
  std::uint16_t port = 80;
  std::string target = "/";  // path plus query, always starting with '/'
  std::string to_string() const;
};

// Accepts "http://host[:port][/path][?query]" (IPv6 in brackets). nullopt with a reason on
// anything else (https is refused: no TLS in this driver yet).
std::optional<Url> parse_url(std::string_view text, std::string& error);

// Cameras behind NAT advertise their private address (the Bosch fixture says 192.168.1.201).
// We keep the scheme, host and port we were configured with and take only the path and query.
Url rebase(const Url& advertised, const Url& configured);

}  // namespace ptzcov::http
