// Log: ptzcovd's leveled lines on stderr; under systemd they carry journald's <N> priority.
#pragma once

#include <string_view>

namespace ptzcov::daemon {

enum class LogLevel { kError = 3, kWarning = 4, kInfo = 6, kDebug = 7 };

// Lines below the threshold are dropped (default kInfo; PTZCOV_LOG_LEVEL=debug|info|warning|error).
void set_log_threshold(LogLevel level) noexcept;
void log(LogLevel level, std::string_view message);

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
