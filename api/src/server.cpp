// Server: owns the I/O context, its threads and the handler pool; start() binds synchronously
// so that a taken port is an exception, not a log line; stop() unwinds in the order that lets
// every session end cleanly (listener, sessions and subscriptions, handlers, threads).
#include "ptzcov/api/server.hpp"

#include <filesystem>
#include <stdexcept>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl/context.hpp>
#include <boost/asio/thread_pool.hpp>

#include "listener.hpp"
#include "ptzcov/daemon/log.hpp"
#include "sessions.hpp"

namespace ptzcov::api {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

// How long stop() lets closed sessions finish their handlers before stopping the context.
constexpr auto kStopGrace = std::chrono::seconds(3);

std::string where(const std::string& host, int port) {
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

void check(const ServerOptions& o) {
  std::string problems;
  for (const auto& p : o.problems()) problems += "; " + p.field + ": " + p.reason;
  if (o.threads < 1) problems += "; threads: must be at least 1";
  if (o.ws_max_queue < 1) problems += "; ws_max_queue: must be at least 1";
  if (o.ws_send_buffer_bytes < 0) problems += "; ws_send_buffer_bytes: must not be negative";
  if (o.render_threads < 1) problems += "; render_threads: must be at least 1";
  if (o.render_queue < 1) problems += "; render_queue: must be at least 1";
  if (o.max_raster_cells < 1) problems += "; max_raster_cells: must be at least 1";
  if (!problems.empty()) throw std::runtime_error("api options: " + problems.substr(2));
}

std::unique_ptr<asio::ssl::context> tls_context(const ServerOptions& o) {
  if (o.tls_certificate.empty()) return nullptr;
  auto ctx = std::make_unique<asio::ssl::context>(asio::ssl::context::tls_server);
  ctx->set_options(asio::ssl::context::default_workarounds | asio::ssl::context::no_sslv2 |
                   asio::ssl::context::no_sslv3 | asio::ssl::context::no_tlsv1 |
                   asio::ssl::context::no_tlsv1_1 | asio::ssl::context::single_dh_use);
  try {
    ctx->use_certificate_chain_file(o.tls_certificate);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("TLS certificate " + o.tls_certificate + ": " + e.code().message());
  }
  try {
    ctx->use_private_key_file(o.tls_key, asio::ssl::context::pem);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("TLS key " + o.tls_key + ": " + e.code().message());
  }
  return ctx;
}

}  // namespace

ServerOptions options_from(const daemon::ApiConfig& api) {
  ServerOptions o;
  static_cast<daemon::ApiConfig&>(o) = api;
  if (o.web_root.empty()) o.web_root = kDefaultWebRoot;
  return o;
}

struct Server::Impl {
  Impl(daemon::Service& s, ServerOptions o)
      : service(s),
        options(std::move(o)),
        ioc(std::max(1, options.threads)),
        handlers(static_cast<std::size_t>(std::max(1, options.threads))) {}

  // Created by start(), once the options are checked.

  daemon::Service& service;
  ServerOptions options;
  // Destroyed last (declared first): sessions still owned by its queued handlers go with it.
  asio::io_context ioc;
  asio::thread_pool handlers;
  std::unique_ptr<RenderQueue> renders;  // /coverage's heavy work, off the handler pool
  std::shared_ptr<SharedState> state;
  std::shared_ptr<Listener> listener;
  std::vector<std::thread> threads;
  unsigned short port = 0;
  bool started = false;
  bool stopped = false;
};

Server::Server(daemon::Service& service, ServerOptions options)
    : impl_(std::make_unique<Impl>(service, std::move(options))) {}

Server::~Server() {
  try {
    stop();
  } catch (...) {
    daemon::log_error("api: stopping the API server failed");
  }
}

void Server::start() {
  auto& m = *impl_;
  if (m.started) throw std::logic_error("api::Server::start called twice");
  check(m.options);
  if (!m.options.web_root.empty() && !std::filesystem::is_directory(m.options.web_root)) {
    daemon::log_warning("api: web_root " + m.options.web_root +
                        " is not a directory: no dashboard");
  }
  m.renders = std::make_unique<RenderQueue>(m.options.render_threads, m.options.render_queue);
  m.state = std::make_shared<SharedState>(m.service, m.options, tls_context(m.options), m.handlers,
                                          *m.renders);
  try {
    tcp::resolver resolver(m.ioc);
    const auto endpoints =
        resolver.resolve(m.options.host, std::to_string(m.options.port),
                         tcp::resolver::passive | tcp::resolver::numeric_service);
    if (endpoints.empty()) throw std::runtime_error("no address");
    m.listener = std::make_shared<Listener>(m.ioc, endpoints.begin()->endpoint(), m.state);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("cannot listen on " + where(m.options.host, m.options.port) + ": " +
                             e.code().message());
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot listen on " + where(m.options.host, m.options.port) + ": " +
                             e.what());
  }
  m.port = m.listener->port();
  m.started = true;
  m.listener->run();
  for (int i = 0; i < std::max(1, m.options.threads); ++i) {
    m.threads.emplace_back([&m] {
      // A handler that throws is a bug; log it and keep the thread serving.
      for (;;) {
        try {
          m.ioc.run();
          return;
        } catch (const std::exception& e) {
          daemon::log_error("api: " + std::string("I/O thread: ") + e.what());
        }
      }
    });
  }
  daemon::log_debug("api: " + std::string("listening on ") +
                    (m.state->tls ? "https://" : "http://") + where(m.options.host, m.port));
}

unsigned short Server::port() const {
  return impl_->port;
}

void Server::stop() {
  auto& m = *impl_;
  if (!m.started || m.stopped) return;
  m.stopped = true;
  m.listener->close();
  m.state->sessions.shutdown_all();  // WebSocket subscriptions end here, synchronously
  m.handlers.join();                 // no submissions to the render queue after this
  m.renders->stop();                 // waiting renders are answered 503; a running one finishes
  if (!m.state->sessions.wait_empty(kStopGrace)) {
    daemon::log_warning("api: stop: sessions still open after the grace period; stopping anyway");
  }
  m.ioc.stop();
  for (auto& t : m.threads) t.join();
  m.threads.clear();
}

}  // namespace ptzcov::api
