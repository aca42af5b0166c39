// StateStore: atomic saves, the previous good copy, detection of torn and corrupt files, and
// no acknowledged save lost when the writing process is killed with SIGKILL.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "ptzcov/daemon/state_store.hpp"

namespace ptzcov {
namespace {

namespace fs = std::filesystem;
using daemon::StateStore;
using nlohmann::json;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::path(PTZCOV_TEST_OUTPUT) / "state_store" / (name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(StateStore, RoundTripsAndKeepsThePreviousCopy) {
  StateStore store(fresh_dir("roundtrip"));
  EXPECT_FALSE(store.load("density").doc.has_value());
  EXPECT_TRUE(store.load("density").problem.empty());
  store.save("density", {{"base", 1.0}});
  store.save("density", {{"base", 2.0}});
  const auto loaded = store.load("density");
  ASSERT_TRUE(loaded.doc);
  EXPECT_EQ((*loaded.doc)["base"], 2.0);
  EXPECT_FALSE(loaded.from_backup);
  std::string problem;
  const auto prev = daemon::decode_state(slurp(store.dir() / "density.json.prev"), problem);
  ASSERT_TRUE(prev) << problem;
  EXPECT_EQ((*prev)["base"], 1.0);
  EXPECT_FALSE(fs::exists(store.dir() / "density.json.tmp"));
}

TEST(StateStore, TruncatedFileIsReportedAndThePreviousCopyUsed) {
  StateStore store(fresh_dir("truncated"));
  store.save("config", {{"version", 1}});
  store.save("config", {{"version", 2}, {"pad", std::string(500, 'x')}});
  const std::string full = slurp(store.dir() / "config.json");
  std::ofstream(store.dir() / "config.json", std::ios::binary | std::ios::trunc)
      << full.substr(0, full.size() / 2);
  const auto loaded = store.load("config");
  ASSERT_TRUE(loaded.doc);
  EXPECT_TRUE(loaded.from_backup);
  EXPECT_EQ((*loaded.doc)["version"], 1);
  EXPECT_NE(loaded.problem.find("truncated"), std::string::npos) << loaded.problem;
}

TEST(StateStore, FlippedByteIsDetected) {
  std::string problem;
  std::string bytes = daemon::encode_state({{"weight", 10}});
  ASSERT_TRUE(daemon::decode_state(bytes, problem));
  bytes[bytes.size() - 4] ^= 0x04;
  EXPECT_FALSE(daemon::decode_state(bytes, problem));
  EXPECT_NE(problem.find("checksum"), std::string::npos) << problem;
  EXPECT_FALSE(daemon::decode_state("{\"weight\": 10}", problem));
  EXPECT_NE(problem.find("header"), std::string::npos) << problem;
}

TEST(StateStore, BothCopiesBadMeansNoDocumentAndBothProblems) {
  StateStore store(fresh_dir("bothbad"));
  store.save("tokens", json::array());
  store.save("tokens", json::array({1}));
  std::ofstream(store.dir() / "tokens.json", std::ios::trunc) << "garbage";
  std::ofstream(store.dir() / "tokens.json.prev", std::ios::trunc) << "";
  const auto loaded = store.load("tokens");
  EXPECT_FALSE(loaded.doc);
  EXPECT_NE(loaded.problem.find("tokens.json:"), std::string::npos) << loaded.problem;
  EXPECT_NE(loaded.problem.find("tokens.json.prev:"), std::string::npos) << loaded.problem;
  EXPECT_EQ(loaded.bad_files,
            (std::vector<fs::path>{store.dir() / "tokens.json", store.dir() / "tokens.json.prev"}));
}

// Set aside, a bad file keeps its bytes under a new name no document uses; removed, a document
// and its backup are gone.
TEST(StateStore, SetAsideKeepsTheBytesAndRemoveTakesBothCopies) {
  StateStore store(fresh_dir("aside"));
  std::ofstream(store.dir() / "accepted.json", std::ios::trunc) << "garbage";
  const fs::path first = store.set_aside(store.dir() / "accepted.json");
  std::ofstream(store.dir() / "accepted.json", std::ios::trunc) << "more garbage";
  const fs::path second = store.set_aside(store.dir() / "accepted.json");
  EXPECT_NE(first, second);
  EXPECT_EQ(first.filename().string().rfind("accepted.json.unusable-2", 0), 0u) << first;
  EXPECT_EQ(slurp(first), "garbage");
  EXPECT_EQ(slurp(second), "more garbage");
  EXPECT_FALSE(fs::exists(store.dir() / "accepted.json"));
  EXPECT_FALSE(store.load("accepted").doc);
  EXPECT_THROW(store.set_aside(store.dir() / "accepted.json"), daemon::StoreError);

  store.save("config", {{"v", 1}});
  store.save("config", {{"v", 2}});
  EXPECT_TRUE(store.remove("config"));
  EXPECT_FALSE(fs::exists(store.dir() / "config.json"));
  EXPECT_FALSE(fs::exists(store.dir() / "config.json.prev"));
  EXPECT_FALSE(store.remove("config"));
}

TEST(StateStore, FailedSaveThrowsAndLeavesTheStateAlone) {
  StateStore store(fresh_dir("failed"));
  store.save("density", {{"base", 1.0}});
  fs::create_directories(store.dir() / "density.json.tmp");  // the temporary cannot be created
  EXPECT_THROW(store.save("density", {{"base", 9.0}}), daemon::StoreError);
  EXPECT_EQ((*store.load("density").doc)["base"], 1.0);
  EXPECT_THROW(store.save("../escape", json::object()), daemon::StoreError);
  EXPECT_THROW(store.save("", json::object()), daemon::StoreError);
}

// A child saves an increasing counter and reports each save after it returned; the parent
// kills it with SIGKILL at a random moment. Every reported save must be found, intact.
TEST(StateStore, SigkillNeverLosesAnAcknowledgedSave) {
  const fs::path dir = fresh_dir("sigkill");
  std::mt19937 rng(5);
  for (int round = 0; round < 12; ++round) {
    int pipefd[2];
    ASSERT_EQ(::pipe(pipefd), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(pipefd[0]);
      StateStore store(dir);
      const auto start = store.load("density");
      int k = start.doc ? (*start.doc)["k"].get<int>() : 0;
      for (;;) {
        ++k;
        store.save("density",
                   {{"k", k}, {"pad", std::string(static_cast<std::size_t>(k % 4000), 'p')}});
        if (::write(pipefd[1], &k, sizeof k) != sizeof k) ::_exit(3);
      }
    }
    ::close(pipefd[1]);
    int acked = 0, k = 0;
    // Kill only after a first acknowledged save, at a random moment in the stream of saves.
    ASSERT_EQ(::read(pipefd[0], &acked, sizeof acked), static_cast<ssize_t>(sizeof acked));
    std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 50));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    while (::read(pipefd[0], &k, sizeof k) == sizeof k) acked = k;
    ::close(pipefd[0]);
    const auto loaded = StateStore(dir).load("density");
    ASSERT_TRUE(loaded.doc) << loaded.problem;
    EXPECT_FALSE(loaded.from_backup) << loaded.problem;
    EXPECT_GE((*loaded.doc)["k"].get<int>(), acked) << "round " << round;
  }
}

}  // namespace
}  // namespace ptzcov
