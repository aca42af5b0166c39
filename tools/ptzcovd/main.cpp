// ptzcovd: the PTZ coverage service: the control loop on the cameras, the REST/WebSocket API and
// the dashboard, in one foreground process with systemd's lifecycle.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <future>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "options.hpp"
#include "ptzcov/api/server.hpp"
#include "ptzcov/cli/args.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/daemon/log.hpp"
#include "ptzcov/daemon/service.hpp"
#include "ptzcov/daemon/state_store.hpp"
#include "ptzcov/fields/reader.hpp"
#include "secrets.hpp"
#include "systemd.hpp"

namespace {

using namespace ptzcov;
using daemon::log_error;
using daemon::log_info;
using daemon::log_notice;
using daemon::log_warning;

// Signal handlers only set these; the main thread acts on them. A process-directed signal runs
// its handler on whichever thread the kernel picks (a loop worker, an API thread), so a
// volatile sig_atomic_t read by the main thread would be a data race; a lock-free atomic is
// both async-signal-safe and a proper cross-thread flag.
static_assert(std::atomic<bool>::is_always_lock_free);
std::atomic<bool> stop_requested{false};
std::atomic<bool> reload_requested{false};

extern "C" void on_stop(int) {
  stop_requested.store(true);
}
extern "C" void on_reload(int) {
  reload_requested.store(true);
}

void install_signal_handlers() {
  struct sigaction sa {};
  sigemptyset(&sa.sa_mask);
  sa.sa_handler = on_stop;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  sa.sa_handler = on_reload;
  sigaction(SIGHUP, &sa, nullptr);
  sa.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &sa, nullptr);  // a peer closing mid-write is an error code, not a death
}

// Stops the loop, waiting as long as it shows progress. A loop hung in a driver call that ignores
// its deadline would never be joined: once it is stalled (the watchdog's test), the process exits
// without it; every acknowledged write is already durable in the state directory.
int stop_or_abandon(daemon::Service& service) {
  auto stopped = std::make_shared<std::promise<void>>();
  auto done = stopped->get_future();
  std::thread stopper([&service, stopped] {
    service.stop();
    stopped->set_value();
  });
  while (done.wait_for(std::chrono::milliseconds(50)) == std::future_status::timeout) {
    if (service.loop_health() != daemon::Service::LoopHealth::kStalled) continue;
    log_error(
        "the control loop is hung (in a camera call that ignores its deadline); exiting "
        "without it");
    stopper.detach();
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(1);  // destructors would wait for the hung thread, or terminate on it
  }
  stopper.join();
  log_info("stopped");
  return 0;
}

std::optional<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void print_problems(const std::string& path, const daemon::ConfigError& e) {
  for (const auto& p : e.problems())
    std::cerr << "ptzcovd: " << path << ": " << p.field << ": " << p.reason << "\n";
}

// The configuration file as a document, checked. Exits the process (2) on any problem.
nlohmann::json load_config_or_exit(const std::string& path) {
  const auto text = read_file(path);
  if (!text) {
    std::cerr << "ptzcovd: " << path << ": cannot read the config file\n";
    std::exit(2);
  }
  nlohmann::json doc;
  try {
    doc = fields::parse(*text, path, /*comments=*/true);
  } catch (const fields::FieldError& e) {
    std::cerr << "ptzcovd: " << e.what() << "\n";
    std::exit(2);
  }
  try {
    (void)daemon::parse_config(doc);
  } catch (const daemon::ConfigError& e) {
    print_problems(path, e);
    std::exit(2);
  }
  return doc;
}

std::string status_line(const daemon::ServiceMetrics& m) {
  char h[32];
  std::snprintf(h, sizeof h, "%.6g", m.H);
  return "iteration " + std::to_string(m.iterations) + ", H " + h + ", " +
         std::to_string(m.cameras_online) + "/" + std::to_string(m.cameras_total) +
         " cameras online, " +
         (m.paused      ? "paused"
          : m.converged ? "at rest"
                        : "moving");
}

