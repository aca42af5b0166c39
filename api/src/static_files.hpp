// Static files: the dashboard under web_root for every non-/api path, with path traversal
// refused (decoded "..", backslashes, NUL, absolute paths) and the resolved file checked to lie
// inside the root.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "message.hpp"

namespace ptzcov::api {

// GET of `raw_path` (still percent-encoded, without the query): 200 with the file, 301 to add
// the '/' of a directory, 400 "invalid_path" for traversal attempts, 404 otherwise (also when
// web_root is empty or missing).
Response serve_static(const std::string& web_root, std::string_view raw_path);

std::string_view content_type_for(const std::filesystem::path& file) noexcept;

}  // namespace ptzcov::api
