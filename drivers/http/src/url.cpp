// URL parsing for service and snapshot addresses.
#include "ptzcov/http/url.hpp"

#include <charconv>

#include "ptzcov/soap/xml.hpp"

namespace ptzcov::http {

std::string Url::to_string() const {
  const bool v6 = host.find(':') != std::string::npos;
  std::string out = scheme + "://" + (v6 ? "[" + host + "]" : host);
  if (port != 80) out += ":" + std::to_string(port);
  return out + target;
}

std::optional<Url> parse_url(std::string_view text, std::string& error) {
  text = soap::trim(text);
  const auto sep = text.find("://");
  if (sep == std::string_view::npos) {
    error = "URL '" + std::string(text) + "' has no scheme";
    return std::nullopt;
  }
  Url u;
  u.scheme = std::string(text.substr(0, sep));
  if (!soap::iequals(u.scheme, "http")) {
    error = "URL scheme '" + u.scheme + "' is not supported (only http)";
    return std::nullopt;
  }
  u.scheme = "http";
  std::string_view rest = text.substr(sep + 3);
  const auto path_at = rest.find_first_of("/?#");
  std::string_view authority = rest.substr(0, path_at);
  std::string_view target = path_at == std::string_view::npos ? "" : rest.substr(path_at);
  if (const auto at = authority.rfind('@'); at != std::string_view::npos) {
    authority.remove_prefix(at + 1);  // userinfo is never used for auth; drop it
  }
  std::string_view port_text;
  if (!authority.empty() && authority.front() == '[') {
    const auto close = authority.find(']');
    if (close == std::string_view::npos) {
      error = "URL has an unterminated IPv6 address";
      return std::nullopt;
    }
    u.host = std::string(authority.substr(1, close - 1));
    const std::string_view after = authority.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') {
        error = "URL has junk after the IPv6 address";
        return std::nullopt;
      }
      port_text = after.substr(1);
    }
  } else {
    const auto colon = authority.rfind(':');
    u.host = std::string(authority.substr(0, colon));
    if (colon != std::string_view::npos) port_text = authority.substr(colon + 1);
  }
  if (u.host.empty()) {
    error = "URL '" + std::string(text) + "' has no host";
    return std::nullopt;
  }
  if (!port_text.empty()) {
    unsigned value = 0;
    const auto [p, ec] =
        std::from_chars(port_text.data(), port_text.data() + port_text.size(), value);
    if (ec != std::errc() || p != port_text.data() + port_text.size() || value == 0 ||
        value > 65535) {
      error = "URL port '" + std::string(port_text) + "' is not a number in 1..65535";
      return std::nullopt;
    }
    u.port = static_cast<std::uint16_t>(value);
  }
  if (const auto hash = target.find('#'); hash != std::string_view::npos) {
    target = target.substr(0, hash);
  }
  u.target = target.empty() ? "/" : std::string(target);
  if (u.target.front() == '?') u.target = "/" + u.target;
  return u;
}

Url rebase(const Url& advertised, const Url& configured) {
  Url out = configured;
  out.target = advertised.target;
  return out;
}

}  // namespace ptzcov::http
