// ptzcovd's lifecycle: sd_notify, SIGTERM, SIGHUP, --check-config, restarts and kill -9.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <thread>

#include "daemon_client.hpp"
#include "ptzcov/daemon/accepted_state.hpp"
#include "ptzcov/daemon/state_store.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

const std::string kScene = test::demo_scene_path();

fs::path fresh_dir(const std::string& name) {
  return test::fresh_scratch_dir("ptzcovd", name);
}

// A NOTIFY_SOCKET as systemd offers it: a unix datagram socket; collects what the daemon sends.
// `on_message`, when given, runs on the reader thread as each message comes, before the next is
// read: what a test checks at the very moment of a notification.
class NotifySocket {
 public:
  explicit NotifySocket(const fs::path& path,
                        std::function<void(const std::string&)> on_message = {})
      : path_(path), on_message_(std::move(on_message)) {
    fs::remove(path_);
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    reader_ = std::thread([this] {
      char buffer[4096];
      while (!done_) {
        const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
        if (n <= 0) continue;
        const std::string message(buffer, static_cast<std::size_t>(n));
        if (on_message_) on_message_(message);
        std::lock_guard lock(m_);
        messages_.push_back(message);
      }
    });
  }
  ~NotifySocket() {
    done_ = true;
    reader_.join();
    ::close(fd_);
  }
  std::vector<std::string> messages() {
    std::lock_guard lock(m_);
    return messages_;
  }
  bool wait_for(const std::string& needle, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      for (const auto& m : messages())
        if (m.find(needle) != std::string::npos) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }

 private:
  fs::path path_;
  std::function<void(const std::string&)> on_message_;
  int fd_ = -1;
  std::atomic<bool> done_{false};
  std::mutex m_;
  std::vector<std::string> messages_;
  std::thread reader_;
};

// ptzcovd started as systemd starts a Type=notify service: NOTIFY_SOCKET (dir/notify.sock) and,
// when given, WATCHDOG_USEC in its environment (and only in its own).
std::unique_ptr<test::DaemonProcess> start_notifying(const fs::path& dir,
                                                     const char* watchdog_usec = nullptr) {
  ::setenv("NOTIFY_SOCKET", (dir / "notify.sock").c_str(), 1);
  if (watchdog_usec) ::setenv("WATCHDOG_USEC", watchdog_usec, 1);
  auto daemon = std::make_unique<test::DaemonProcess>(dir);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  return daemon;
}

// camsim, and ptzcovd on its cameras with its files in fresh_dir(name), started as systemd
// starts a Type=notify service (start_notifying), its notify socket open before it starts.
struct NotifiedDaemon {
  NotifiedDaemon(const std::string& name, const char* watchdog_usec,
                 std::function<void(const std::string&)> on_message = {})
      : dir(fresh_dir(name)) {
    if (!sim.ready()) return;
    test::write_daemon_files(sim, dir);
    notify.emplace(dir / "notify.sock", std::move(on_message));
    started = start_notifying(dir, watchdog_usec);
  }
  // The API answers and READY=1 came.
  testing::AssertionResult ready() {
    if (!started) return testing::AssertionFailure() << "camsim did not start";
    if (!started->ready()) return testing::AssertionFailure() << started->process().output();
    if (!notify->wait_for("READY=1", 5s)) return testing::AssertionFailure() << "no READY=1";
    return testing::AssertionSuccess();
  }
  test::DaemonProcess& daemon() { return *started; }

  test::CamsimProcess sim{PTZCOV_BIN, kScene};
  fs::path dir;
  std::optional<NotifySocket> notify;
  std::unique_ptr<test::DaemonProcess> started;
};

// READY=1 only once the API answers, WATCHDOG=1 at half the interval, STOPPING=1 and exit 0 on
// SIGTERM within a few seconds.
TEST(PtzcovdLifecycle, NotifiesSystemdAndStopsCleanlyOnSigterm) {
  NotifiedDaemon rig("notify", "400000");
  ASSERT_TRUE(rig.ready());
  test::DaemonProcess& daemon = rig.daemon();
  NotifySocket& notify = *rig.notify;
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/health", {}, "").status, 200);
  ASSERT_TRUE(notify.wait_for("WATCHDOG=1", 5s));
  ASSERT_TRUE(notify.wait_for("STATUS=iteration", 10s));
  // Let the loop get busy moving cameras, then stop it mid-iteration.
  const auto t0 = std::chrono::steady_clock::now();
  daemon.process().signal(SIGTERM);
  const auto code = daemon.process().wait_exit(10s);
  ASSERT_TRUE(code.has_value()) << "still running 10 s after SIGTERM";
  EXPECT_EQ(*code, 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  EXPECT_TRUE(notify.wait_for("STOPPING=1", 1s));
  const auto messages = notify.messages();
  const auto ready = std::find_if(messages.begin(), messages.end(), [](const std::string& m) {
    return m.find("READY=1") != std::string::npos;
  });
  EXPECT_EQ(ready, messages.begin()) << "something was sent before READY=1";
}

std::size_t count_containing(const std::vector<std::string>& messages, const std::string& needle) {
  return static_cast<std::size_t>(
      std::count_if(messages.begin(), messages.end(),
                    [&](const std::string& m) { return m.find(needle) != std::string::npos; }));
}

std::uint64_t monotonic_usec() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::uint64_t>(now.tv_sec) * 1000000u +
         static_cast<std::uint64_t>(now.tv_nsec) / 1000u;
}

