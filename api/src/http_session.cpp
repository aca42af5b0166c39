// One class template serves http:// and https:// (the TLS variant adds the handshake and the
// TLS shutdown). Deadlines: a request head must arrive within header_timeout_s of the
// connection (or of the previous response), its body within idle_timeout_s of the head
// (slowloris: trickling extends neither), a response must be taken within write_timeout(). A
// body the head's token may not send is refused unread.
#include "http_session.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "auth.hpp"
#include "errors.hpp"
#include "ptzcov/api/routes.hpp"
#include "ptzcov/daemon/log.hpp"
#include "static_files.hpp"
#include "url.hpp"
#include "websocket_session.hpp"

namespace ptzcov::api {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kStreamPath = std::string(kApiPrefix) + "/stream";

// How long a closing connection keeps reading (and discarding) what the peer still sends, so
// that closing with unread bytes does not reset the connection before the peer has read our
// last response (a 413 sent before the body, say).
constexpr auto kLingerTime = std::chrono::seconds(2);

template <class Stream>
class HttpSession : public Session, public std::enable_shared_from_this<HttpSession<Stream>> {
  static constexpr bool kTls = !std::is_same_v<Stream, beast::tcp_stream>;

 public:
  HttpSession(std::shared_ptr<SharedState> state, Stream stream, ConnectionSlot slot)
      : state_(std::move(state)),
        stream_(std::move(stream)),
        executor_(stream_.get_executor()),
        slot_(std::move(slot)) {}

  ~HttpSession() override { state_->sessions.remove(this); }

  // Called on the listener's strand; everything else of the session runs on its stream's. Once
  // it is in the registry, shutdown() may close the stream there at any time, so the first
  // read must start there too (as in Beast's examples), not on the listener's thread
  // (ThreadSanitizer caught a close racing with the first read's start).
  void run() {
    asio::dispatch(executor_,
                   beast::bind_front_handler(&HttpSession::start, this->shared_from_this()));
  }

  void shutdown() override {
    // Through the saved executor: after an upgrade stream_ is moved-from.
    asio::post(executor_, [weak = this->weak_from_this()] {
      if (auto self = weak.lock()) self->close_now();
    });
  }

 private:
  void start() {
    if (!state_->sessions.add(this->shared_from_this())) return;
    if constexpr (kTls) {
      lowest().expires_after(state_->header_timeout());
      stream_.async_handshake(
          asio::ssl::stream_base::server,
          beast::bind_front_handler(&HttpSession::on_handshake, this->shared_from_this()));
    } else {
      read_header();
    }
  }

  beast::tcp_stream& lowest() { return beast::get_lowest_layer(stream_); }

  void on_handshake(beast::error_code ec) {
    if (ec) {
      daemon::log_debug("api: TLS handshake failed: " + ec.message());
      return close_now();
    }
    read_header();
  }