// The token file's whole set; throws std::runtime_error naming the file (and line).
daemon::TokenStore read_token_file(const std::string& path) {
  const auto text = read_file(path);
  if (!text) throw std::runtime_error(path + ": cannot read the token file");
  daemon::TokenStore tokens;
  try {
    tokens.add_from_text(*text, path);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  if (const std::size_t plain = tokens.plain_count()) {
    log_warning(path + ": " + std::to_string(plain) +
                " plain tokens (\"ROLE TOKEN\" lines): the tokens themselves are at rest in the "
                "file; make new ones with `ptzcov token new` (hashes only) and remove these lines");
  }
  return tokens;
}

// PTZCOV_LOG_LEVEL's, else info: the level when neither --log-level nor log.level is given.
daemon::LogLevel base_log_level = daemon::LogLevel::kInfo;

// The threshold: --log-level, else the config's log.level, else base_log_level (also when a
// reloaded file no longer has log.level).
void apply_log_level(const daemon_cli::DaemonOptions& o, const daemon::DaemonConfig& config) {
  daemon::set_log_threshold(o.log_level.value_or(config.log_level.value_or(base_log_level)));
}

// SIGHUP: the file's set replaces the running one, so that a token taken out of it is refused;
// a file that cannot be read or parsed is refused whole and the running set stays.
void reload_tokens(daemon::Service& service, const std::string& path) {
  if (path.empty()) return;
  try {
    daemon::TokenStore tokens = read_token_file(path);
    const std::size_t count = tokens.entries().size();
    service.set_tokens(std::move(tokens));
    log_info("reload: " + std::to_string(count) + " API tokens from " + path);
  } catch (const std::runtime_error& e) {
    log_error(std::string("reload: ") + e.what() + "; the running tokens are kept");
  }
}

int run(const daemon_cli::DaemonOptions& o) {
  nlohmann::json doc = load_config_or_exit(o.config_path);
  const daemon::DaemonConfig config = daemon::parse_config(doc);
  apply_log_level(o, config);
  if (o.check_only) {
    std::cout << o.config_path << ": OK (" << config.cameras.size() << " cameras, "
              << config.grid.cell_count() << " cells)\n";
    return 0;
  }
  daemon::Service::Options so;
  so.config_path = o.config_path;
  so.state_dir = o.state_dir;
  so.require_restore = o.require_state;
  std::string tls_key = config.api.tls_key;
  daemon_cli::warn_about_secrets(o.config_path, o.token_file, tls_key);
  if (!o.token_file.empty()) {
    try {
      so.tokens = read_token_file(o.token_file);
    } catch (const std::runtime_error& e) {
      std::cerr << "ptzcovd: " << e.what() << "\n";
      return 2;
    }
  }
  install_signal_handlers();
  std::optional<daemon::Service> service;
  try {
    service.emplace(doc, std::move(so));
  } catch (const daemon::ConfigError& e) {
    print_problems(o.config_path, e);
    return 2;
  } catch (const std::exception& e) {
    log_error(std::string("cannot start: ") + e.what());
    return 1;
  }
  if (!service->has_tokens()) {
    log_warning(
        "no API tokens: every request but /health and the dashboard's files gets 401 "
        "(start with --token-file)");
  }
  api::ServerOptions server_options = api::options_from(service->api_config());
  if (o.listen_host) server_options.host = *o.listen_host;
  if (o.listen_port) server_options.port = *o.listen_port;
  if (!o.web_root.empty()) server_options.web_root = o.web_root;
  api::Server server(*service, server_options);
  try {
    server.start();
  } catch (const std::exception& e) {
    log_error(std::string("cannot listen: ") + e.what());
    return 1;
  }
  service->start();
  const bool tls = !server_options.tls_certificate.empty();
  const std::string host = server_options.host.find(':') != std::string::npos
                               ? "[" + server_options.host + "]"
                               : server_options.host;
  const std::string url = std::string(tls ? "https" : "http") + "://" + host + ":" +
                          std::to_string(server.port()) + "/";
  // A notice: printed at every log level, as operators and scripts wait for it.
  log_notice("listening on " + url + " (API " + url + "api/v1/, dashboard " + url + ")");
  daemon_cli::notify_ready("listening on " + url);

  const auto watchdog = daemon_cli::watchdog_period();
  auto next_watchdog = std::chrono::steady_clock::now();
  auto next_status = std::chrono::steady_clock::now();
  std::string last_status;
  bool watchdog_withheld = false;
  while (!stop_requested) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto now = std::chrono::steady_clock::now();
    if (reload_requested.exchange(false)) {
      daemon_cli::notify_reloading();
      try {
        service->reload();
        // The reload accepted the file: its log level (unless --log-level) and TLS key path.
        const daemon::DaemonConfig reloaded = daemon::load_config_file(o.config_path);
        apply_log_level(o, reloaded);
        tls_key = reloaded.api.tls_key;
      } catch (const daemon::ConfigError& e) {
        for (const auto& p : e.problems())
          log_error("reload: " + o.config_path + ": " + p.field + ": " + p.reason);
        log_error("reload refused; the running configuration is kept");
      } catch (const std::exception& e) {
        log_error(std::string("reload failed: ") + e.what());
      }
      reload_tokens(*service, o.token_file);
      daemon_cli::warn_about_secrets(o.config_path, o.token_file, tls_key);
      daemon_cli::notify_ready(status_line(service->metrics()));
    }
    // The watchdog is fed only while the loop proves progress: a hung loop (a driver call that
    // ignores its deadline, a deadlock) gets the service restarted instead of left frozen.
    if (watchdog && now >= next_watchdog) {
      if (service->loop_responsive()) {
        daemon_cli::notify_watchdog();
        watchdog_withheld = false;
      } else if (!watchdog_withheld) {
        log_error("the control loop shows no progress; the watchdog is no longer fed");
        watchdog_withheld = true;
      }
      next_watchdog = now + *watchdog;
    }
    if (now >= next_status) {
      const std::string status = status_line(service->metrics());
      if (status != last_status) daemon_cli::notify_status(status);
      last_status = status;
      next_status = now + std::chrono::seconds(2);
    }
  }
  daemon_cli::notify_stopping();
  log_info("stopping");
  server.stop();
  return stop_or_abandon(*service);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string_view> args(argv + 1, argv + argc);
  daemon_cli::DaemonOptions options;
  try {
    options = daemon_cli::parse_options(args);
  } catch (const cli::UsageError& e) {
    std::cerr << "ptzcovd: " << e.what() << "\n(ptzcovd --help for usage)\n";
    return 2;
  }
  if (options.help) {
    std::cout << daemon_cli::kUsage;
    return 0;
  }
  if (options.version) {
    std::cout << "ptzcovd " << PTZCOV_VERSION << "\n";
    return 0;
  }
  if (const char* level = std::getenv("PTZCOV_LOG_LEVEL")) {
    base_log_level = daemon::log_level_from_string(level).value_or(daemon::LogLevel::kInfo);
    daemon::set_log_threshold(base_log_level);
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    log_error(std::string("fatal: ") + e.what());
    return 1;
  }
}