// READY=1 comes only once the API answers: at the moment it arrives (on the listener's thread,
// before the daemon's next message is read) a request to the port its STATUS names gets 200.
// WATCHDOG=1 comes at half of WATCHDOG_USEC: 400 ms gives one each 200 ms, about 10 in 2 s.
TEST(PtzcovdLifecycle, ReadyOnlyOnceTheListenerAnswersAndTheWatchdogAtItsRate) {
  std::atomic<int> health_at_ready{-1};
  // No std::regex or stream on this thread: libstdc++ fills its ctype<char>::narrow cache
  // lazily, and ThreadSanitizer reports that as a race with the main thread's regexes.
  NotifiedDaemon rig("notify-ready", "400000", [&](const std::string& m) {
    if (health_at_ready.load() != -1 || m.find("READY=1") == std::string::npos) return;
    const std::string prefix = "listening on http://127.0.0.1:";
    const std::size_t at = m.find(prefix);
    int port = 0;
    for (std::size_t i = at == std::string::npos ? m.size() : at + prefix.size();
         i < m.size() && m[i] >= '0' && m[i] <= '9'; ++i)
      port = port * 10 + (m[i] - '0');
    if (port <= 0 || port > 65535) {
      health_at_ready = 0;
      return;
    }
    health_at_ready = test::http(port, "GET", "/api/v1/health", {}, "").status;
  });
  ASSERT_TRUE(rig.ready());
  NotifySocket& notify = *rig.notify;
  for (int i = 0; i < 100 && health_at_ready == -1; ++i) std::this_thread::sleep_for(20ms);
  EXPECT_EQ(health_at_ready.load(), 200) << "READY=1 before the API answered";
  ASSERT_TRUE(notify.wait_for("WATCHDOG=1", 5s));
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t before = count_containing(notify.messages(), "WATCHDOG=1");
  std::this_thread::sleep_for(2s);
  const std::size_t after = count_containing(notify.messages(), "WATCHDOG=1");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("WATCHDOG=1: %zu in %.2f s\n", after - before, seconds);
  EXPECT_GE(after - before, 6u) << "in " << seconds << " s";
  EXPECT_LE(after - before, 14u) << "in " << seconds << " s";
  EXPECT_EQ(count_containing(notify.messages(), "READY=1"), 1u);
}

// SIGHUP: RELOADING=1 with MONOTONIC_USEC (the clock at the reload's start, as systemd's
// Type=notify-reload wants it), then READY=1 again once the files are read.
TEST(PtzcovdLifecycle, SighupNotifiesReloadingThenReady) {
  NotifiedDaemon rig("notify-reload", nullptr);
  ASSERT_TRUE(rig.ready());
  test::DaemonProcess& daemon = rig.daemon();
  NotifySocket& notify = *rig.notify;
  EXPECT_EQ(count_containing(notify.messages(), "RELOADING=1"), 0u);
  for (int round = 1; round <= 2; ++round) {
    const std::uint64_t sent = monotonic_usec();
    daemon.process().signal(SIGHUP);
    ASSERT_TRUE(daemon.process().wait_for_output("reload: 3 API tokens from", 10s))
        << daemon.process().output();
    std::vector<std::string> messages;
    for (int i = 0; i < 100; ++i) {
      messages = notify.messages();
      if (count_containing(messages, "READY=1") == static_cast<std::size_t>(round) + 1) break;
      std::this_thread::sleep_for(20ms);
    }
    const std::uint64_t seen = monotonic_usec();
    ASSERT_EQ(count_containing(messages, "RELOADING=1"), static_cast<std::size_t>(round));
    ASSERT_EQ(count_containing(messages, "READY=1"), static_cast<std::size_t>(round) + 1);
    // The last RELOADING=1 comes before the last READY=1.
    const auto reloading = std::find_if(messages.rbegin(), messages.rend(), [](const auto& m) {
      return m.find("RELOADING=1") != std::string::npos;
    });
    const auto ready = std::find_if(messages.rbegin(), messages.rend(), [](const auto& m) {
      return m.find("READY=1") != std::string::npos;
    });
    EXPECT_LT(ready - messages.rbegin(), reloading - messages.rbegin());
    std::smatch usec;
    ASSERT_TRUE(std::regex_search(*reloading, usec, std::regex("MONOTONIC_USEC=([0-9]+)")))
        << *reloading;
    const std::uint64_t at = std::stoull(usec[1]);
    EXPECT_GE(at, sent);
    EXPECT_LE(at, seen);
  }
  EXPECT_TRUE(daemon.process().running());
}

