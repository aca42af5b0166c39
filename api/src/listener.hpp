// Listener: accepts connections, each on its own strand, and refuses those beyond
// max_connections, or beyond max_connections_per_peer from one peer, at once (503 on plain
// HTTP; a TLS peer is just closed).
#pragma once

#include <memory>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>

#include "sessions.hpp"

namespace ptzcov::api {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Opens, binds and listens at once; throws boost::system::system_error.
  Listener(boost::asio::io_context& ioc, const boost::asio::ip::tcp::endpoint& endpoint,
           std::shared_ptr<SharedState> state);

  unsigned short port() const { return acceptor_.local_endpoint().port(); }
  void run();
  void close();  // any thread

 private:
  void accept();
  void on_accept(boost::system::error_code ec, boost::asio::ip::tcp::socket socket);
  enum class Limit { kServer, kPeer };
  void refuse(boost::asio::ip::tcp::socket socket, Limit limit);

  boost::asio::io_context& ioc_;
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer retry_timer_;
  std::shared_ptr<SharedState> state_;
};

}  // namespace ptzcov::api
