// Systemd: the service manager's notifications (sd_notify); no-ops when not run by systemd.
#pragma once

#include <chrono>
#include <optional>
#include <string>

namespace ptzcov::daemon_cli {

void notify_ready(const std::string& status);
void notify_reloading();
void notify_stopping();
void notify_status(const std::string& status);
void notify_watchdog();
// Half the watchdog interval systemd asks for (WATCHDOG_USEC), when it asks.
std::optional<std::chrono::microseconds> watchdog_period();

}  // namespace ptzcov::daemon_cli
