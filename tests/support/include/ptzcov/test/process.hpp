// ChildProcess: a program a test starts, with its output in a log file; killed on destruction.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ptzcov::test {

// A file's whole content ("" when it cannot be read).
std::string slurp(const std::filesystem::path& path);

// A per-process scratch directory under the build's test-output directory (CTest runs tests as
// parallel processes, so names carry the pid).
std::filesystem::path scratch_dir(const std::string& name);

// scratch_dir(area) / name, emptied: a test's own state directory, the same on every run.
std::filesystem::path fresh_scratch_dir(const std::string& area, const std::string& name);

// The source tree's demo scene (config/demo-scene.json): three ceiling cameras, two tags.
std::string demo_scene_path();

class ChildProcess {
 public:
  // Starts argv[0] (a path) with stdout and stderr both going to `log` (truncated); with
  // `stdout_path`, stdout goes there instead and only stderr to `log`.
  ChildProcess(std::vector<std::string> argv, std::filesystem::path log,
               std::optional<std::filesystem::path> stdout_path = std::nullopt);
  ~ChildProcess();  // SIGKILL, then reaped
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const noexcept { return pid_; }
  bool started() const noexcept { return pid_ > 0; }
  const std::filesystem::path& log() const noexcept { return log_; }
  std::string output() const { return slurp(log_); }

  // Whether the log contains `needle` before `timeout`; false early when the process exits.
  bool wait_for_output(const std::string& needle, std::chrono::milliseconds timeout);
  // Still running (reaps it when it has exited).
  bool running();
  void signal(int sig) const;
  // The exit code (128 + signal when killed), or nothing when it is still running at `timeout`.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  void kill();  // SIGKILL and reap; safe to call twice

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

struct Outcome {
  int code = -1;  // exit code, 128 + signal, or -1 when it could not be started
  std::string out, err;
};

// Runs a program to completion with stdout and stderr captured separately.
Outcome run(std::vector<std::string> argv);

}  // namespace ptzcov::test
