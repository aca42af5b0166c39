// TokenStore: the API's bearer tokens, kept only as SHA-256 hashes, each with a role.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ptzcov::daemon {

// Ordered: a role may do everything the roles below it may.
enum class Role { kViewer = 0, kOperator = 1, kAdmin = 2 };

const char* to_string(Role role) noexcept;
std::optional<Role> role_from_string(std::string_view name) noexcept;

class TokenStore {
 public:
  struct Entry {
    Role role;
    std::string sha256_hex;  // of the token's bytes
  };

  // Adds a token (hashed at once; the plain text is not kept). Tokens are 16..256 printable
  // ASCII characters without spaces; throws std::invalid_argument otherwise.
  void add(Role role, std::string_view token);

  // Lines "ROLE TOKEN"; blank lines and lines starting with '#' are skipped. Throws
  // std::invalid_argument naming the line on anything else.
  void add_from_text(std::string_view text, std::string_view source_name);

  // The role of a presented token, or nothing. Compares the hash against every entry in
  // constant time so that timing reveals neither which entry matched nor how much of it.
  std::optional<Role> authenticate(std::string_view token) const;

  bool empty() const noexcept { return entries_.empty(); }
  const std::vector<Entry>& entries() const noexcept { return entries_; }

 private:
  std::vector<Entry> entries_;
};

}  // namespace ptzcov::daemon
