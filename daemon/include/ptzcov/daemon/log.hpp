// Log: ptzcovd's leveled lines on stderr; under systemd they carry journald's <N> priority.
#pragma once

#include <functional>
#include <optional>
#include <string_view>

namespace ptzcov::daemon {

// kNotice (syslog's 5) is for the few lines operators and scripts wait for ("listening on ...",
// "stopped"): they are printed at every threshold, so that --log-level error still tells when
// the service is up.
enum class LogLevel { kError = 3, kWarning = 4, kNotice = 5, kInfo = 6, kDebug = 7 };

// "error", "warning", "info" or "debug" (what --log-level and the config's log.level take).
std::optional<LogLevel> log_level_from_string(std::string_view name) noexcept;

// Lines below the threshold are dropped (default kInfo; ptzcovd sets it from --log-level, the
// config's log.level or PTZCOV_LOG_LEVEL=debug|info|warning|error); notice lines never are.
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
inline void log_notice(std::string_view m) {
  log(LogLevel::kNotice, m);
}
inline void log_info(std::string_view m) {
  log(LogLevel::kInfo, m);
}
inline void log_debug(std::string_view m) {
  log(LogLevel::kDebug, m);
}

}  // namespace ptzcov::daemon
