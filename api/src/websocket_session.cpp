// One class template for ws:// and wss://. The Service's callback runs on the loop thread and
// must not block: it only posts the message onto the session's strand, through an Outbox that
// stop() and the session itself can close, so that no post can land after the I/O context is
// gone. Writes go out one at a time from the queue, as in Beast's chat-multi example.
#include "websocket_session.hpp"

#include <deque>
#include <functional>
#include <optional>

#include <boost/asio/post.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

#include "ptzcov/daemon/log.hpp"
#include "ptzcov/daemon/service.hpp"

namespace ptzcov::api {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

namespace {

// The bridge from the Service's thread to the session's strand.
class Outbox {
 public:
  using Post = std::function<void(std::shared_ptr<const std::string>)>;
  explicit Outbox(Post post) : post_(std::move(post)) {}

  void deliver(std::shared_ptr<const std::string> message) {
    std::lock_guard lock(mutex_);
    if (open_) post_(std::move(message));  // a post, never a wait
  }
  // Records the subscription; false when the outbox was closed meanwhile (then the caller
  // unsubscribes it itself).
  bool attach(std::uint64_t id) {
    std::lock_guard lock(mutex_);
    if (!open_) return false;
    id_ = id;
    return true;
  }
  // Closes it once: returns the subscription to cancel, if any.
  std::optional<std::uint64_t> close() {
    std::lock_guard lock(mutex_);
    if (!open_) return std::nullopt;
    open_ = false;
    return std::exchange(id_, std::nullopt);
  }

 private:
  std::mutex mutex_;
  bool open_ = true;
  std::optional<std::uint64_t> id_;
  Post post_;
};

// Client messages are ignored; this bounds what one may make the server buffer.
constexpr std::size_t kMaxClientMessage = 4096;

template <class Stream>
class WebSocketSession : public Session,
                         public std::enable_shared_from_this<WebSocketSession<Stream>> {
 public:
  WebSocketSession(std::shared_ptr<SharedState> state, Stream stream, UpgradeRequest request,
                   std::string protocol, ConnectionSlot slot)
      : state_(std::move(state)),
        ws_(std::move(stream)),
        request_(std::move(request)),
        protocol_(std::move(protocol)),
        slot_(std::move(slot)) {}

  ~WebSocketSession() override {
    unsubscribe();
    if (counted_) --state_->stats.websocket_clients;
    state_->sessions.remove(this);
  }

  void run() {
    // The outbox exists before the session is registered and is never replaced: stop()'s
    // thread reads outbox_ (shutdown()) and may do so as soon as add() has returned. The
    // registry's mutex orders this write before that read; written after add(), it raced.
    auto weak = this->weak_from_this();
    outbox_ = std::make_shared<Outbox>(
        [executor = ws_.get_executor(), weak](std::shared_ptr<const std::string> message) {
          asio::post(executor, [weak, message = std::move(message)]() mutable {
            if (auto self = weak.lock()) self->enqueue(std::move(message));
          });
        });
    if (!state_->sessions.add(this->shared_from_this())) return;
    beast::get_lowest_layer(ws_).expires_never();  // the websocket stream keeps its own timers
    if (state_->options.ws_send_buffer_bytes > 0) {
      boost::system::error_code ignored;  // a refused size leaves the default: not fatal
      beast::get_lowest_layer(ws_).socket().set_option(
          asio::socket_base::send_buffer_size(state_->options.ws_send_buffer_bytes), ignored);
    }
    websocket::stream_base::timeout timeout;
    timeout.handshake_timeout = state_->idle_timeout();
    timeout.idle_timeout = state_->idle_timeout();
    timeout.keep_alive_pings = true;  // a ping at half the idle time: dead peers get noticed
    ws_.set_option(timeout);
    ws_.set_option(
        websocket::stream_base::decorator([protocol = protocol_](websocket::response_type& res) {
          res.set(http::field::server, "ptzcovd");
          if (!protocol.empty()) res.set(http::field::sec_websocket_protocol, protocol);
        }));
    ws_.read_message_max(kMaxClientMessage);
    ws_.async_accept(request_, beast::bind_front_handler(&WebSocketSession::on_accept,
                                                         this->shared_from_this()));
  }

  // Any thread. The outbox is closed here, synchronously, not on the strand: the Service
  // outlives the Server, so once stop() returns no delivery may post onto this session's
  // executor (whose io_context is about to go). Everything else happens on the strand.
  void shutdown() override {
    unsubscribe();
    asio::post(ws_.get_executor(), [weak = this->weak_from_this()] {
      if (auto self = weak.lock()) self->close();
    });
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) {
      daemon::log_debug("api: stream handshake failed: " + ec.message());
      return close();
    }
    counted_ = true;
    ++state_->stats.websocket_clients;
    std::shared_ptr<const std::string> initial;
    try {
      const auto id = state_->service.subscribe(
          [outbox = outbox_](std::shared_ptr<const std::string> message) {
            outbox->deliver(std::move(message));
          },
          initial);
      if (!outbox_->attach(id)) {
        state_->service.unsubscribe(id);
        return close();
      }
    } catch (const std::exception& e) {
      daemon::log_error("api: " + std::string("stream: subscribe failed: ") + e.what());
      return close();
    }
    // On the strand, before any posted message can run: the initial state goes first.
    if (initial) enqueue(std::move(initial));
    read();
  }

