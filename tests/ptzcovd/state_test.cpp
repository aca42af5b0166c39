// ptzcovd's state directory and token file across reloads, restarts and failures: the real
// process over loopback, its files inspected on disk.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <string>
#include <thread>

#include "daemon_client.hpp"
#include "ptzcov/daemon/state_store.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kScene = test::demo_scene_path();

std::optional<json> daemon_state(const fs::path& file, std::string& problem) {
  return daemon::decode_state(test::slurp(file), problem);
}

// Polls `target` with `token` until it answers `status`; false at the timeout.
bool wait_for_status(int port, const std::string& target, const std::string& token, int status,
                     std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (test::http(port, "GET", target, {}, token).status == status) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

// Tokens used to be merged into the state directory for good, so a token taken out of the file
// kept working (and deleting the state's copy brought it back from the backup). The token file
// is now the whole set: a removed token is refused after SIGHUP and after a restart.
TEST(PtzcovdState, ATokenRemovedFromTheFileIsRefusedAfterReloadAndRestart) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "token-revocation");
  test::write_daemon_files(sim, dir);
  const std::string revoked = test::kViewerToken;
  const std::string added = "viewer-token-added-by-reload-01";
  {
    test::DaemonProcess daemon(dir);
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    ASSERT_EQ(test::http(daemon.port(), "GET", "/api/v1/state", {}, revoked).status, 200);
    ASSERT_EQ(test::http(daemon.port(), "GET", "/api/v1/state", {}, added).status, 401);

    std::ofstream(dir / "tokens.txt", std::ios::trunc)
        << "admin " << test::kAdminToken << "\nviewer " << added << "\n";
    daemon.process().signal(SIGHUP);
    EXPECT_TRUE(wait_for_status(daemon.port(), "/api/v1/state", revoked, 401, 10s))
        << daemon.process().output();
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/state", {}, added).status, 200);
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/state", {}, test::kAdminToken).status, 200);

    // A token file that does not parse is refused whole: the running set stays.
    std::ofstream(dir / "tokens.txt", std::ios::trunc) << "root " << test::kAdminToken << "\n";
    daemon.process().signal(SIGHUP);
    EXPECT_TRUE(daemon.process().wait_for_output("unknown role \"root\"", 10s))
        << daemon.process().output();
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/state", {}, added).status, 200);
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/state", {}, revoked).status, 401);
  }
  std::ofstream(dir / "tokens.txt", std::ios::trunc) << "admin " << test::kAdminToken << "\n";
  test::DaemonProcess restarted(dir, "restarted");
  ASSERT_TRUE(restarted.ready()) << restarted.process().output();
  EXPECT_EQ(test::http(restarted.port(), "GET", "/api/v1/state", {}, revoked).status, 401);
  EXPECT_EQ(test::http(restarted.port(), "GET", "/api/v1/state", {}, added).status, 401);
  EXPECT_EQ(test::http(restarted.port(), "GET", "/api/v1/state", {}, test::kAdminToken).status,
            200);
  // No copy of any token's hash is left in the state directory to come back from.
  for (const auto& e : fs::directory_iterator(dir / "state"))
    EXPECT_EQ(e.path().filename().string().rfind("tokens", 0), std::string::npos) << e.path();
}

// A PUT /config with a density used to be two saves: when the second (the density) failed, the
// request was refused with 503 but the first was on disk, and the refused configuration took
// effect at the next start. Now one change is one document, saved whole or not at all.
TEST(PtzcovdState, ARefusedConfigWithADensityChangesNothingAcrossARestart) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "atomic-commit");
  test::write_daemon_files(sim, dir);
  json changed;
  {
    test::DaemonProcess daemon(dir);
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    const json config = test::http(daemon.port(), "GET", "/api/v1/config").json();
    const json density = test::http(daemon.port(), "GET", "/api/v1/density").json();
    changed = config;
    changed["model"]["kappa"] = config["model"]["kappa"].get<double>() + 1.0;
    changed["density"] = {{"base", 2.0}, {"gaussians", json::array()}};
    // A directory where a save's temporary file goes makes that save fail (as a full disk
    // would): for the density document of the two-document form, and for the one document.
    fs::create_directories(dir / "state" / "density.json.tmp");
    fs::create_directories(dir / "state" / "accepted.json.tmp");
    const auto r = test::http(daemon.port(), "PUT", "/api/v1/config", changed.dump());
    EXPECT_EQ(r.status, 503) << r.body;
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/config").json(), config);
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/density").json(), density);
    fs::remove(dir / "state" / "density.json.tmp");
    fs::remove(dir / "state" / "accepted.json.tmp");
  }
  test::DaemonProcess restarted(dir, "restarted");
  ASSERT_TRUE(restarted.ready()) << restarted.process().output();
  const json after = test::http(restarted.port(), "GET", "/api/v1/config").json();
  EXPECT_NE(after["model"]["kappa"], changed["model"]["kappa"]) << after;
  EXPECT_NE(test::http(restarted.port(), "GET", "/api/v1/density").json()["base"], 2.0);

  // Accepted, the same change is there after a restart, both parts of it.
  ASSERT_EQ(test::http(restarted.port(), "PUT", "/api/v1/config", changed.dump()).status, 200);
  restarted.process().signal(SIGTERM);
  ASSERT_TRUE(restarted.process().wait_exit(10s).has_value());
  test::DaemonProcess third(dir, "third");
  ASSERT_TRUE(third.ready()) << third.process().output();
  EXPECT_EQ(test::http(third.port(), "GET", "/api/v1/config").json()["model"]["kappa"],
            changed["model"]["kappa"]);
  EXPECT_EQ(test::http(third.port(), "GET", "/api/v1/density").json()["base"], 2.0);
}