// A driver call that ignores its deadline (the fake's "hang" on cam3's moves) hangs the loop: the
// watchdog, fed at first, is withheld once loop.stall_timeout_s passes without progress, and
// /health says so with a 503 while the API goes on answering. SIGTERM then ends the process (exit
// 1) instead of waiting forever for the hung thread.
TEST(PtzcovdLifecycle, AHungLoopStopsFeedingTheWatchdog) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = fresh_dir("hung");
  const fs::path config = test::write_daemon_files(sim, dir, {{"stall_timeout_s", 1.5}});
  json doc = json::parse(test::slurp(config));
  for (auto& cam : doc["cameras"]) {
    cam["driver"] = "fake";
    for (const char* key : {"url", "user", "password"}) cam.erase(key);
  }
  doc["cameras"][2]["fake"] = {{"hang", "move"}};
  std::ofstream(config) << doc.dump();
  NotifySocket notify(dir / "notify.sock");
  const auto started = start_notifying(dir, "400000");
  test::DaemonProcess& daemon = *started;
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  ASSERT_TRUE(notify.wait_for("WATCHDOG=1", 5s)) << "never fed while the loop turned";
  ASSERT_TRUE(daemon.process().wait_for_output("the watchdog is no longer fed", 15s))
      << daemon.process().output();
  const auto count_fed = [&] {
    const auto messages = notify.messages();
    return std::count_if(messages.begin(), messages.end(), [](const std::string& m) {
      return m.find("WATCHDOG=1") != std::string::npos;
    });
  };
  const auto fed = count_fed();
  // Five watchdog periods (200 ms each): a fed watchdog would have had about five more.
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(count_fed(), fed) << "fed while the loop is hung";
  const auto health = test::http(daemon.port(), "GET", "/api/v1/health", {}, "");
  EXPECT_EQ(health.status, 503);
  EXPECT_EQ(health.json().at("loop"), "stalled");
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/config").status, 200);
  EXPECT_TRUE(daemon.process().running());
  const auto t0 = std::chrono::steady_clock::now();
  daemon.process().signal(SIGTERM);
  const auto code = daemon.process().wait_exit(10s);
  ASSERT_TRUE(code.has_value()) << "still running 10 s after SIGTERM, waiting for a hung loop";
  EXPECT_EQ(*code, 1);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
  EXPECT_NE(daemon.process().output().find("exiting without it"), std::string::npos)
      << daemon.process().output();
}

// SIGHUP re-reads the file; a bad file is refused and the running configuration kept.
TEST(PtzcovdLifecycle, SighupReloadsTheConfigFile) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = fresh_dir("sighup");
  const fs::path config = test::write_daemon_files(sim, dir);
  test::DaemonProcess daemon(dir);
  ASSERT_TRUE(daemon.ready()) << daemon.process().output();
  json doc = json::parse(test::slurp(config));
  doc["loop"]["tolerance_deg"] = 0.5;
  std::ofstream(config) << doc.dump();
  daemon.process().signal(SIGHUP);
  ASSERT_TRUE(daemon.process().wait_for_output("configuration reloaded", 10s));
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/config").json()["loop"]["tolerance_deg"],
            0.5);
  std::ofstream(config) << R"({"environment": 3})";
  daemon.process().signal(SIGHUP);
  ASSERT_TRUE(daemon.process().wait_for_output("reload refused", 10s));
  EXPECT_EQ(test::http(daemon.port(), "GET", "/api/v1/config").json()["loop"]["tolerance_deg"],
            0.5);
  EXPECT_TRUE(daemon.process().running());
}

TEST(PtzcovdLifecycle, CheckConfigListsEveryProblemByField) {
  const fs::path dir = fresh_dir("check");
  std::ofstream(dir / "bad.json")
      << R"({"environment": {"min": [0,0,0], "max": [1,1], "resolution": [2,2,2]},
    "model": {"sensing": "sideways"}, "density": {"base": -1}, "cameras": [{"id": "a b"}], "extra": 1,
    "tags": {"families": ["tag99h1"], "size_m": 0.35, "density": {"sigma": 0}}})";
  const auto bad = test::run({PTZCOVD_BIN, "--check-config", (dir / "bad.json").string()});
  EXPECT_EQ(bad.code, 2);
  for (const char* field : {"environment.max", "model.sensing", "density.base", "cameras[0].id",
                            "extra", "tags.families[0]: unknown AprilTag family \"tag99h1\""})
    EXPECT_NE(bad.err.find(field), std::string::npos) << field << " not in:\n" << bad.err;
  const auto good = test::run({PTZCOVD_BIN, "--check-config",
                               std::string(PTZCOV_SOURCE_DIR) + "/config/ptzcovd.example.json"});
  EXPECT_EQ(good.code, 0) << good.err;
  const auto usage = test::run({PTZCOVD_BIN, "--listen", "nowhere"});
  EXPECT_EQ(usage.code, 2);
  EXPECT_NE(usage.err.find("--listen"), std::string::npos);
}

