#include "ptzcov/daemon/log.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

#include "ptzcov/drivers/printable.hpp"

namespace ptzcov::daemon {
namespace {

std::atomic<int> threshold{static_cast<int>(LogLevel::kInfo)};
constexpr std::size_t kMaxLogBytes = 16 << 10;  // a line; a whole problem list fits

// journald sets JOURNAL_STREAM for services whose stderr it reads; only then are the <N>
// prefixes wanted (on a terminal they are noise).
bool to_journal() {
  static const bool journal = std::getenv("JOURNAL_STREAM") != nullptr;
  return journal;
}

const char* name(LogLevel level) {
  switch (level) {
    case LogLevel::kError:
      return "error";
    case LogLevel::kWarning:
      return "warning";
    case LogLevel::kNotice:
      return "notice";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kDebug:
      return "debug";
  }
  return "info";
}

std::mutex& log_mutex() {
  static std::mutex m;
  return m;
}

LogSink& sink() {
  static LogSink s;  // guarded by log_mutex()
  return s;
}

}  // namespace

std::optional<LogLevel> log_level_from_string(std::string_view level) noexcept {
  if (level == "error") return LogLevel::kError;
  if (level == "warning") return LogLevel::kWarning;
  if (level == "info") return LogLevel::kInfo;
  if (level == "debug") return LogLevel::kDebug;
  return std::nullopt;
}

void set_log_threshold(LogLevel level) noexcept {
  threshold.store(static_cast<int>(level));
}

void set_log_sink(LogSink s) {
  std::lock_guard lock(log_mutex());
  sink() = std::move(s);
}

void log(LogLevel level, std::string_view raw) {
  if (level != LogLevel::kNotice && static_cast<int>(level) > threshold.load()) return;
  // One line per message whatever it quotes: a newline in a camera's text must not start a line
  // of its own (under journald, "\n<0>..." would be an emergency).
  const std::string message = drivers::printable(raw, kMaxLogBytes);
  // One write per line, under the lock, so that lines from different threads never interleave.
  std::lock_guard lock(log_mutex());
  if (sink()) {
    sink()(level, message);
    return;
  }
  std::string line;
  if (to_journal()) line = "<" + std::to_string(static_cast<int>(level)) + ">";
  line += name(level);
  line += ": ";
  line += message;
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

}  // namespace ptzcov::daemon
