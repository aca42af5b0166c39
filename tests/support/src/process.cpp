#include "ptzcov/test/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace ptzcov::test {
namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch_dir(const std::string& name) {
  const fs::path dir =
      fs::path(PTZCOV_TEST_OUTPUT) / name / std::to_string(static_cast<long>(::getpid()));
  fs::create_directories(dir);
  return dir;
}

fs::path fresh_scratch_dir(const std::string& area, const std::string& name) {
  const fs::path dir = scratch_dir(area) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string demo_scene_path() {
  return std::string(PTZCOV_SOURCE_DIR) + "/config/demo-scene.json";
}

namespace {

int decode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

pid_t spawn(std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out == err) {
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  } else {
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv, fs::path log,
                           std::optional<fs::path> stdout_path)
    : log_(std::move(log)) {
  pid_ = spawn(argv, stdout_path.value_or(log_), log_);
}

ChildProcess::~ChildProcess() {
  kill();
}

bool ChildProcess::running() {
  if (pid_ <= 0) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    exit_code_ = decode(status);
    pid_ = -1;
    return false;
  }
  return true;
}

bool ChildProcess::wait_for_output(const std::string& needle, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (output().find(needle) != std::string::npos) return true;
    if (!running() || std::chrono::steady_clock::now() > end) {
      return output().find(needle) != std::string::npos;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void ChildProcess::signal(int sig) const {
  if (pid_ > 0) ::kill(pid_, sig);
}

std::optional<int> ChildProcess::wait_exit(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() > end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return exit_code_;
}

void ChildProcess::kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  exit_code_ = decode(status);
  pid_ = -1;
}

Outcome run(std::vector<std::string> argv) {
  static int counter = 0;
  const fs::path dir = scratch_dir("run");
  const std::string tag = std::to_string(counter++);
  const fs::path out = dir / ("out-" + tag + ".txt");
  const fs::path err = dir / ("err-" + tag + ".txt");
  const pid_t pid = spawn(argv, out, err);
  if (pid <= 0) return {};
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {decode(status), slurp(out), slurp(err)};
}

}  // namespace ptzcov::test
