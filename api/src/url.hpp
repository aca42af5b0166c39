// Request-target helpers: path/query split and RFC 3986 percent-decoding ('+' stays '+': query
// values are not form-encoded here, so a token holding '+' survives).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ptzcov::api {

struct Target {
  std::string_view path;   // before '?'
  std::string_view query;  // after '?', without '#fragment'
};
Target split_target(std::string_view target) noexcept;

// Nothing when a '%' is not followed by two hex digits.
std::optional<std::string> percent_decode(std::string_view s);

// The decoded value of the first `name=` in the query; nothing when absent or badly encoded.
std::optional<std::string> query_param(std::string_view query, std::string_view name);

// "/a/b/c" -> {"a", "b", "c"}; empty segments (from "//" or a trailing '/') are kept.
std::vector<std::string_view> split_path(std::string_view path);

}  // namespace ptzcov::api
