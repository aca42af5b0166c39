// ptzcovd's operations: the secrets-at-rest warning (config, token file, TLS key) at start and on
// reload, and the log level from --log-level and the config's log.level.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fstream>
#include <functional>
#include <regex>
#include <thread>

#include "daemon_client.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Whether the process's output holds `needle` `n` times within `timeout`; `poke` runs between
// looks (e.g. a request that logs a line).
bool wait_for_count(test::ChildProcess& p, const std::string& needle, std::size_t n,
                    std::chrono::milliseconds timeout, const std::function<void()>& poke = {}) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (count(p.output(), needle) >= n) return true;
    if (poke) poke();
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

void set_mode(const fs::path& file, fs::perms mode) {
  fs::permissions(file, mode, fs::perm_options::replace);
}

constexpr auto k0644 =
    fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read;
constexpr auto k0640 = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read;
constexpr auto k0600 = fs::perms::owner_read | fs::perms::owner_write;

// The files a test writes are the test's own group's (the daemon's effective group): 0640 and
// 0600 are fine, 0644 is not, and a reload looks again.
TEST(PtzcovdOps, WorldReadableSecretsDrawAWarningNamingEachFileAtStartAndOnReload) {
  test::CamsimProcess sim(PTZCOV_BIN, test::demo_scene_path());
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "secrets");
  const fs::path config = test::write_daemon_files(sim, dir);
  const fs::path tokens = dir / "tokens.txt";
  set_mode(config, k0644);
  set_mode(tokens, k0644);
  const std::string config_warning =
      "warning: the config file " + config.string() + " is mode 0644, readable by every user";
  const std::string token_warning =
      "warning: the token file " + tokens.string() + " is mode 0644, readable by every user";
  {
    test::DaemonProcess daemon(dir, "open");
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    const std::string out = daemon.process().output();
    EXPECT_EQ(count(out, config_warning), 1u) << out;
    EXPECT_EQ(count(out, token_warning), 1u) << out;
    EXPECT_NE(out.find("secrets at rest; fix: chmod 0640 " + tokens.string()), std::string::npos)
        << out;
    // The old plain lines the test helper writes are warned about too.
    EXPECT_NE(out.find(tokens.string() + ": 3 plain tokens"), std::string::npos) << out;
    // Closed before the reload: only the config is warned about again.
    set_mode(tokens, k0640);
    daemon.process().signal(SIGHUP);
    ASSERT_TRUE(wait_for_count(daemon.process(), config_warning, 2, 10s))
        << daemon.process().output();
    EXPECT_NE(daemon.process().output().find("reload: 3 API tokens"), std::string::npos);
    const std::string reloaded = daemon.process().output();
    EXPECT_EQ(count(reloaded, config_warning), 2u) << reloaded;
    EXPECT_EQ(count(reloaded, token_warning), 1u) << reloaded;
  }
  set_mode(config, k0600);
  set_mode(tokens, k0640);
  test::DaemonProcess closed(dir, "closed");
  ASSERT_TRUE(closed.ready()) << closed.process().output();
  EXPECT_EQ(closed.process().output().find("secrets at rest"), std::string::npos)
      << closed.process().output();
  // Group-writable is refused even for the daemon's own group.
  set_mode(tokens, k0640 | fs::perms::group_write);
  closed.process().signal(SIGHUP);
  ASSERT_TRUE(closed.process().wait_for_output(
      "the token file " + tokens.string() + " is mode 0660, writable by its group", 10s))
      << closed.process().output();
  // 0640 with another group than the daemon's: that group reads the secrets. Root can give the
  // file any group; another user one of its supplementary groups, if it has one.
  gid_t other = 65534;  // nogroup
  if (::geteuid() != 0) {
    std::vector<gid_t> groups(static_cast<std::size_t>(std::max(::getgroups(0, nullptr), 0)));
    groups.resize(static_cast<std::size_t>(
        std::max(::getgroups(static_cast<int>(groups.size()), groups.data()), 0)));
    const auto found =
        std::find_if(groups.begin(), groups.end(), [](gid_t g) { return g != ::getegid(); });
    if (found == groups.end()) {
      std::printf("(no second group to chgrp the token file to: that case is not run)\n");
      return;
    }
    other = *found;
  }
  set_mode(tokens, k0640);
  ASSERT_EQ(::chown(tokens.c_str(), static_cast<uid_t>(-1), other), 0) << std::strerror(errno);
  closed.process().signal(SIGHUP);
  const std::regex foreign("the token file " + tokens.string() +
                           " is mode 0640, readable by the group [^ ]+, not the daemon's: "
                           "secrets at rest; fix: chmod 0600 ");
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (!std::regex_search(closed.process().output(), foreign) &&
         std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(50ms);
  EXPECT_TRUE(std::regex_search(closed.process().output(), foreign)) << closed.process().output();
}

// The TLS key is checked too (the daemon then serves HTTPS: its line says so).
TEST(PtzcovdOps, AWorldReadableTlsKeyDrawsTheWarning) {
  test::CamsimProcess sim(PTZCOV_BIN, test::demo_scene_path());
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "secrets-tls");
  const fs::path config = test::write_daemon_files(sim, dir);
  const auto made =
      test::run({"/usr/bin/openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
                 (dir / "key.pem").string(), "-out", (dir / "cert.pem").string(), "-subj",
                 "/CN=127.0.0.1", "-days", "2"});
  if (made.code != 0) GTEST_SKIP() << "no openssl to make a certificate: " << made.err;
  json doc = json::parse(test::slurp(config));
  doc["api"]["tls"] = {{"certificate", (dir / "cert.pem").string()},
                       {"key", (dir / "key.pem").string()}};
  std::ofstream(config) << doc.dump();
  set_mode(config, k0600);
  set_mode(dir / "tokens.txt", k0600);
  set_mode(dir / "key.pem", k0644);
  test::ChildProcess daemon(
      {PTZCOVD_BIN, "--config", config.string(), "--state-dir", (dir / "state").string(),
       "--listen", "127.0.0.1:0", "--token-file", (dir / "tokens.txt").string()},
      dir / "ptzcovd.log");
  ASSERT_TRUE(daemon.wait_for_output("listening on https://127.0.0.1:", 20s)) << daemon.output();
  const std::string out = daemon.output();
  EXPECT_NE(out.find("warning: the TLS key " + (dir / "key.pem").string() +
                     " is mode 0644, readable by every user"),
            std::string::npos)
      << out;
  EXPECT_EQ(count(out, "secrets at rest"), 1u) << out;
}