// Saved state whose both copies are corrupt used to be papered over: a warning, the config file,
// and a start-up save over the evidence. Now the files are kept aside (named with the time),
// the log says so at error level, and --require-state refuses to start, changing nothing.
TEST(PtzcovdState, UnrestorableStateIsKeptAsideOrRefusesToStart) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "unrestorable");
  test::write_daemon_files(sim, dir);
  {
    test::DaemonProcess daemon(dir);
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    const json g = {{"mean", {2.0, 3.0, 1.0}}, {"sigma", 0.5}, {"weight", 4.0}, {"id", "lost"}};
    ASSERT_EQ(test::http(daemon.port(), "POST", "/api/v1/density/gaussians", g.dump(),
                         test::kOperatorToken)
                  .status,
              201);
    json g2 = g;
    g2["id"] = "lost2";
    ASSERT_EQ(test::http(daemon.port(), "POST", "/api/v1/density/gaussians", g2.dump(),
                         test::kOperatorToken)
                  .status,
              201);
  }
  const fs::path state = dir / "state";
  std::ofstream(state / "accepted.json", std::ios::trunc) << "ptzcov-state 1 torn";
  std::ofstream(state / "accepted.json.prev", std::ios::trunc) << "\x01\x02 not a state";
  const auto files_now = [&] {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::directory_iterator(state))
      if (e.path().filename() != "lock")
        files[e.path().filename().string()] = test::slurp(e.path());
    return files;
  };
  const auto before = files_now();

  test::ChildProcess strict(
      {PTZCOVD_BIN, "--config", (dir / "config.json").string(), "--state-dir", state.string(),
       "--listen", "127.0.0.1:0", "--token-file", (dir / "tokens.txt").string(), "--require-state"},
      dir / "strict.log");
  const auto code = strict.wait_exit(10s);
  ASSERT_TRUE(code.has_value()) << strict.output();
  EXPECT_EQ(*code, 1) << strict.output();
  EXPECT_NE(strict.output().find("the saved state cannot be restored"), std::string::npos)
      << strict.output();
  EXPECT_NE(strict.output().find("accepted.json.prev: "), std::string::npos) << strict.output();
  EXPECT_EQ(strict.output().find("listening on"), std::string::npos);
  EXPECT_EQ(files_now(), before);

  test::DaemonProcess lenient(dir, "lenient");
  ASSERT_TRUE(lenient.ready()) << lenient.process().output();
  const std::string log = lenient.process().output();
  EXPECT_NE(log.find("error: state: " + (state / "accepted.json").string() + ": "),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("kept aside as accepted.json.unusable-"), std::string::npos) << log;
  EXPECT_NE(log.find("kept aside as accepted.json.prev.unusable-"), std::string::npos) << log;
  // The evidence is kept byte for byte; the daemon runs on the config file's density.
  int kept = 0;
  for (const auto& [name, bytes] : files_now()) {
    if (name.rfind("accepted.json.unusable-", 0) == 0) {
      EXPECT_EQ(bytes, before.at("accepted.json"));
      ++kept;
    } else if (name.rfind("accepted.json.prev.unusable-", 0) == 0) {
      EXPECT_EQ(bytes, before.at("accepted.json.prev"));
      ++kept;
    }
  }
  EXPECT_EQ(kept, 2);
  const json density = test::http(lenient.port(), "GET", "/api/v1/density").json();
  for (const auto& g : density["gaussians"]) EXPECT_NE(g["id"], "lost") << density;
}

