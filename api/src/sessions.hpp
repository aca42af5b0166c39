// What the listener and the sessions share: the registry of live sessions (so that stop() can
// reach every one), the per-connection slot that enforces max_connections, and SharedState,
// the one object every session holds (chat-multi's shared_state).
#pragma once

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>

#include <boost/asio/ssl/context.hpp>
#include <boost/asio/thread_pool.hpp>

#include "metrics.hpp"
#include "ptzcov/api/server.hpp"
#include "render_queue.hpp"
#include "router.hpp"

namespace ptzcov::api {

// A connection's session, as the registry sees it.
class Session {
 public:
  virtual ~Session() = default;
  // Ends the session soon; any thread. Pending operations complete with errors.
  virtual void shutdown() = 0;
};

class SessionRegistry {
 public:
  // False once shutdown_all() has begun: the caller then ends the session at once.
  bool add(const std::shared_ptr<Session>& session);
  void remove(const Session* session) noexcept;
  bool stopping() const;
  // Refuses new sessions and shuts every registered one down (outside the lock: a session's
  // shutdown may call into the Service).
  void shutdown_all();
  bool wait_empty(std::chrono::milliseconds timeout);

 private:
  mutable std::mutex mutex_;
  std::condition_variable empty_;
  std::map<const Session*, std::weak_ptr<Session>> sessions_;
  bool stopping_ = false;
};

// One counted connection, moved from the HTTP session to the WebSocket session on upgrade.
class ConnectionSlot {
 public:
  ConnectionSlot() = default;
  explicit ConnectionSlot(ServerStats& stats) noexcept : stats_(&stats) { ++stats.connections; }
  ConnectionSlot(ConnectionSlot&& o) noexcept : stats_(std::exchange(o.stats_, nullptr)) {}
  ConnectionSlot& operator=(ConnectionSlot&& o) noexcept {
    if (this != &o) {
      release();
      stats_ = std::exchange(o.stats_, nullptr);
    }
    return *this;
  }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  ~ConnectionSlot() { release(); }

 private:
  void release() noexcept {
    if (stats_ != nullptr) --stats_->connections;
    stats_ = nullptr;
  }
  ServerStats* stats_ = nullptr;
};

struct SharedState {
  SharedState(daemon::Service& s, ServerOptions o, std::unique_ptr<boost::asio::ssl::context> t,
              boost::asio::thread_pool& h, RenderQueue& renders)
      : service(s),
        options(std::move(o)),
        router(s, options.web_root, stats, renders, options.max_raster_cells),
        tls(std::move(t)),
        handlers(h) {}

  daemon::Service& service;
  const ServerOptions options;
  ServerStats stats;
  const Router router;
  SessionRegistry sessions;
  const std::unique_ptr<boost::asio::ssl::context> tls;  // null: plain HTTP
  // Handlers run here, not on the I/O threads: Service writes wait for fsync, PNGs take a
  // while, and none of that may hold up other connections' reads, writes and timers.
  boost::asio::thread_pool& handlers;

  std::chrono::steady_clock::duration idle_timeout() const {
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(options.idle_timeout_s));
  }
  // A response the peer does not take within this is abandoned (a stalled reader).
  std::chrono::steady_clock::duration write_timeout() const {
    return std::max(idle_timeout(), std::chrono::steady_clock::duration(std::chrono::seconds(10)));
  }
};

}  // namespace ptzcov::api