  void read() {
    ws_.async_read(read_buffer_,
                   beast::bind_front_handler(&WebSocketSession::on_read, this->shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) return close();  // closed by the peer, timed out, or a protocol error
    read_buffer_.consume(read_buffer_.size());
    read();
  }

  void enqueue(std::shared_ptr<const std::string> message) {
    if (closed_ || !message) return;
    queue_.push_back(std::move(message));
    if (queue_.size() > state_->options.ws_max_queue) {
      ++state_->stats.websocket_dropped;
      daemon::log_warning("api: stream: dropping a client " + std::to_string(queue_.size()) +
                          " messages behind (ws_max_queue " +
                          std::to_string(state_->options.ws_max_queue) + ")");
      return close();
    }
    if (queue_.size() == 1) write_front();
  }

  void write_front() {
    ws_.text(true);
    ws_.async_write(
        asio::buffer(*queue_.front()),
        beast::bind_front_handler(&WebSocketSession::on_write, this->shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    if (ec || closed_) return close();
    queue_.pop_front();
    if (!queue_.empty()) write_front();
  }

  // On the strand. Closing the socket cancels a pending write to a stalled client, which a
  // WebSocket close frame (itself a write) could not.
  void close() {
    if (closed_) return;
    closed_ = true;
    unsubscribe();
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).close();
  }

  void unsubscribe() {
    if (!outbox_) return;
    if (const auto id = outbox_->close()) state_->service.unsubscribe(*id);
  }

  std::shared_ptr<SharedState> state_;
  websocket::stream<Stream> ws_;
  UpgradeRequest request_;
  std::string protocol_;
  ConnectionSlot slot_;
  std::shared_ptr<Outbox> outbox_;  // set in run() before registration, then only read
  beast::flat_buffer read_buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;  // the front one is being written
  bool counted_ = false;
  bool closed_ = false;
};

template <class Stream>
void run(std::shared_ptr<SharedState> state, Stream stream, UpgradeRequest request,
         std::string protocol, ConnectionSlot slot) {
  std::make_shared<WebSocketSession<Stream>>(
      std::move(state), std::move(stream), std::move(request), std::move(protocol), std::move(slot))
      ->run();
}

}  // namespace

void run_websocket_session(std::shared_ptr<SharedState> state, beast::tcp_stream stream,
                           UpgradeRequest request, std::string protocol, ConnectionSlot slot) {
  run(std::move(state), std::move(stream), std::move(request), std::move(protocol),
      std::move(slot));
}

void run_websocket_session(std::shared_ptr<SharedState> state,
                           beast::ssl_stream<beast::tcp_stream> stream, UpgradeRequest request,
                           std::string protocol, ConnectionSlot slot) {
  run(std::move(state), std::move(stream), std::move(request), std::move(protocol),
      std::move(slot));
}

}  // namespace ptzcov::api