  void read_header() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(std::clamp<std::int64_t>(
        state_->options.max_header_bytes, 256, std::numeric_limits<std::uint32_t>::max())));
    parser_->body_limit(
        static_cast<std::uint64_t>(std::max<std::int64_t>(0, state_->options.max_body_bytes)));
    lowest().expires_after(state_->header_timeout());
    http::async_read_header(
        stream_, buffer_, *parser_,
        beast::bind_front_handler(&HttpSession::on_header, this->shared_from_this()));
  }

  void on_header(beast::error_code ec, std::size_t) {
    started_ = Clock::now();
    if (ec) return on_read_error(ec);
    const auto& req = parser_->get();
    method_ = std::string(req.method_string());
    version_ = req.version();
    keep_alive_ = req.keep_alive();
    // Refuse a declared oversized body before reading a byte of it.
    if (const auto length = parser_->content_length();
        length && *length > static_cast<std::uint64_t>(state_->options.max_body_bytes)) {
      return reply_and_close(error_response(
          413, "payload_too_large",
          "the body exceeds " + std::to_string(state_->options.max_body_bytes) + " bytes"));
    }
    // Nor is a body read that the head's token may not send: a peer without a valid token
    // cannot hold the connection for the body's deadline.
    if (!parser_->is_done()) {
      if (auto refusal = refuse_before_body(state_->service, req.method_string(), req.target(),
                                            req[http::field::authorization])) {
        return reply_and_close(std::move(*refusal));
      }
    }
    lowest().expires_after(state_->idle_timeout());  // the body's deadline, from the head on
    if (beast::iequals(req[http::field::expect], "100-continue")) {
      continue_.emplace(http::status::continue_, version_);
      http::async_write(stream_, *continue_,
                        [self = this->shared_from_this()](beast::error_code e, std::size_t) {
                          if (e) return self->close_now();
                          self->read_body();
                        });
      return;
    }
    read_body();
  }

  // The body's deadline (set in on_header) still runs: trickling does not extend it.
  void read_body() {
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::on_body, this->shared_from_this()));
  }

  void on_read_error(beast::error_code ec) {
    if (ec == http::error::header_limit) {
      return reply_and_close(error_response(431, "header_too_large",
                                            "the request head exceeds " +
                                                std::to_string(state_->options.max_header_bytes) +
                                                " bytes"));
    }
    if (ec == http::error::body_limit) {
      return reply_and_close(error_response(
          413, "payload_too_large",
          "the body exceeds " + std::to_string(state_->options.max_body_bytes) + " bytes"));
    }
    if (ec.category() == make_error_code(http::error::end_of_stream).category() &&
        ec != http::error::end_of_stream && ec != http::error::partial_message) {
      return reply_and_close(
          error_response(400, "bad_request", "malformed HTTP request: " + ec.message()));
    }
    // The peer left, timed out (idle or slowloris) or the stream failed: nothing to answer.
    if (ec == beast::error::timeout) daemon::log_debug("api: closing an idle connection");
    close_now();
  }

  void on_body(beast::error_code ec, std::size_t) {
    if (ec) return on_read_error(ec);
    lowest().expires_never();
    auto req = parser_->release();
    keep_alive_ = req.keep_alive();
    if (beast::websocket::is_upgrade(req) && req.method() == http::verb::get &&
        split_target(req.target()).path == kStreamPath) {
      return upgrade(std::move(req));
    }
    Request r;
    r.method = method_;
    r.target = std::string(req.target());
    r.authorization = std::string(req[http::field::authorization]);
    r.content_type = std::string(req[http::field::content_type]);
    r.body = std::move(req.body());
    if (state_->sessions.stopping()) return close_now();
    asio::post(state_->handlers, [self = this->shared_from_this(), r = std::move(r)] {
      // The reply may come from a render thread, later: it only posts the write to the strand.
      self->state_->router.handle(r, [self](Response res) {
        asio::post(self->executor_,
                   [self, res = std::move(res)]() mutable { self->write(std::move(res)); });
      });
    });
  }

  void upgrade(http::request<http::string_body> req) {
    const Target target = split_target(req.target());
    auto credentials = stream_credentials(req[http::field::sec_websocket_protocol], target.query,
                                          req[http::field::authorization]);
    if (auto refusal = authorize(state_->service, credentials.token, daemon::Role::kViewer)) {
      refusal->route = kStreamPath;
      return write(std::move(*refusal));
    }
    state_->stats.record_request(method_, kStreamPath, 101,
                                 std::chrono::duration<double>(Clock::now() - started_).count());
    upgraded_ = true;
    run_websocket_session(state_, std::move(stream_), std::move(req),
                          std::move(credentials.protocol), std::move(slot_));
    // The stream now belongs to the WebSocket session; this one ends with its last handler.
  }

  void reply_and_close(Response res) {
    keep_alive_ = false;
    write(std::move(res));
  }

  void write(Response res) {
    if (closed_) return;
    response_.emplace(static_cast<http::status>(res.status), version_ == 0 ? 11 : version_);
    auto& msg = *response_;
    msg.set(http::field::server, "ptzcovd");
    if (!res.content_type.empty()) msg.set(http::field::content_type, res.content_type);
    msg.set("X-Content-Type-Options", "nosniff");
    msg.set("Content-Security-Policy", kContentSecurityPolicy);
    msg.set(http::field::x_frame_options, "DENY");
    msg.set("Referrer-Policy", "no-referrer");
    bool cache_set = false;
    for (const auto& [name, value] : res.headers) {
      msg.insert(name, value);
      cache_set = cache_set || beast::iequals(name, "Cache-Control");
    }
    if (!cache_set) msg.set(http::field::cache_control, "no-store");
    body_ = res.body ? std::move(res.body) : std::make_shared<const std::string>();
    msg.body() = http::span_body<const char>::value_type(body_->data(), body_->size());
    msg.keep_alive(keep_alive_);
    msg.prepare_payload();
    // Counted before the write, not when it completes: a client that has its answer may ask the
    // metrics on another connection before this session's completion handler has run.
    const double seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    state_->stats.record_request(method_, res.route, res.status, seconds);
    daemon::log_debug("api: " + method_ + " " + std::string(res.route) + " " +
                      std::to_string(res.status));
    lowest().expires_after(state_->write_timeout());
    http::async_write(stream_, msg,
                      beast::bind_front_handler(&HttpSession::on_write, this->shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    response_.reset();
    body_.reset();
    if (ec) return close_now();
    if (!keep_alive_) return close_gracefully();
    read_header();
  }

  void close_gracefully() {
    if constexpr (kTls) {
      lowest().expires_after(kLingerTime);
      stream_.async_shutdown(
          [self = this->shared_from_this()](beast::error_code) { self->close_now(); });
    } else {
      beast::error_code ignored;
      lowest().socket().shutdown(tcp::socket::shutdown_send, ignored);
      lowest().expires_after(kLingerTime);
      linger();
    }
  }

  void linger() {
    lowest().async_read_some(asio::buffer(discard_),
                             [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
                               if (ec) return self->close_now();
                               self->linger();
                             });
  }

  void close_now() {
    if (closed_ || upgraded_) return;
    closed_ = true;
    beast::error_code ignored;
    lowest().socket().shutdown(tcp::socket::shutdown_both, ignored);
    lowest().close();
  }

  std::shared_ptr<SharedState> state_;
  Stream stream_;
  typename Stream::executor_type executor_;  // the connection's strand
  ConnectionSlot slot_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::empty_body>> continue_;
  std::optional<http::response<http::span_body<const char>>> response_;
  std::shared_ptr<const std::string> body_;  // what response_'s span points into
  std::array<char, 4096> discard_{};
  std::string method_ = "GET";
  unsigned version_ = 11;
  bool keep_alive_ = false;
  bool closed_ = false;
  bool upgraded_ = false;
  Clock::time_point started_ = Clock::now();
};

}  // namespace

void run_http_session(std::shared_ptr<SharedState> state, tcp::socket socket, ConnectionSlot slot) {
  if (state->tls) {
    using Tls = beast::ssl_stream<beast::tcp_stream>;
    std::make_shared<HttpSession<Tls>>(
        state, Tls(beast::tcp_stream(std::move(socket)), *state->tls), std::move(slot))
        ->run();
  } else {
    std::make_shared<HttpSession<beast::tcp_stream>>(state, beast::tcp_stream(std::move(socket)),
                                                     std::move(slot))
        ->run();
  }
}

}  // namespace ptzcov::api
