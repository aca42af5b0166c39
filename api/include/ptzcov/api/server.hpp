// Server: ptzcovd's REST and WebSocket API (HTTP/1.1 over Boost.Beast, optional TLS), a thin
// layer over daemon::Service: it parses requests, checks tokens and limits, calls the Service
// and serializes what it returns.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "ptzcov/api/install_dirs.hpp"  // kDefaultWebRoot
#include "ptzcov/daemon/config.hpp"

namespace ptzcov::daemon {
class Service;
}

namespace ptzcov::api {

// The configuration's "api" section (daemon::ApiConfig: the listener, its limits, TLS, and
// web_root, whose empty value here means no static files: 404), plus what only the server sets.
struct ServerOptions : daemon::ApiConfig {
  int threads = 2;                // I/O threads, and as many for the handlers
  std::size_t ws_max_queue = 64;  // a WebSocket client with more messages unsent is dropped
  // SO_SNDBUF of stream connections. Fixed rather than autotuned (up to 4 MiB on Linux) so that a
  // stalled client holds little kernel memory and reaches ws_max_queue soon; 0: kernel default.
  int ws_send_buffer_bytes = 256 << 10;
  // /coverage's renders run on render_threads threads of their own, never on the handler pool;
  // beyond render_queue distinct renders waiting, a request for another one gets 503 with
  // Retry-After. Identical requests share a render, and a PNG is drawn once per publication and
  // width.
  int render_threads = 1;
  std::size_t render_queue = 4;
  // The JSON raster's most cells: a larger site is sampled on a coarser grid (?max_cells lowers
  // it further). Service::kDefaultMaxRasterCells.
  std::int64_t max_raster_cells = 1'000'000;
};

// The configuration's "api" section as server options (web_root defaults to kDefaultWebRoot).
// Port 0 asks for an ephemeral port (see Server::port()); beyond max_connections new connections
// get 503 (TLS: closed) at once.
ServerOptions options_from(const daemon::ApiConfig& api);

class Server {
 public:
  // `service` must outlive the Server.
  Server(daemon::Service& service, ServerOptions options);
  ~Server();  // stop()
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds and listens (synchronously), then starts the threads; returns once connections are
  // accepted. Throws std::runtime_error naming host:port (or the TLS file) on failure, and
  // std::logic_error when called twice.
  void start();
  unsigned short port() const;  // the bound port, valid after start()
  // Closes the listener and every session (WebSocket subscribers are unsubscribed first), waits
  // for running handlers, joins the threads. Safe to call twice and before start().
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptzcov::api