// The backup copy holds the version before the last change, also after a restart (a restart
// used to save again, making the backup a copy of the current).
TEST(PtzcovdState, TheBackupHoldsTheVersionBeforeTheLastChange) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "backup-copy");
  test::write_daemon_files(sim, dir);
  const auto saved_base = [&](const char* file) {
    std::string problem;
    const auto doc = daemon_state(dir / "state" / file, problem);
    return doc ? (*doc)["density"]["density"]["base"] : json(problem);
  };
  for (int run = 0; run < 2; ++run) {
    test::DaemonProcess daemon(dir, "run" + std::to_string(run));
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    if (run == 0) {
      for (double base : {0.25, 0.5}) {
        ASSERT_EQ(test::http(daemon.port(), "PUT", "/api/v1/density",
                             json{{"base", base}, {"gaussians", json::array()}}.dump(),
                             test::kOperatorToken)
                      .status,
                  200);
      }
    }
    EXPECT_EQ(saved_base("accepted.json"), 0.5) << "run " << run;
    EXPECT_EQ(saved_base("accepted.json.prev"), 0.25) << "run " << run;
  }
}

// A small tmpfs on `dir` while it lives (root only); `mounted()` false where it cannot be had.
class SmallTmpfs {
 public:
  SmallTmpfs(const fs::path& dir, const char* size) : dir_(dir) {
    fs::create_directories(dir);
    const std::string options = std::string("size=") + size + ",mode=0700";
    mounted_ = ::geteuid() == 0 && ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;
  bool mounted() const noexcept { return mounted_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

// Writes `file` until the file system refuses more; returns the bytes written.
std::size_t fill(const fs::path& file) {
  std::ofstream out(file, std::ios::binary);
  const std::string chunk(4096, 'x');
  std::size_t written = 0;
  while (out.write(chunk.data(), static_cast<std::streamsize>(chunk.size())).flush())
    written += chunk.size();
  return written;
}

// A daemon with valid state used to exit at start on a full disk (its unconditional start-up
// save failed): a restart loop under systemd. Now it starts on the loaded state, reads work,
// writes answer 503 and change nothing, and once space is back writes succeed. On a real full
// tmpfs where the test may mount one (root); else a directory in the way of the save's temporary
// file fails the same write path.
TEST(PtzcovdState, AFullDiskLeavesTheDaemonRunningOnItsStateWithWritesRefused) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = test::fresh_scratch_dir("ptzcovd", "full-disk");
  test::write_daemon_files(sim, dir);
  const fs::path state = dir / "state";
  SmallTmpfs tmpfs(state, "256k");
  const json kept = {{"mean", {2.0, 3.0, 1.0}}, {"sigma", 0.5}, {"weight", 4.0}, {"id", "kept"}};
  {
    test::DaemonProcess daemon(dir);
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    ASSERT_EQ(test::http(daemon.port(), "POST", "/api/v1/density/gaussians", kept.dump(),
                         test::kOperatorToken)
                  .status,
              201);
  }
  if (tmpfs.mounted()) {
    EXPECT_GT(fill(state / "filler"), 0u);
  } else {
    fs::create_directories(state / "accepted.json.tmp");  // no save can create its temporary
  }
  const auto before = test::slurp(state / "accepted.json");
  {
    test::DaemonProcess daemon(dir, "full");
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/health").status, 200);
    const json density = test::http(daemon.port(), "GET", "/api/v1/density").json();
    ASSERT_FALSE(density["gaussians"].empty()) << density;
    EXPECT_EQ(density["gaussians"].back()["id"], "kept") << density;
    json more = kept;
    more["id"] = "refused";
    const auto r = test::http(daemon.port(), "POST", "/api/v1/density/gaussians", more.dump(),
                              test::kOperatorToken);
    EXPECT_EQ(r.status, 503) << r.body;
    EXPECT_NE(r.body.find("could not be saved"), std::string::npos) << r.body;
    EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/density").json(), density);
    EXPECT_EQ(test::slurp(state / "accepted.json"), before);

    if (tmpfs.mounted()) {
      fs::remove(state / "filler");
    } else {
      fs::remove(state / "accepted.json.tmp");
    }
    EXPECT_EQ(test::http(daemon.port(), "POST", "/api/v1/density/gaussians", more.dump(),
                         test::kOperatorToken)
                  .status,
              201);
    EXPECT_TRUE(daemon.process().running());
  }
}

}  // namespace
}  // namespace ptzcov
