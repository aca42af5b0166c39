#include "ptzcov/drivers/printable.hpp"

#include <cstdio>
#include <utility>
#include <vector>

namespace ptzcov::drivers {
namespace {

// The length of the valid UTF-8 sequence starting at text[i], or 0 when it is not one.
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  std::size_t n = 0;
  unsigned min = 0;
  if (b >= 0xC2 && b <= 0xDF) {
    n = 2, min = 0x80;
  } else if (b >= 0xE0 && b <= 0xEF) {
    n = 3, min = 0x800;
  } else if (b >= 0xF0 && b <= 0xF4) {
    n = 4, min = 0x10000;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  unsigned code = b & (0x7Fu >> n);
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3Fu);
  }
  if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return n;
}

// One character of `text` at i, escaped; `used` is how many bytes of text it took.
std::string escaped_at(std::string_view text, std::size_t i, std::size_t& used) {
  const unsigned char c = static_cast<unsigned char>(text[i]);
  used = 1;
  if (c == '\n') return "\\n";
  if (c == '\t') return "\\t";
  if (c == '\r') return "\\r";
  if (c >= 0x20 && c < 0x7F) return std::string(1, static_cast<char>(c));
  if (c >= 0x80) {
    if (const std::size_t n = utf8_length(text, i); n > 0) {
      used = n;
      return std::string(text.substr(i, n));
    }
  }
  char hex[5];
  std::snprintf(hex, sizeof hex, "\\x%02X", c);
  return hex;
}

}  // namespace

std::string printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  std::vector<std::pair<std::size_t, std::size_t>> starts;  // each character: (in out, in text)
  std::size_t i = 0;
  while (i < text.size() && out.size() <= max_bytes) {
    std::size_t used = 0;
    const std::string piece = escaped_at(text, i, used);
    starts.emplace_back(out.size(), i);
    out += piece;
    i += used;
  }
  if (i == text.size() && out.size() <= max_bytes) return out;
  // Too long: cut at the last character boundary that leaves room for the tail.
  for (std::size_t k = starts.size(); k-- > 0;) {
    const auto [at, from] = starts[k];
    const std::string tail = "... (" + std::to_string(text.size() - from) + " more bytes)";
    if (at + tail.size() <= max_bytes) {
      out.resize(at);
      return out + tail;
    }
  }
  return {};  // no room even for the tail
}

}  // namespace ptzcov::drivers
