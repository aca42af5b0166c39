// The camera drivers' logging hook: a callback the owner plugs in (the daemon sends it to its log).
#pragma once

#include <functional>
#include <string_view>

namespace ptzcov::http {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

// Called synchronously from the thread calling into the driver; must not call back into it.
using LogSink = std::function<void(LogLevel, std::string_view message)>;

}  // namespace ptzcov::http
