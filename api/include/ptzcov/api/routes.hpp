// The API's route table (every method and path template the router answers, with the role it
// requires) and the OpenAPI document that describes it; a test holds the two to each other.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ptzcov/daemon/tokens.hpp"

namespace ptzcov::api {

inline constexpr std::string_view kApiPrefix = "/api/v1";

struct RouteInfo {
  std::string method;                // "GET", "PUT", "POST", "DELETE"
  std::string path;                  // full template, e.g. "/api/v1/cameras/{id}"
  std::optional<daemon::Role> role;  // nothing: no token needed
  bool json_body = false;            // takes an application/json request body
};

const std::vector<RouteInfo>& route_table();

// api/openapi.json, embedded at build time.
std::string_view openapi_document() noexcept;

}  // namespace ptzcov::api
