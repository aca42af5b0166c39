// TokenStore: roles from a token file, hashes only, and authentication.
#include <gtest/gtest.h>

#include "ptzcov/daemon/tokens.hpp"

namespace ptzcov::daemon {
namespace {

TEST(Tokens, TokenFileGivesRolesAndKeepsOnlyHashes) {
  TokenStore store;
  store.add_from_text(
      "# comment\n\nviewer  view-token-0123456789\r\nadmin\tadmin-token-0123456789\n",
      "tokens.txt");
  EXPECT_EQ(store.authenticate("view-token-0123456789"), Role::kViewer);
  EXPECT_EQ(store.authenticate("admin-token-0123456789"), Role::kAdmin);
  EXPECT_FALSE(store.authenticate("admin-token-012345678").has_value());
  EXPECT_FALSE(store.authenticate("").has_value());
  for (const auto& e : store.entries()) EXPECT_EQ(e.sha256_hex.find("token"), std::string::npos);
  // SHA-256 of "view-token-0123456789", as `printf %s ... | sha256sum` gives it.
  EXPECT_EQ(store.entries()[0].sha256_hex,
            "1598cef30c1a20fefdb43653c8dec1eee06663819ae903725fdc66de49ae69ba");
}

TEST(Tokens, BadLinesNameTheLine) {
  const auto message = [](const std::string& text) {
    try {
      TokenStore().add_from_text(text, "t");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message("viewer\n"), "t:1: expected \"ROLE sha256:HASH [ID]\" or \"ROLE TOKEN\"");
  EXPECT_EQ(message("\nroot abcdefghijklmnopq\n"),
            "t:2: unknown role \"root\" (viewer, operator or admin)");
  EXPECT_EQ(message("admin short\n"), "t:1: a token must be 16 to 256 characters long");
  EXPECT_EQ(message("admin abcdefgh\x01ijklmnopq\n"),
            "t:1: a token must be printable ASCII without spaces");
  EXPECT_EQ(message("admin abcdefghijklmnopq extra\n"),
            "t:1: a plain token line is \"ROLE TOKEN\" (no ID)");
  const std::string hash(64, 'a');
  EXPECT_EQ(message("admin sha256:" + hash.substr(1) + "\n"),
            "t:1: the hash must be sha256: and 64 lowercase hex digits");
  EXPECT_EQ(message("admin sha256:" + std::string(64, 'A') + "\n"),
            "t:1: the hash must be sha256: and 64 lowercase hex digits");
  EXPECT_EQ(message("# x\nadmin sha256:" + hash + " bad/id\n"),
            "t:2: the ID \"bad/id\" must be 1-64 characters of [A-Za-z0-9_.-]");
  EXPECT_EQ(message("admin sha256:" + hash + " id more\n"), "t:1: unexpected text after the ID");
}

// A hash line authenticates the token whose SHA-256 it holds, under its ID or, without one, the
// hash's first 12 hex digits; the line `ptzcov token new` writes reads back the same.
TEST(Tokens, HashLinesAuthenticateWithoutThePlainToken) {
  // SHA-256 of "view-token-0123456789" (the test above).
  const std::string hash = "1598cef30c1a20fefdb43653c8dec1eee06663819ae903725fdc66de49ae69ba";
  TokenStore store;
  store.add_from_text("operator sha256:" + hash + " desk-1\nviewer sha256:" + hash +
                          "\nadmin admin-token-0123456789\n",
                      "tokens");
  ASSERT_EQ(store.entries().size(), 3u);
  EXPECT_EQ(store.entries()[0].id, "desk-1");
  EXPECT_EQ(store.entries()[1].id, "1598cef30c1a");
  EXPECT_FALSE(store.entries()[0].plain);
  EXPECT_TRUE(store.entries()[2].plain);
  EXPECT_EQ(store.plain_count(), 1u);
  EXPECT_EQ(store.authenticate("view-token-0123456789"), Role::kOperator);
  EXPECT_EQ(store.authenticate("admin-token-0123456789"), Role::kAdmin);
  EXPECT_FALSE(store.authenticate(hash).has_value()) << "the hash is not a token";
  const std::string line = format_token_line(Role::kOperator, hash, "desk-1");
  EXPECT_EQ(line, "operator sha256:" + hash + " desk-1");
  const auto back = parse_token_line(line, "x");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->role, Role::kOperator);
  EXPECT_EQ(back->sha256_hex, hash);
  EXPECT_EQ(back->id, "desk-1");
  EXPECT_FALSE(parse_token_line("  # comment", "x").has_value());
  EXPECT_TRUE(valid_token_id("a.b-c_D9"));
  EXPECT_FALSE(valid_token_id(""));
  EXPECT_FALSE(valid_token_id(std::string(65, 'a')));
}

TEST(Tokens, HigherRoleWinsWhenATokenIsListedTwice) {
  TokenStore store;
  store.add(Role::kViewer, "same-token-0123456789");
  store.add(Role::kOperator, "same-token-0123456789");
  EXPECT_EQ(store.authenticate("same-token-0123456789"), Role::kOperator);
}

}  // namespace
}  // namespace ptzcov::daemon