// kill -9 in the middle of a stream of density writes: after a restart every acknowledged
// write is there and the state files are valid.
TEST(PtzcovdLifecycle, Kill9LosesNoAcknowledgedWrite) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = fresh_dir("kill9");
  test::write_daemon_files(sim, dir);
  std::set<std::string> acknowledged;
  {
    test::DaemonProcess daemon(dir);
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    std::atomic<bool> stop{false};
    std::mutex m;
    std::thread writer([&] {
      for (int k = 0; !stop; ++k) {
        const std::string body = "{\"mean\": [" + std::to_string(0.5 + 0.01 * (k % 400)) +
                                 ", 3, 0], \"sigma\": 0.4, \"weight\": 1}";
        const auto r = test::http(daemon.port(), "POST", "/api/v1/density/gaussians", body,
                                  test::kOperatorToken);
        if (r.status == 0) break;  // the daemon is gone
        if (r.status == 201) {
          std::lock_guard lock(m);
          acknowledged.insert(r.json()["id"].get<std::string>());
        }
        if (k > 900) break;  // the density's component limit is 1000
      }
    });
    std::this_thread::sleep_for(1500ms);
    ::kill(daemon.process().pid(), SIGKILL);
    stop = true;
    writer.join();
    daemon.process().kill();
  }
  ASSERT_GT(acknowledged.size(), 5u) << "too few writes to test anything";
  {
    // Taking the directory's lock also shows that the killed daemon left none behind.
    const daemon::StateStore store(dir / "state");
    const auto loaded = store.load(daemon::kAcceptedDocument);
    EXPECT_TRUE(loaded.doc.has_value());
    EXPECT_TRUE(loaded.problem.empty()) << loaded.problem;
    EXPECT_FALSE(loaded.from_backup);
  }
  test::DaemonProcess again(dir, "ptzcovd-again");
  ASSERT_TRUE(again.ready()) << again.process().output();
  const json density =
      test::http(again.port(), "GET", "/api/v1/density", {}, test::kViewerToken).json();
  std::set<std::string> present;
  for (const auto& g : density["gaussians"]) present.insert(g["id"].get<std::string>());
  for (const auto& id : acknowledged)
    EXPECT_TRUE(present.count(id)) << id << " was acknowledged but lost";
}

// A restart (SIGTERM, start again) restores the API's changes to density and configuration.
TEST(PtzcovdLifecycle, RestartRestoresDensityAndConfig) {
  test::CamsimProcess sim(PTZCOV_BIN, kScene);
  ASSERT_TRUE(sim.ready());
  const fs::path dir = fresh_dir("restart");
  test::write_daemon_files(sim, dir);
  json density, config;
  {
    test::DaemonProcess daemon(dir);
    ASSERT_TRUE(daemon.ready()) << daemon.process().output();
    ASSERT_EQ(test::http(
                  daemon.port(), "PUT", "/api/v1/density",
                  R"({"base": 0.3, "gaussians": [{"mean": [1, 5, 0], "sigma": 0.7, "weight": 9}]})",
                  test::kOperatorToken)
                  .status,
              200);
    json cam = test::http(daemon.port(), "GET", "/api/v1/cameras/cam2").json();
    cam["sigma"] = 0.9;
    ASSERT_EQ(test::http(daemon.port(), "PUT", "/api/v1/cameras/cam2", cam.dump()).status, 200);
    density = test::http(daemon.port(), "GET", "/api/v1/density").json();
    config = test::http(daemon.port(), "GET", "/api/v1/config").json();
    daemon.process().signal(SIGTERM);
    ASSERT_EQ(daemon.process().wait_exit(10s), 0);
  }
  test::DaemonProcess again(dir, "ptzcovd-again");
  ASSERT_TRUE(again.ready()) << again.process().output();
  EXPECT_EQ(test::http(again.port(), "GET", "/api/v1/density").json(), density);
  EXPECT_EQ(test::http(again.port(), "GET", "/api/v1/config").json(), config);
  EXPECT_EQ(config["cameras"][1]["sigma"], 0.9);
}

}  // namespace
}  // namespace ptzcov
