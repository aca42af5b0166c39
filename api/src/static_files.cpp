#include "static_files.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <iterator>
#include <system_error>
#include <utility>

#include "errors.hpp"
#include "url.hpp"

namespace ptzcov::api {

namespace fs = std::filesystem;

namespace {

// Larger files are not dashboard assets; refusing them keeps one request's memory bounded.
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{64} << 20;

Response not_found() {
  Response r = error_response(404, "not_found", "no such file");
  r.route = "static";
  return r;
}

Response invalid_path(std::string_view why) {
  Response r = error_response(400, "invalid_path", why);
  r.route = "static";
  return r;
}

// Whether `path` lies inside `root` (both canonical): a component-wise prefix, so that
// "/srv/web-other" is not taken for being inside "/srv/web".
bool inside(const fs::path& root, const fs::path& path) {
  auto r = root.begin();
  auto p = path.begin();
  for (; r != root.end(); ++r, ++p) {
    if (r->empty() && std::next(r) == root.end()) break;  // a trailing separator
    if (p == path.end() || *r != *p) return false;
  }
  return true;
}

}  // namespace

std::string_view content_type_for(const fs::path& file) noexcept {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 18> kTypes{{
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/vnd.microsoft.icon"},
      {".webp", "image/webp"},
      {".woff2", "font/woff2"},
      {".woff", "font/woff"},
      {".txt", "text/plain; charset=utf-8"},
      {".wasm", "application/wasm"},
  }};
  const std::string ext = file.extension().string();
  for (const auto& [e, type] : kTypes) {
    if (e.size() == ext.size() && std::equal(e.begin(), e.end(), ext.begin(), [](char a, char b) {
          return a == (b >= 'A' && b <= 'Z' ? static_cast<char>(b - 'A' + 'a') : b);
        })) {
      return type;
    }
  }
  return "application/octet-stream";
}

Response serve_static(const std::string& web_root, std::string_view raw_path) {
  if (web_root.empty()) return not_found();
  const auto decoded = percent_decode(raw_path);
  if (!decoded) return invalid_path("bad percent-encoding in the path");
  const std::string& path = *decoded;
  if (path.empty() || path.front() != '/') return invalid_path("the path must be absolute");
  if (path.find('\0') != std::string::npos) return invalid_path("NUL in the path");
  if (path.find('\\') != std::string::npos) return invalid_path("backslash in the path");
  std::string rel = path.substr(1);
  if (!rel.empty() && rel.front() == '/') return invalid_path("'//' at the start of the path");
  for (const auto segment : split_path(path)) {
    if (segment == ".." || segment == ".") return invalid_path("'.' or '..' in the path");
  }
  if (rel.empty() || rel.back() == '/') rel += "index.html";

  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::path(web_root), ec);
  if (ec || !fs::is_directory(root, ec)) return not_found();
  const fs::path file = fs::weakly_canonical(root / rel, ec);
  // Symbolic links may lead out of the root: the resolved path decides, not the request.
  if (ec || !inside(root, file)) return not_found();
  if (fs::is_directory(file, ec)) {
    Response r = text_response(301, "application/json", "");
    r.headers.emplace_back("Location", std::string(raw_path) + "/");
    r.route = "static";
    return r;
  }
  if (!fs::is_regular_file(file, ec)) return not_found();
  const auto size = fs::file_size(file, ec);
  if (ec || size > kMaxFileBytes) return not_found();
  std::ifstream in(file, std::ios::binary);
  std::string content(static_cast<std::size_t>(size), '\0');
  if (!in.read(content.data(), static_cast<std::streamsize>(size))) return not_found();
  Response r = text_response(200, std::string(content_type_for(file)), std::move(content));
  r.headers.emplace_back("Cache-Control", "no-cache");
  r.route = "static";
  return r;
}

}  // namespace ptzcov::api
