#include "ptzcov/daemon/tokens.hpp"

#include <stdexcept>

#include "ptzcov/soap/crypto.hpp"

namespace ptzcov::daemon {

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

void TokenStore::add(Role role, std::string_view token) {
  if (token.size() < 16 || token.size() > 256) {
    throw std::invalid_argument("a token must be 16 to 256 characters long");
  }
  for (char c : token) {
    if (c <= ' ' || c > '~') {
      throw std::invalid_argument("a token must be printable ASCII without spaces");
    }
  }
  entries_.push_back({role, soap::to_hex(soap::sha256(token))});
}

void TokenStore::add_from_text(std::string_view text, std::string_view source_name) {
  int line_no = 0;
  while (!text.empty()) {
    const auto eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
      line.remove_suffix(1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = std::string(source_name) + ":" + std::to_string(line_no);
    const auto space = line.find_first_of(" \t");
    if (space == std::string_view::npos) {
      throw std::invalid_argument(where + ": expected \"ROLE TOKEN\"");
    }
    const auto role = role_from_string(line.substr(0, space));
    if (!role) {
      throw std::invalid_argument(where + ": unknown role \"" + std::string(line.substr(0, space)) +
                                  "\" (viewer, operator or admin)");
    }
    std::string_view token = line.substr(space);
    while (!token.empty() && (token.front() == ' ' || token.front() == '\t'))
      token.remove_prefix(1);
    try {
      add(*role, token);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
  }
}

std::optional<Role> TokenStore::authenticate(std::string_view token) const {
  const std::string presented = soap::to_hex(soap::sha256(token));
  std::optional<Role> found;
  for (const auto& e : entries_) {
    // Every entry is compared, match or not; the highest matching role wins.
    const bool match = soap::constant_time_equals(presented, e.sha256_hex);
    if (match && (!found || static_cast<int>(e.role) > static_cast<int>(*found))) found = e.role;
  }
  return found;
}

}  // namespace ptzcov::daemon
