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
  EXPECT_EQ(message("viewer\n"), "t:1: expected \"ROLE TOKEN\"");
  EXPECT_EQ(message("\nroot abcdefghijklmnopq\n"),
            "t:2: unknown role \"root\" (viewer, operator or admin)");
  EXPECT_EQ(message("admin short\n"), "t:1: a token must be 16 to 256 characters long");
  EXPECT_EQ(message("admin abcdefgh ijklmnopq\n"),
            "t:1: a token must be printable ASCII without spaces");
}

TEST(Tokens, HigherRoleWinsWhenATokenIsListedTwice) {
  TokenStore store;
  store.add(Role::kViewer, "same-token-0123456789");
  store.add(Role::kOperator, "same-token-0123456789");
  EXPECT_EQ(store.authenticate("same-token-0123456789"), Role::kOperator);
}

}  // namespace
}  // namespace ptzcov::daemon
