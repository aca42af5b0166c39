#include "listener.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>

#include "errors.hpp"
#include "http_session.hpp"
#include "ptzcov/daemon/log.hpp"

namespace ptzcov::api {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

Listener::Listener(asio::io_context& ioc, const tcp::endpoint& endpoint,
                   std::shared_ptr<SharedState> state)
    : ioc_(ioc),
      strand_(asio::make_strand(ioc)),
      acceptor_(strand_),
      retry_timer_(strand_),
      state_(std::move(state)) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(asio::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(asio::socket_base::max_listen_connections);
}

void Listener::run() {
  asio::post(strand_, [self = shared_from_this()] { self->accept(); });
}

void Listener::close() {
  asio::post(strand_, [self = shared_from_this()] {
    boost::system::error_code ignored;
    self->acceptor_.close(ignored);
    self->retry_timer_.cancel();
  });
}

void Listener::accept() {
  if (!acceptor_.is_open()) return;
  acceptor_.async_accept(asio::make_strand(ioc_),
                         [self = shared_from_this()](boost::system::error_code ec, tcp::socket s) {
                           self->on_accept(ec, std::move(s));
                         });
}

void Listener::on_accept(boost::system::error_code ec, tcp::socket socket) {
  if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
  if (ec) {
    // Out of descriptors, typically: retry shortly instead of spinning on the error.
    daemon::log_warning("api: accept failed: " + ec.message());
    retry_timer_.expires_after(std::chrono::milliseconds(100));
    retry_timer_.async_wait([self = shared_from_this()](boost::system::error_code e) {
      if (!e) self->accept();
    });
    return;
  }
  if (state_->stats.connections.load() >= state_->options.max_connections) {
    refuse(std::move(socket), Limit::kServer);
    return accept();
  }
  boost::system::error_code peer_ec;
  const auto peer = socket.remote_endpoint(peer_ec);
  if (peer_ec) {  // already gone
    boost::system::error_code ignored;
    socket.close(ignored);
    return accept();
  }
  const auto key = PeerTable::key_of(peer.address());
  if (!state_->peers.try_add(key, state_->options.max_connections_per_peer)) {
    refuse(std::move(socket), Limit::kPeer);
    return accept();
  }
  run_http_session(state_, std::move(socket), ConnectionSlot(state_->stats, state_->peers, key));
  accept();
}

void Listener::refuse(tcp::socket socket, Limit limit) {
  const auto n = ++state_->stats.connections_refused;
  // One line for the first refusal and then every 1000th, not one per connection.
  if (n == 1 || n % 1000 == 0) {
    daemon::log_warning("api: refusing connections: " +
                        (limit == Limit::kServer
                             ? "max_connections (" + std::to_string(state_->options.max_connections)
                             : "max_connections_per_peer (" +
                                   std::to_string(state_->options.max_connections_per_peer)) +
                        ") reached (" + std::to_string(n) + " refused so far)");
  }
  boost::system::error_code ignored;
  if (!state_->tls) {
    const auto reply = [](std::string_view message) {
      const std::string body = error_body("too_many_connections", message, "");
      return "HTTP/1.1 503 Service Unavailable\r\nServer: ptzcovd\r\nContent-Type: "
             "application/json\r\nRetry-After: 1\r\nConnection: close\r\nContent-Length: " +
             std::to_string(body.size()) + "\r\n\r\n" + body;
    };
    static const std::string kServerReply =
        reply("the server is at its connection limit; retry later");
    static const std::string kPeerReply =
        reply("this address has as many connections open as the server allows one peer");
    // Best effort, never blocking the accept loop: a fresh socket's send buffer takes it.
    socket.non_blocking(true, ignored);
    socket.write_some(asio::buffer(limit == Limit::kServer ? kServerReply : kPeerReply), ignored);
  }
  socket.shutdown(tcp::socket::shutdown_both, ignored);
  socket.close(ignored);
}

}  // namespace ptzcov::api
