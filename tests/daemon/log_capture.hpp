// LogCapture: the daemon's log lines while it lives, instead of stderr (for assertions).
#pragma once

#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "ptzcov/daemon/log.hpp"

namespace ptzcov::test {

class LogCapture {
 public:
  LogCapture() {
    daemon::set_log_sink([this](daemon::LogLevel level, std::string_view message) {
      std::lock_guard lock(mutex_);
      lines_.emplace_back(level, std::string(message));
    });
  }
  ~LogCapture() { daemon::set_log_sink({}); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  std::vector<std::pair<daemon::LogLevel, std::string>> lines() const {
    std::lock_guard lock(mutex_);
    return lines_;
  }
  // Lines at `level` that start with `prefix` and contain `text`.
  int count(daemon::LogLevel level, const std::string& prefix, const std::string& text) const {
    int n = 0;
    for (const auto& [l, line] : lines()) {
      n += l == level && line.rfind(prefix, 0) == 0 && line.find(text) != std::string::npos;
    }
    return n;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::pair<daemon::LogLevel, std::string>> lines_;
};

}  // namespace ptzcov::test
