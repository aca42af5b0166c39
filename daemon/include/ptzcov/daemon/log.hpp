// Log: ptzcovd's leveled lines on stderr; under systemd they carry journald's <N> priority.
#pragma once

#include <functional>
#include <string_view>

namespace ptzcov::daemon {

enum class LogLevel { kError = 3, kWarning = 4, kInfo = 6, kDebug = 7 };

// Lines below the threshold are dropped (default kInfo; PTZCOV_LOG_LEVEL=debug|info|warning|error).
void set_log_threshold(LogLevel level) noexcept;
void log(LogLevel level, std::string_view message);

// Where lines go instead of stderr, e.g. a test's capture; an empty sink restores stderr. Called
// for the lines that pass the threshold, one at a time (under the log's lock), from any thread.
using LogSink = std::function<void(LogLevel, std::string_view message)>;
void set_log_sink(LogSink sink);

inline void log_error(std::string_view m) {
  log(LogLevel::kError, m);
}
inline void log_warning(std::string_view m) {
  log(LogLevel::kWarning, m);
}
inline void log_info(std::string_view m) {
  log(LogLevel::kInfo, m);
}
inline void log_debug(std::string_view m) {
  log(LogLevel::kDebug, m);
}

}  // namespace ptzcov::daemon
