// The Beast HTTP server: one listener per camera port, one session per connection, read
// deadlines and size limits; every request goes to its camera's SimDevice.
#include "ptzcov/camsim/server.hpp"

#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <future>
#include <thread>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace ptzcov::camsim {

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, SimDevice& device)
      : stream_(std::move(socket)), timer_(stream_.get_executor()), device_(device) {}

  void start() { read(); }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(kMaxHeaderBytes));
    parser_->body_limit(kMaxBodyBytes);
    stream_.expires_after(std::chrono::seconds(kReadTimeoutSeconds));
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == http::error::body_limit || ec == http::error::header_limit) {
      send_error(ec == http::error::body_limit ? http::status::payload_too_large
                                               : http::status::request_header_fields_too_large);
      return;
    }
    if (ec) return close();  // timeout, reset, garbage: just drop the connection
    stream_.expires_never();
    const auto& req = parser_->get();
    HttpRequest r;
    r.method = std::string(req.method_string());
    r.target = std::string(req.target());
    for (const auto& field : req) {
      r.headers.emplace_back(std::string(field.name_string()), std::string(field.value()));
    }
    r.body = req.body();
    keep_alive_ = req.keep_alive();
    version_ = req.version();
    Delivery d;
    try {
      d = device_.handle(r);
    } catch (const std::exception& e) {
      d.response = {
          500, "text/plain", {}, std::string("camsim: internal error: ") + e.what() + "\n"};
    }
    if (d.silent) {
      // Hold the connection open without a word until the hold ends or the peer leaves.
      timer_.expires_after(std::chrono::seconds(kSilentHoldSeconds));
      timer_.async_wait([self = shared_from_this()](beast::error_code) { self->close(); });
      return;
    }
    response_ = std::make_shared<http::response<http::string_body>>();
    auto& res = *response_;
    res.version(version_);
    res.result(static_cast<unsigned>(d.response.status));
    res.set(http::field::server, "ptzcov-camsim");
    res.set(http::field::content_type, d.response.content_type);
    for (const auto& [k, v] : d.response.headers) res.insert(k, v);
    res.body() = std::move(d.response.body);
    res.keep_alive(keep_alive_);
    res.prepare_payload();
    if (d.delay.count() > 0) {
      timer_.expires_after(d.delay);
      timer_.async_wait([self = shared_from_this()](beast::error_code e) {
        if (!e) self->write();
      });
    } else {
      write();
    }
  }

  void send_error(http::status status) {
    response_ = std::make_shared<http::response<http::string_body>>(status, 11);
    response_->set(http::field::content_type, "text/plain");
    response_->body() = "camsim: request too large\n";
    response_->keep_alive(false);
    response_->prepare_payload();
    keep_alive_ = false;
    write();
  }

  void write() {
    stream_.expires_after(std::chrono::seconds(kReadTimeoutSeconds));
    http::async_write(stream_, *response_,
                      [self = shared_from_this()](beast::error_code ec, std::size_t) {
                        if (ec || !self->keep_alive_) return self->close();
                        self->read();
                      });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.socket().close(ignored);
  }

  beast::tcp_stream stream_;
  asio::steady_timer timer_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<http::response<http::string_body>> response_;
  SimDevice& device_;
  bool keep_alive_ = false;
  unsigned version_ = 11;
};

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(asio::io_context& ioc, const tcp::endpoint& endpoint, SimDevice& device)
      : ioc_(ioc), acceptor_(ioc), device_(device) {
    acceptor_.open(endpoint.protocol());
    acceptor_.set_option(asio::socket_base::reuse_address(true));
    acceptor_.bind(endpoint);
    acceptor_.listen(asio::socket_base::max_listen_connections);
  }

  void accept() {
    acceptor_.async_accept(asio::make_strand(ioc_),
                           [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
                             if (ec == asio::error::operation_aborted) return;
                             if (!ec)
                               std::make_shared<Session>(std::move(socket), self->device_)->start();
                             self->accept();
                           });
  }

  void close() {
    beast::error_code ignored;
    acceptor_.close(ignored);
  }

 private:
  asio::io_context& ioc_;
  tcp::acceptor acceptor_;
  SimDevice& device_;
};

}  // namespace

struct Server::Impl {
  const Scene& scene;
  ServerOptions options;
  asio::io_context ioc;
  std::shared_ptr<TagSet> tags;                     // one room: every camera sees the same tags
  std::vector<std::unique_ptr<SimDevice>> devices;  // by camera index; null when not served
  std::vector<std::shared_ptr<Listener>> listeners;
  std::vector<std::thread> threads;

  Impl(const Scene& s, ServerOptions o)
      : scene(s),
        options(std::move(o)),
        ioc(options.threads),
        tags(std::make_shared<TagSet>(s.tags)) {}
};

Server::Server(const Scene& scene, ServerOptions options)
    : impl_(std::make_unique<Impl>(scene, std::move(options))) {
  auto& o = impl_->options;
  if (!o.clock) o.clock = real_time_clock();
  impl_->devices.resize(scene.cameras.size());
  const auto address = asio::ip::make_address(o.bind);
  for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), i) == o.only.end()) continue;
    const int port = o.port_base + static_cast<int>(i);
    if (port <= 0 || port > 65535)
      throw std::runtime_error("port " + std::to_string(port) + " out of range");
    std::string host = address.is_v6() ? "[" + o.bind + "]" : o.bind;
    impl_->devices[i] = std::make_unique<SimDevice>(
        scene, i, "http://" + host + ":" + std::to_string(port), o.clock, impl_->tags);
    try {
      impl_->listeners.push_back(std::make_shared<Listener>(
          impl_->ioc, tcp::endpoint(address, static_cast<unsigned short>(port)),
          *impl_->devices[i]));
    } catch (const boost::system::system_error& e) {
      throw std::runtime_error("cannot listen on " + o.bind + ":" + std::to_string(port) + ": " +
                               e.code().message());
    }
  }
}

Server::~Server() {
  stop();
}

void Server::start() {
  for (auto& l : impl_->listeners) l->accept();
  for (int i = 0; i < std::max(1, impl_->options.threads); ++i) {
    impl_->threads.emplace_back([this] { impl_->ioc.run(); });
  }
}

void Server::stop() {
  if (impl_->threads.empty()) return;
  asio::post(impl_->ioc, [this] {
    for (auto& l : impl_->listeners) l->close();
  });
  impl_->ioc.stop();
  for (auto& t : impl_->threads) t.join();
  impl_->threads.clear();
}

void Server::block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void Server::wait_for_signal() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  int signal = 0;
  while (sigwait(&set, &signal) != 0) {
  }
}

SimDevice* Server::device(std::size_t index) {
  return index < impl_->devices.size() ? impl_->devices[index].get() : nullptr;
}

int Server::port(std::size_t index) const {
  return impl_->options.port_base + static_cast<int>(index);
}

}  // namespace ptzcov::camsim
