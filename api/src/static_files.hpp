// Static files: the dashboard under web_root for every non-/api path, with path traversal
// refused (decoded "..", backslashes, NUL, absolute paths) and the resolved file checked to lie
// inside the root.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "message.hpp"

namespace ptzcov::api {

// Sent with every response. The dashboard keeps its bearer token in localStorage, so only the
// daemon's own files may run in its page: no inline script or style, no other origin, no
// plugins, no <base> redirection, and no framing (clickjacking). connect-src 'self' covers the
// stream's ws:/wss: URL of the same host (CSP Level 3). The same in X-Frame-Options for
// browsers without frame-ancestors.
inline constexpr std::string_view kContentSecurityPolicy =
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self'; "
    "connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; "
    "frame-ancestors 'none'";

// GET of `raw_path` (still percent-encoded, without the query): 200 with the file, 301 to add
// the '/' of a directory, 400 "invalid_path" for traversal attempts, 404 otherwise (also when
// web_root is empty or missing).
Response serve_static(const std::string& web_root, std::string_view raw_path);

std::string_view content_type_for(const std::filesystem::path& file) noexcept;

}  // namespace ptzcov::api
