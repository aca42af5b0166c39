// What the listener and the sessions share: the registry of live sessions (so that stop() can
// reach every one), the per-connection slot that enforces max_connections and
// max_connections_per_peer, and SharedState, the one object every session holds (chat-multi's
// shared_state).
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>

#include <boost/asio/ip/address.hpp>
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

// Open connections per peer. A peer is an IPv4 address (an IPv4-mapped IPv6 one counts as
// IPv4) or an IPv6 /64, the block one host typically has to itself.
class PeerTable {
 public:
  using Key = std::array<unsigned char, 16>;
  static Key key_of(const boost::asio::ip::address& address) noexcept;
  // Counts one more connection of `peer` unless it has `limit` already.
  bool try_add(const Key& peer, int limit);
  void remove(const Key& peer) noexcept;

 private:
  std::mutex mutex_;
  std::map<Key, int> open_;
};

// One counted connection (globally and for its peer), moved from the HTTP session to the
// WebSocket session on upgrade.
class ConnectionSlot {
 public:
  ConnectionSlot() = default;
  // `peers` has already counted `peer` (PeerTable::try_add); the slot gives it back.
  ConnectionSlot(ServerStats& stats, PeerTable& peers, const PeerTable::Key& peer) noexcept
      : stats_(&stats), peers_(&peers), peer_(peer) {
    ++stats.connections;
  }
  ConnectionSlot(ConnectionSlot&& o) noexcept
      : stats_(std::exchange(o.stats_, nullptr)),
        peers_(std::exchange(o.peers_, nullptr)),
        peer_(o.peer_) {}
  ConnectionSlot& operator=(ConnectionSlot&& o) noexcept {
    if (this != &o) {
      release();
      stats_ = std::exchange(o.stats_, nullptr);
      peers_ = std::exchange(o.peers_, nullptr);
      peer_ = o.peer_;
    }
    return *this;
  }
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  ~ConnectionSlot() { release(); }

 private:
  void release() noexcept {
    if (stats_ != nullptr) --stats_->connections;
    if (peers_ != nullptr) peers_->remove(peer_);
    stats_ = nullptr;
    peers_ = nullptr;
  }
  ServerStats* stats_ = nullptr;
  PeerTable* peers_ = nullptr;
  PeerTable::Key peer_{};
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
  PeerTable peers;
  const std::unique_ptr<boost::asio::ssl::context> tls;  // null: plain HTTP
  // Handlers run here, not on the I/O threads: Service writes wait for fsync, PNGs take a
  // while, and none of that may hold up other connections' reads, writes and timers.
  boost::asio::thread_pool& handlers;

  std::chrono::steady_clock::duration idle_timeout() const {
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(options.idle_timeout_s));
  }
  // A request head (and the wait for it; a TLS handshake before the first one) must arrive
  // within this: until then the peer has shown no token.
  std::chrono::steady_clock::duration header_timeout() const {
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(options.header_timeout_s));
  }
  // A response the peer does not take within this is abandoned (a stalled reader).
  std::chrono::steady_clock::duration write_timeout() const {
    return std::max(idle_timeout(), std::chrono::steady_clock::duration(std::chrono::seconds(10)));
  }
};

}  // namespace ptzcov::api
