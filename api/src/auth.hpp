// Authorization: bearer tokens (checked by the Service, which keeps only their hashes) against
// the role a route needs, and the 401/403 refusals; the WebSocket's token carriers.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "message.hpp"
#include "ptzcov/daemon/tokens.hpp"

namespace ptzcov::daemon {
class Service;
}

namespace ptzcov::api {

// The subprotocol ptzcovd speaks on /api/v1/stream; echoed when the client offers it.
inline constexpr std::string_view kStreamProtocol = "ptzcov.v1";
// A Sec-WebSocket-Protocol entry "bearer.TOKEN" carries the token from a browser.
inline constexpr std::string_view kBearerProtocolPrefix = "bearer.";

// The token of "Authorization: Bearer TOKEN" (scheme case-insensitive); nothing otherwise.
std::optional<std::string> bearer_token(std::string_view authorization);

// Nothing when `token` may use a route needing `required`, else the refusal: 401 (with
// WWW-Authenticate) when no tokens are configured at all, the token is missing or unknown;
// 403 when its role is too low.
std::optional<Response> authorize(const daemon::Service& service,
                                  const std::optional<std::string>& token, daemon::Role required);

// For a request whose body has not been read yet: the refusal authorize() gives when the route
// of `method` and `target` needs a role the token of `authorization` lacks (its route label
// set), so that the body need not be read at all; nothing when the route is unknown, needs no
// token, or the token may use it (the router then decides as usual).
std::optional<Response> refuse_before_body(const daemon::Service& service, std::string_view method,
                                           std::string_view target, std::string_view authorization);

struct StreamCredentials {
  std::optional<std::string> token;
  std::string protocol;  // what to answer in Sec-WebSocket-Protocol; empty: send none
};
// In order of precedence: a "bearer.TOKEN" subprotocol entry, the "token" query parameter, an
// Authorization header. The answered protocol is kStreamProtocol when offered, else the bearer
// entry itself (a browser fails the handshake unless one offered entry is echoed).
StreamCredentials stream_credentials(std::string_view protocols, std::string_view query,
                                     std::string_view authorization);

}  // namespace ptzcov::api
