#include "auth.hpp"

#include <strings.h>

#include "errors.hpp"
#include "ptzcov/api/routes.hpp"
#include "ptzcov/daemon/service.hpp"
#include "url.hpp"

namespace ptzcov::api {

namespace {

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

Response unauthorized(std::string_view message, bool invalid_token) {
  Response r = error_response(401, "unauthorized", message);
  r.headers.emplace_back("WWW-Authenticate",
                         invalid_token ? R"(Bearer realm="ptzcovd", error="invalid_token")"
                                       : R"(Bearer realm="ptzcovd")");
  return r;
}

// The router's rule: a {parameter} is one non-empty segment after decoding.
bool matches(std::string_view pattern, const std::vector<std::string_view>& path) {
  const auto segments = split_path(pattern);
  if (segments.size() != path.size()) return false;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto p = segments[i];
    if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
      const auto decoded = percent_decode(path[i]);
      if (!decoded || decoded->empty()) return false;
    } else if (p != path[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::optional<Response> refuse_before_body(const daemon::Service& service, std::string_view method,
                                           std::string_view target,
                                           std::string_view authorization) {
  const auto path = split_path(split_target(target).path);
  for (const auto& route : route_table()) {
    if (route.method != method || !matches(route.path, path)) continue;
    if (!route.role) return std::nullopt;
    auto refusal = authorize(service, bearer_token(authorization), *route.role);
    if (refusal) refusal->route = route.path;
    return refusal;
  }
  return std::nullopt;
}

std::optional<std::string> bearer_token(std::string_view authorization) {
  authorization = trim(authorization);
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.size() <= kScheme.size() ||
      ::strncasecmp(authorization.data(), kScheme.data(), kScheme.size()) != 0) {
    return std::nullopt;
  }
  const std::string_view token = trim(authorization.substr(kScheme.size()));
  if (token.empty()) return std::nullopt;
  return std::string(token);
}

std::optional<Response> authorize(const daemon::Service& service,
                                  const std::optional<std::string>& token, daemon::Role required) {
  if (!service.has_tokens()) {
    return unauthorized(
        "no API tokens are configured; start ptzcovd with --token-file FILE (lines 'ROLE TOKEN')",
        false);
  }
  if (!token)
    return unauthorized("a bearer token is required (Authorization: Bearer TOKEN)", false);
  const auto role = service.authenticate(*token);
  if (!role) return unauthorized("the bearer token is not valid", true);
  if (*role < required) {
    return error_response(403, "forbidden",
                          std::string("this needs the ") + daemon::to_string(required) +
                              " role; the token has " + daemon::to_string(*role));
  }
  return std::nullopt;
}

StreamCredentials stream_credentials(std::string_view protocols, std::string_view query,
                                     std::string_view authorization) {
  StreamCredentials c;
  std::string bearer_entry;
  bool offers_stream_protocol = false;
  while (!protocols.empty()) {
    const auto comma = protocols.find(',');
    const std::string_view entry = trim(protocols.substr(0, comma));
    if (entry == kStreamProtocol) {
      offers_stream_protocol = true;
    } else if (bearer_entry.empty() && entry.size() > kBearerProtocolPrefix.size() &&
               entry.substr(0, kBearerProtocolPrefix.size()) == kBearerProtocolPrefix) {
      bearer_entry = std::string(entry);
    }
    if (comma == std::string_view::npos) break;
    protocols.remove_prefix(comma + 1);
  }
  if (!bearer_entry.empty()) {
    c.token = bearer_entry.substr(kBearerProtocolPrefix.size());
  } else if (auto q = query_param(query, "token"); q && !q->empty()) {
    c.token = std::move(q);
  } else {
    c.token = bearer_token(authorization);
  }
  if (offers_stream_protocol) {
    c.protocol = std::string(kStreamProtocol);
  } else {
    c.protocol = bearer_entry;
  }
  return c;
}

}  // namespace ptzcov::api
