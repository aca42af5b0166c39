// Secrets at rest: whether a file holding secrets (the config's camera passwords, the token
// file, the TLS key) can be read or changed by more than the daemon's user and group.
#pragma once

#include <optional>
#include <string>

namespace ptzcov::daemon_cli {

// The warning for `path` (described as `what`, e.g. "the token file"), or nothing when the file
// is fine or cannot be stat()ed (reading it reports that). Too open: any bit for others, group
// write, or group read by a group that is not the process's effective group. So 0640
// root:ptzcov read by a daemon running as group ptzcov is fine, and 0644 is not.
std::optional<std::string> secret_file_warning(const std::string& path, const std::string& what);

// Logs secret_file_warning for each non-empty path (log_warning, one line each).
void warn_about_secrets(const std::string& config_path, const std::string& token_file,
                        const std::string& tls_key);

}  // namespace ptzcov::daemon_cli
