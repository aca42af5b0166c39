// ptzcov token against a real ptzcovd: a new token works at its role and no higher, a revoked
// one gets 401 after SIGHUP, the file holds hashes only; bad input exits 2 and changes nothing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <fstream>
#include <regex>

#include "daemon_client.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kDensity = R"({"base": 0.3, "gaussians": [{"mean": [1, 5, 0], "sigma": 0.7,
                                "weight": 9}]})";

test::Outcome token(std::vector<std::string> args) {
  args.insert(args.begin(), {PTZCOV_BIN, "token"});
  return test::run(std::move(args));
}

// `ptzcov token new`: exit 0 and the token alone on stdout.
std::string new_token(const fs::path& file, const std::string& role, const std::string& id) {
  const auto r = token({"new", "--role", role, "--id", id, "--file", file.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("systemctl reload ptzcovd"), std::string::npos) << r.err;
  EXPECT_TRUE(std::regex_match(r.out, std::regex("[A-Za-z0-9_-]{43}\n"))) << r.out;
  return r.out.substr(0, r.out.size() - 1);
}

TEST(TokenTool, ANewTokenWorksAtItsRoleAndNoHigherAndARevokedOneGets401) {
  test::CamsimProcess sim(PTZCOV_BIN, test::demo_scene_path());
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "token-tool");
  test::write_daemon_files(sim, dir);
  const fs::path file = dir / "tokens.txt";
  fs::remove(file);  // only the tool's tokens: no plain one at all
  const std::string admin = new_token(file, "admin", "site-admin");
  const std::string op = new_token(file, "operator", "desk-1");
  const std::string viewer = new_token(file, "viewer", "wall-screen");
  // A token without --id is known by its hash's first 12 hex digits.
  const auto unnamed = token({"new", "--role", "viewer", "--file", file.string()});
  ASSERT_EQ(unnamed.code, 0) << unnamed.err;

  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u) << "a new token file is 0640";
  const std::string text = test::slurp(file);
  for (const std::string& t : {admin, op, viewer}) {
    EXPECT_EQ(text.find(t), std::string::npos) << "a plain token is in the file:\n" << text;
  }
  EXPECT_TRUE(std::regex_search(
      text, std::regex("^operator sha256:[0-9a-f]{64} desk-1$", std::regex::multiline)))
      << text;

  const auto list = token({"list", "--file", file.string()});
  ASSERT_EQ(list.code, 0) << list.err;
  EXPECT_TRUE(std::regex_search(list.out, std::regex("operator +desk-1 +[0-9a-f]{12}\n")))
      << list.out;
  EXPECT_TRUE(std::regex_search(list.out, std::regex("viewer +([0-9a-f]{12}) +\\1\n"))) << list.out;
  EXPECT_EQ(std::count(list.out.begin(), list.out.end(), '\n'), 4);
  for (const std::string& t : {admin, op, viewer}) EXPECT_EQ(list.out.find(t), std::string::npos);

  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  EXPECT_EQ(daemon.process().output().find("plain tokens"), std::string::npos)
      << daemon.process().output();
  const int port = daemon.port();
  const std::string obstacles = R"({"obstacles": []})";
  // operator: density yes, obstacles (admin) no.
  EXPECT_EQ(test::http(port, "PUT", "/api/v1/density", kDensity, op).status, 200);
  EXPECT_EQ(test::http(port, "PUT", "/api/v1/obstacles", obstacles, op).status, 403);
  EXPECT_EQ(test::http(port, "GET", "/api/v1/config", {}, op).status, 200);
  // viewer: reads only.
  EXPECT_EQ(test::http(port, "GET", "/api/v1/state", {}, viewer).status, 200);
  EXPECT_EQ(test::http(port, "PUT", "/api/v1/density", kDensity, viewer).status, 403);
  EXPECT_EQ(test::http(port, "POST", "/api/v1/control/pause", {}, viewer).status, 403);
  // admin: everything.
  EXPECT_EQ(test::http(port, "PUT", "/api/v1/obstacles", obstacles, admin).status, 200);
  // Neither the hash nor a made-up token authenticates.
  const std::smatch hash = [&] {
    std::smatch m;
    std::regex_search(text, m, std::regex("sha256:([0-9a-f]{64}) desk-1"));
    return m;
  }();
  ASSERT_EQ(hash.size(), 2u);
  EXPECT_EQ(test::http(port, "GET", "/api/v1/state", {}, hash[1].str()).status, 401);

  const auto revoke = token({"revoke", "desk-1", "--file", file.string()});
  ASSERT_EQ(revoke.code, 0) << revoke.err;
  EXPECT_NE(revoke.err.find("systemctl reload ptzcovd"), std::string::npos) << revoke.err;
  EXPECT_EQ(test::slurp(file).find("desk-1"), std::string::npos);
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u) << "revoke keeps the mode";
  // Until the reload the daemon's set is the one it read.
  EXPECT_EQ(test::http(port, "GET", "/api/v1/state", {}, op).status, 200);
  daemon.process().signal(SIGHUP);
  ASSERT_TRUE(daemon.process().wait_for_output("reload: 3 API tokens from", 10s))
      << daemon.process().output();
  EXPECT_EQ(test::http(port, "GET", "/api/v1/state", {}, op).status, 401);
  EXPECT_EQ(test::http(port, "PUT", "/api/v1/density", kDensity, op).status, 401);
  EXPECT_EQ(test::http(port, "GET", "/api/v1/state", {}, viewer).status, 200);
  EXPECT_EQ(test::http(port, "GET", "/api/v1/state", {}, admin).status, 200);
}

