#include "ptzcov/daemon/tokens.hpp"

#include <algorithm>
#include <stdexcept>

#include "ptzcov/soap/crypto.hpp"

namespace ptzcov::daemon {
namespace {

constexpr std::string_view kHashPrefix = "sha256:";

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  return s;
}

// The next blank-separated word of `rest`, taken off it.
std::string_view next_word(std::string_view& rest) {
  rest = trim(rest);
  std::size_t n = 0;
  while (n < rest.size() && !is_blank(rest[n])) ++n;
  const std::string_view word = rest.substr(0, n);
  rest.remove_prefix(n);
  return word;
}

void check_plain_token(std::string_view token) {
  if (token.size() < 16 || token.size() > 256) {
    throw std::invalid_argument("a token must be 16 to 256 characters long");
  }
  for (char c : token) {
    if (c <= ' ' || c > '~') {
      throw std::invalid_argument("a token must be printable ASCII without spaces");
    }
  }
}

bool is_lower_hex(std::string_view s) {
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

}  // namespace

const char* to_string(Role role) noexcept {
  switch (role) {
    case Role::kViewer:
      return "viewer";
    case Role::kOperator:
      return "operator";
    case Role::kAdmin:
      return "admin";
  }
  return "viewer";
}

std::optional<Role> role_from_string(std::string_view name) noexcept {
  if (name == "viewer") return Role::kViewer;
  if (name == "operator") return Role::kOperator;
  if (name == "admin") return Role::kAdmin;
  return std::nullopt;
}

std::string token_hash_hex(std::string_view token) {
  return soap::to_hex(soap::sha256(token));
}

bool valid_token_id(std::string_view id) noexcept {
  return !id.empty() && id.size() <= 64 &&
         id.find_first_not_of(
             "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") ==
             std::string_view::npos;
}

std::string default_token_id(std::string_view sha256_hex) {
  return std::string(sha256_hex.substr(0, 12));
}

std::optional<TokenLine> parse_token_line(std::string_view line, const std::string& where) {
  std::string_view rest = trim(line);
  if (rest.empty() || rest.front() == '#') return std::nullopt;
  const std::string_view role_word = next_word(rest);
  const std::string_view secret = next_word(rest);
  const std::string_view id = next_word(rest);
  if (secret.empty()) {
    throw std::invalid_argument(where + ": expected \"ROLE sha256:HASH [ID]\" or \"ROLE TOKEN\"");
  }
  const auto role = role_from_string(role_word);
  if (!role) {
    throw std::invalid_argument(where + ": unknown role \"" + std::string(role_word) +
                                "\" (viewer, operator or admin)");
  }
  if (!next_word(rest).empty()) {
    throw std::invalid_argument(where + ": unexpected text after the ID");
  }
  TokenLine entry;
  entry.role = *role;
  if (secret.substr(0, kHashPrefix.size()) == kHashPrefix) {
    const std::string_view hex = secret.substr(kHashPrefix.size());
    if (hex.size() != 64 || !is_lower_hex(hex)) {
      throw std::invalid_argument(where + ": the hash must be sha256: and 64 lowercase hex digits");
    }
    entry.sha256_hex = std::string(hex);
  } else {
    // The old form: the token itself; it may not be followed by an ID.
    if (!id.empty()) {
      throw std::invalid_argument(where + ": a plain token line is \"ROLE TOKEN\" (no ID)");
    }
    try {
      check_plain_token(secret);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    entry.sha256_hex = token_hash_hex(secret);
    entry.plain = true;
  }
  if (!id.empty() && !valid_token_id(id)) {
    throw std::invalid_argument(where + ": the ID \"" + std::string(id) +
                                "\" must be 1-64 characters of [A-Za-z0-9_.-]");
  }
  entry.id = id.empty() ? default_token_id(entry.sha256_hex) : std::string(id);
  return entry;
}

std::string format_token_line(Role role, std::string_view sha256_hex, std::string_view id) {
  return std::string(to_string(role)) + " " + std::string(kHashPrefix) + std::string(sha256_hex) +
         " " + std::string(id);
}

void TokenStore::add(Role role, std::string_view token) {
  check_plain_token(token);
  entries_.push_back({role, token_hash_hex(token), {}, false});
}

void TokenStore::add_from_text(std::string_view text, std::string_view source_name) {
  int line_no = 0;
  while (!text.empty()) {
    const auto eol = text.find('\n');
    const std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    ++line_no;
    const auto entry =
        parse_token_line(line, std::string(source_name) + ":" + std::to_string(line_no));
    if (entry) entries_.push_back({entry->role, entry->sha256_hex, entry->id, entry->plain});
  }
}

std::optional<Role> TokenStore::authenticate(std::string_view token) const {
  const std::string presented = token_hash_hex(token);
  std::optional<Role> found;
  for (const auto& e : entries_) {
    // Every entry is compared, match or not; the highest matching role wins.
    const bool match = soap::constant_time_equals(presented, e.sha256_hex);
    if (match && (!found || static_cast<int>(e.role) > static_cast<int>(*found))) found = e.role;
  }
  return found;
}

std::size_t TokenStore::plain_count() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(entries_.begin(), entries_.end(), [](const Entry& e) { return e.plain; }));
}

}  // namespace ptzcov::daemon
