// DaemonOptions: ptzcovd's command line.
#pragma once

#include <optional>
#include <string>

#include "ptzcov/cli/args.hpp"
#include "ptzcov/daemon/log.hpp"

namespace ptzcov::daemon_cli {

struct DaemonOptions {
  std::string config_path;
  std::string state_dir;  // default: $STATE_DIRECTORY (systemd), else /var/lib/ptzcov
  std::optional<std::string> listen_host;
  std::optional<int> listen_port;
  std::string token_file;
  std::string web_root;        // overrides the config's api.web_root
  bool require_state = false;  // refuse to start on saved state that cannot be restored
  std::optional<daemon::LogLevel> log_level;  // --log-level; wins over the config's log.level
  bool check_only = false;                    // --check-config FILE
  bool help = false;
  bool version = false;
};

// Throws cli::UsageError naming the option and the reason.
DaemonOptions parse_options(cli::Args args);

extern const char* const kUsage;

}  // namespace ptzcov::daemon_cli