// The lines at each level; "listening on" at every one (what scripts and tests wait for).
TEST(PtzcovdOps, LogLevelFromTheCommandLineAndTheConfigTheCommandLineWins) {
  test::CamsimProcess sim(PTZCOV_BIN, test::demo_scene_path());
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "log-level");
  const fs::path config = test::write_daemon_files(sim, dir);
  set_mode(config, k0600);
  set_mode(dir / "tokens.txt", k0600);
  // Runs the daemon until it has iterated and answered a request; returns its output.
  const auto run_daemon = [&](const std::string& name, const std::vector<std::string>& args) {
    test::DaemonProcess daemon(dir, name, args);
    EXPECT_TRUE(daemon.ready()) << daemon.process().output();
    if (!daemon.ready()) return daemon.process().output();
    EXPECT_TRUE(
        test::wait_for_state(
            daemon.port(), [](const json& s) { return s["iteration"].get<int>() >= 2; }, 20s)
            .has_value());
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/config").status, 200);
    std::this_thread::sleep_for(100ms);
    daemon.process().signal(SIGTERM);
    EXPECT_EQ(daemon.process().wait_exit(10s), 0);
    return daemon.process().output();
  };
  const std::string info = run_daemon("info", {});
  EXPECT_GT(count(info, "info: "), 2u) << info;
  EXPECT_EQ(count(info, "debug: "), 0u) << info;

  const std::string warning = run_daemon("warning", {"--log-level", "warning"});
  EXPECT_EQ(count(warning, "info: "), 0u) << warning;
  EXPECT_EQ(count(warning, "notice: listening on http://127.0.0.1:"), 1u) << warning;

  const std::string debug = run_daemon("debug", {"--log-level", "debug"});
  EXPECT_NE(debug.find("debug: api: GET /api/v1/config 200"), std::string::npos) << debug;
  EXPECT_GT(count(debug, "info: "), 2u) << debug;

  // The config's level, and the command line over it.
  json doc = json::parse(test::slurp(config));
  doc["log"] = {{"level", "error"}};
  std::ofstream(config) << doc.dump();
  const std::string error = run_daemon("config-error", {});
  EXPECT_EQ(count(error, "info: "), 0u) << error;
  EXPECT_EQ(count(error, "warning: "), 0u) << error;
  EXPECT_EQ(count(error, "notice: listening on"), 1u) << error;
  const std::string over = run_daemon("cli-over-config", {"--log-level", "debug"});
  EXPECT_NE(over.find("debug: api: GET /api/v1/config 200"), std::string::npos) << over;

  // A reload takes the file's new level.
  {
    test::DaemonProcess daemon(dir, "reload");
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/config").status, 200);
    doc["log"]["level"] = "debug";
    std::ofstream(config) << doc.dump();
    EXPECT_EQ(count(daemon.process().output(), "debug: "), 0u) << daemon.process().output();
    daemon.process().signal(SIGHUP);
    EXPECT_TRUE(wait_for_count(daemon.process(), "debug: api: GET /api/v1/config 200", 1, 10s, [&] {
      test::http(daemon.port(), "GET", "/api/v1/config");
    })) << daemon.process().output();
  }
}

TEST(PtzcovdOps, ABadLogLevelExits2NamingTheOptionOrTheField) {
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "log-level-bad");
  const auto cli = test::run({PTZCOVD_BIN, "--config", "/nonexistent", "--log-level", "loud"});
  EXPECT_EQ(cli.code, 2);
  EXPECT_NE(cli.err.find("--log-level: expected error, warning, info or debug, not \"loud\""),
            std::string::npos)
      << cli.err;
  json doc = json::parse(
      test::slurp(std::string(PTZCOV_SOURCE_DIR) + "/config/ptzcovd.example.json"), nullptr, true,
      /*ignore_comments=*/true);
  ASSERT_EQ(doc["log"]["level"], "info") << "the example shows the default";
  doc["log"]["level"] = "loud";
  std::ofstream(dir / "bad.json") << doc.dump();
  const auto bad = test::run({PTZCOVD_BIN, "--check-config", (dir / "bad.json").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("log.level: expected error, warning, info or debug, not \"loud\""),
            std::string::npos)
      << bad.err;
  doc["log"] = {{"level", "debug"}, {"colour", true}};
  std::ofstream(dir / "extra.json") << doc.dump();
  const auto extra = test::run({PTZCOVD_BIN, "--check-config", (dir / "extra.json").string()});
  EXPECT_EQ(extra.code, 2);
  EXPECT_NE(extra.err.find("log.colour"), std::string::npos) << extra.err;
  doc["log"] = {{"level", "warning"}};
  std::ofstream(dir / "good.json") << doc.dump();
  const auto good = test::run({PTZCOVD_BIN, "--check-config", (dir / "good.json").string()});
  EXPECT_EQ(good.code, 0) << good.err;
}

}  // namespace
}  // namespace ptzcov
