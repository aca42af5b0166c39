// TokenStore: the API's bearer tokens, kept only as SHA-256 hashes, each with a role; and the
// token file's line format, shared by the daemon (which reads it) and `ptzcov token` (which
// writes it).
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

// The lowercase hex SHA-256 of a token's bytes: what a token file and a TokenStore keep.
std::string token_hash_hex(std::string_view token);

// A token's short name for list and revoke: 1 to 64 characters of [A-Za-z0-9_.-].
bool valid_token_id(std::string_view id) noexcept;

// One entry of a token file. A line is "ROLE sha256:<64 lowercase hex> [ID]" (the hash of the
// token's bytes), or the old "ROLE TOKEN" (the plain token, at rest in the file: `plain`). A
// line without an ID is known by the first 12 hex digits of its hash (default_token_id).
struct TokenLine {
  Role role = Role::kViewer;
  std::string sha256_hex;
  std::string id;
  bool plain = false;
};

std::string default_token_id(std::string_view sha256_hex);

// One line of a token file (surrounding blanks ignored): nothing for a blank or '#' line, else
// the entry; throws std::invalid_argument "WHERE: reason" (WHERE e.g. "/etc/ptzcov/tokens:3").
std::optional<TokenLine> parse_token_line(std::string_view line, const std::string& where);

// The hash line `ptzcov token new` appends (no newline): "ROLE sha256:HEX ID".
std::string format_token_line(Role role, std::string_view sha256_hex, std::string_view id);

class TokenStore {
 public:
  struct Entry {
    Role role;
    std::string sha256_hex;  // of the token's bytes
    std::string id;          // empty for tokens added by add()
    bool plain = false;      // read from a "ROLE TOKEN" line: the plain token was at rest
  };

  // Adds a token (hashed at once; the plain text is not kept). Tokens are 16..256 printable
  // ASCII characters without spaces; throws std::invalid_argument otherwise.
  void add(Role role, std::string_view token);

  // Token file lines (parse_token_line); throws std::invalid_argument naming the line.
  void add_from_text(std::string_view text, std::string_view source_name);

  // The role of a presented token, or nothing. Compares the hash against every entry in
  // constant time so that timing reveals neither which entry matched nor how much of it.
  std::optional<Role> authenticate(std::string_view token) const;

  bool empty() const noexcept { return entries_.empty(); }
  const std::vector<Entry>& entries() const noexcept { return entries_; }
  // How many entries came from plain "ROLE TOKEN" lines (the daemon warns about them).
  std::size_t plain_count() const noexcept;

 private:
  std::vector<Entry> entries_;
};

}  // namespace ptzcov::daemon