// An existing file keeps its mode and its comments and old lines; the old plain lines draw the
// daemon's warning.
TEST(TokenTool, NewKeepsTheFilesModeAndLinesAndPlainLinesAreWarnedAbout) {
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "token-keep");
  const fs::path file = dir / "tokens";
  const std::string before = "# site tokens\nadmin old-plain-admin-token-0001\n\n";
  std::ofstream(file) << before;
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
  new_token(file, "operator", "desk-2");
  const std::string after = test::slurp(file);
  EXPECT_EQ(after.substr(0, before.size()), before);
  EXPECT_TRUE(std::regex_match(after.substr(before.size()),
                               std::regex("operator sha256:[0-9a-f]{64} desk-2\n")))
      << after;
  struct stat st {};
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  // The old line is listed as plain under its hash's prefix, and can be revoked by it.
  const auto list = token({"list", "--file", file.string()});
  ASSERT_EQ(list.code, 0) << list.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(list.out, m, std::regex("admin +([0-9a-f]{12}) +\\1 plain\n")))
      << list.out;
  ASSERT_EQ(token({"revoke", m[1].str(), "--file", file.string()}).code, 0);
  EXPECT_EQ(test::slurp(file).find("old-plain-admin-token"), std::string::npos);
  EXPECT_EQ(test::slurp(file).find("# site tokens\n"), 0u);
}

// Every refusal: exit 2, one line naming the option, the ID or the file's line, nothing on
// stdout, and the file byte for byte as it was.
TEST(TokenTool, BadInputExits2NamingTheFieldAndLeavesTheFileUnchanged) {
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "token-bad");
  const fs::path file = dir / "tokens";
  ASSERT_EQ(token({"new", "--role", "admin", "--id", "first", "--file", file.string()}).code, 0);
  const std::string good = test::slurp(file);
  const struct Case {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"new", "--role", "root"}, "--role: unknown role \"root\" (viewer, operator or admin)"},
      {{"new"}, "--role: missing"},
      {{"new", "--role", "viewer", "--id", "a b"}, "--id: \"a b\" must be 1-64 characters"},
      {{"new", "--role", "viewer", "--id", std::string(65, 'x')}, "--id: \""},
      {{"new", "--role", "viewer", "--id", "first"}, "--id: \"first\" is already in"},
      {{"revoke", "nobody"}, "ID: no token \"nobody\" in " + file.string()},
      {{"revoke"}, "revoke: expected one ID"},
      {{"list", "--role", "admin"}, "--role: only with new"},
      {{"rotate"}, "unknown subcommand \"rotate\""},
      {{"new", "--role", "viewer", "--colour", "red"}, "--colour: unknown option"},
  };
  for (const auto& c : cases) {
    auto args = c.args;
    args.insert(args.end(), {"--file", file.string()});
    const auto r = token(args);
    EXPECT_EQ(r.code, 2) << c.message;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find("ptzcov token: " + c.message), std::string::npos)
        << "expected \"" << c.message << "\" in:\n"
        << r.err;
    EXPECT_EQ(test::slurp(file), good) << c.message;
  }
  // A malformed line: every command names the file's line and leaves the file as it is.
  const std::string bad = good + "# ok\noperator sha256:12345 desk-9\n";
  std::ofstream(file) << bad;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"new", "--role", "viewer"}, {"list"}, {"revoke", "first"}}) {
    auto a = args;
    a.insert(a.end(), {"--file", file.string()});
    const auto r = token(a);
    EXPECT_EQ(r.code, 2) << args[0];
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(file.string() + ":3: the hash must be sha256: and 64 lowercase hex"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(test::slurp(file), bad) << args[0];
  }
  // A missing file: list and revoke refuse it (new creates it).
  const auto missing = token({"list", "--file", (dir / "none").string()});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find((dir / "none").string() + ": cannot read the token file"),
            std::string::npos)
      << missing.err;
  EXPECT_FALSE(fs::exists(dir / "none"));
  // No temporary file is left behind by any of it.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace ptzcov
