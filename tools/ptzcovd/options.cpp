#include "options.hpp"

#include <charconv>
#include <cstdlib>

#include "ptzcov/cli/args.hpp"

namespace ptzcov::daemon_cli {

const char* const kUsage =
    "usage: ptzcovd --config FILE [--state-dir DIR] [--listen HOST:PORT] [--token-file FILE]\n"
    "               [--web-root DIR] [--require-state] [--log-level LEVEL]\n"
    "       ptzcovd --check-config FILE\n"
    "\n"
    "Runs the PTZ coverage service in the foreground (systemd supervises it).\n"
    "  --config FILE       the configuration (JSON with comments; see ptzcovd.example.json)\n"
    "  --state-dir DIR     where accepted API changes persist (default: $STATE_DIRECTORY,\n"
    "                      else /var/lib/ptzcov)\n"
    "  --listen HOST:PORT  the API's address, overriding the config (port 0: any free port)\n"
    "  --token-file FILE   the API's tokens, lines \"ROLE sha256:HASH [ID]\" as `ptzcov token "
    "new`\n"
    "                      writes them (ROLE: viewer, operator, admin), or the old \"ROLE TOKEN\"\n"
    "                      (warned about: the token at rest); exactly these authenticate;\n"
    "                      SIGHUP re-reads it\n"
    "  --web-root DIR      the dashboard's files, overriding the config\n"
    "  --require-state     refuse to start (exit 1, nothing changed) when saved state exists but\n"
    "                      cannot be restored; without it such files are kept aside as\n"
    "                      FILE.unusable-TIME and the config file's part runs\n"
    "  --log-level LEVEL   error, warning, info or debug (default: the config's log.level, else\n"
    "                      $PTZCOV_LOG_LEVEL, else info); the \"listening on\" line is always\n"
    "                      printed\n"
    "  --check-config FILE validate and exit: 0, or 2 with every problem listed by field\n"
    "Signals: SIGHUP reloads the config file and the token file; SIGTERM and SIGINT stop\n"
    "cleanly.\n";

namespace {

std::pair<std::string, int> parse_listen(const std::string& text) {
  std::string host;
  std::string port;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      throw cli::UsageError("--listen: expected [IPV6]:PORT");
    }
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0)
      throw cli::UsageError("--listen: expected HOST:PORT");
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  int p = -1;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), p);
  if (ec != std::errc() || end != port.data() + port.size() || p < 0 || p > 65535) {
    throw cli::UsageError("--listen: the port must be 0 to 65535, not \"" + port + "\"");
  }
  return {host, p};
}

}  // namespace

DaemonOptions parse_options(cli::Args args) {
  const cli::ArgReader r(args,
                         {"--config", "--state-dir", "--listen", "--token-file", "--web-root",
                          "--check-config", "--log-level"},
                         {"--help", "--version", "--require-state"});
  DaemonOptions o;
  o.help = r.has("--help");
  o.version = r.has("--version");
  if (o.help || o.version) return o;
  if (!r.positional().empty()) {
    throw cli::UsageError("unexpected argument \"" + r.positional().front() + "\"");
  }
  if (const auto l = r.value("--log-level")) {
    o.log_level = daemon::log_level_from_string(*l);
    if (!o.log_level) {
      throw cli::UsageError("--log-level: expected error, warning, info or debug, not \"" + *l +
                            "\"");
    }
  }
  if (const auto c = r.value("--check-config")) {
    o.check_only = true;
    o.config_path = *c;
    return o;
  }
  if (const auto d = r.value("--state-dir")) {
    o.state_dir = *d;
  } else if (const char* env = std::getenv("STATE_DIRECTORY"); env && *env) {
    o.state_dir = env;  // systemd's StateDirectory=; the first entry when several
    if (const auto colon = o.state_dir.find(':'); colon != std::string::npos)
      o.state_dir.resize(colon);
  } else {
    o.state_dir = "/var/lib/ptzcov";
  }
  if (const auto l = r.value("--listen")) {
    const auto [host, port] = parse_listen(*l);
    o.listen_host = host;
    o.listen_port = port;
  }
  const auto config = r.value("--config");
  if (!config) throw cli::UsageError("--config: missing (the configuration file)");
  o.config_path = *config;
  o.token_file = r.value("--token-file").value_or("");
  o.web_root = r.value("--web-root").value_or("");
  o.require_state = r.has("--require-state");
  return o;
}

}  // namespace ptzcov::daemon_cli
