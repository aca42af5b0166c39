// Every operation is asynchronous on a private io_context run with a deadline, so that a test
// never hangs on a server that misbehaves.
#include "client.hpp"

#include <strings.h>

#include <stdexcept>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace ptzcov::api_test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

tcp::endpoint loopback(unsigned short port) {
  return {asio::ip::make_address("127.0.0.1"), port};
}

// Runs `ioc` until `done` or the deadline; returns whether `done` became true.
bool run_until(asio::io_context& ioc, const bool& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  ioc.restart();
  while (!done && std::chrono::steady_clock::now() < deadline) {
    ioc.run_one_until(deadline);
    if (ioc.stopped()) ioc.restart();
  }
  return done;
}

HttpReply from_beast(const http::response<http::string_body>& res) {
  HttpReply r;
  r.status = static_cast<int>(res.result_int());
  for (const auto& f : res)
    r.headers.emplace_back(std::string(f.name_string()), std::string(f.value()));
  r.body = res.body();
  return r;
}

}  // namespace

const std::string* HttpReply::header(std::string_view name) const {
  for (const auto& [k, v] : headers) {
    if (k.size() == name.size() && ::strncasecmp(k.data(), name.data(), k.size()) == 0) return &v;
  }
  return nullptr;
}

nlohmann::json HttpReply::json() const {
  return nlohmann::json::parse(body);
}

std::optional<HttpReply> parse_reply(std::string_view raw) {
  http::response_parser<http::string_body> parser;
  parser.eager(true);
  beast::error_code ec;
  parser.put(asio::buffer(raw.data(), raw.size()), ec);
  if (ec && ec != http::error::need_more) return std::nullopt;
  if (!parser.is_header_done()) return std::nullopt;
  if (!parser.is_done()) {
    parser.put_eof(ec);
    if (ec) return std::nullopt;
  }
  return from_beast(parser.get());
}

struct Connection::Impl {
  asio::io_context ioc;
  beast::tcp_stream stream{ioc};
  beast::flat_buffer buffer;
};

Connection::Connection(unsigned short port, std::chrono::milliseconds timeout)
    : impl_(std::make_unique<Impl>()) {
  bool done = false;
  beast::error_code result;
  impl_->stream.expires_after(timeout);
  impl_->stream.async_connect(loopback(port), [&](beast::error_code ec) {
    result = ec;
    done = true;
  });
  if (!run_until(impl_->ioc, done, timeout + 1s) || result) {
    throw std::runtime_error("connect to port " + std::to_string(port) + ": " +
                             (done ? result.message() : "timeout"));
  }
}

Connection::~Connection() = default;

HttpReply Connection::request(const std::string& method, const std::string& target,
                              const std::string& body, const Headers& headers,
                              std::chrono::milliseconds timeout) {
  http::request<http::string_body> req;
  req.method_string(method);
  req.target(target);
  req.version(11);
  req.set(http::field::host, "127.0.0.1");
  for (const auto& [k, v] : headers) req.insert(k, v);  // no Content-Type unless given
  req.body() = body;
  req.prepare_payload();

  http::response_parser<http::string_body> parser;
  parser.body_limit(std::uint64_t{256} << 20);
  bool done = false;
  beast::error_code result;
  impl_->stream.expires_after(timeout);
  http::async_write(impl_->stream, req, [&](beast::error_code ec, std::size_t) {
    if (ec) {
      result = ec;
      done = true;
      return;
    }
    http::async_read(impl_->stream, impl_->buffer, parser, [&](beast::error_code e, std::size_t) {
      result = e;
      done = true;
    });
  });
  if (!run_until(impl_->ioc, done, timeout + 1s) || result) {
    throw std::runtime_error(method + " " + target + ": " + (done ? result.message() : "timeout"));
  }
  return from_beast(parser.get());
}

void Connection::send_raw(std::string_view bytes) {
  bool done = false;
  beast::error_code result;
  impl_->stream.expires_after(10s);
  asio::async_write(impl_->stream, asio::buffer(bytes.data(), bytes.size()),
                    [&](beast::error_code ec, std::size_t) {
                      result = ec;
                      done = true;
                    });
  if (!run_until(impl_->ioc, done, 11s) || result) {
    throw std::runtime_error("send: " + (done ? result.message() : std::string("timeout")));
  }
}

bool Connection::closed_within(std::chrono::milliseconds timeout, std::string* received) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::array<char, 4096> chunk;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    bool done = false;
    beast::error_code result;
    std::size_t n = 0;
    impl_->stream.expires_after(left);
    impl_->stream.async_read_some(asio::buffer(chunk), [&](beast::error_code ec, std::size_t k) {
      result = ec;
      n = k;
      done = true;
    });
    run_until(impl_->ioc, done, left + 1s);
    if (!done) return false;
    if (received) received->append(chunk.data(), n);
    if (result == beast::error::timeout) return false;
    if (result) return true;  // EOF or reset: the server closed it
  }
}

HttpReply request(unsigned short port, const std::string& method, const std::string& target,
                  const std::string& body, const Headers& headers,
                  std::chrono::milliseconds timeout) {
  Connection c(port);
  return c.request(method, target, body, headers, timeout);
}

std::string raw_exchange(unsigned short port, std::string_view bytes,
                         std::chrono::milliseconds timeout) {
  Connection c(port);
  std::string received;
  try {
    c.send_raw(bytes);
  } catch (const std::runtime_error&) {
    // The server may close while we still send (a refused request): read what it answered.
  }
  c.closed_within(timeout, &received);
  return received;
}

struct WsClient::Impl {
  asio::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  beast::flat_buffer buffer;
  bool open = false;
  bool ended = false;
  bool reading = false;  // an async_read is pending
  bool read_done = false;
  beast::error_code read_error;
  int refused_status = 0;
  std::string protocol;
  std::string error;
};

WsClient::WsClient(unsigned short port, Options options, std::chrono::milliseconds timeout)
    : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  auto& socket = beast::get_lowest_layer(m.ws).socket();
  socket.open(tcp::v4());
  if (options.receive_buffer_bytes > 0) {
    socket.set_option(asio::socket_base::receive_buffer_size(options.receive_buffer_bytes));
  }
  std::string protocols;
  for (const auto& p : options.protocols) protocols += (protocols.empty() ? "" : ", ") + p;
  m.ws.set_option(websocket::stream_base::decorator(
      [protocols, headers = options.headers](websocket::request_type& req) {
        if (!protocols.empty()) req.set(http::field::sec_websocket_protocol, protocols);
        for (const auto& [k, v] : headers) req.insert(k, v);
      }));
  websocket::response_type res;
  bool done = false;
  beast::error_code result;
  beast::get_lowest_layer(m.ws).expires_after(timeout);
  beast::get_lowest_layer(m.ws).async_connect(loopback(port), [&](beast::error_code ec) {
    if (ec) {
      result = ec;
      done = true;
      return;
    }
    m.ws.async_handshake(res, "127.0.0.1", options.target, [&](beast::error_code e) {
      result = e;
      done = true;
    });
  });
  if (!run_until(m.ioc, done, timeout + 1s)) {
    m.error = "handshake timeout";
    return;
  }
  beast::get_lowest_layer(m.ws).expires_never();
  if (result) {
    m.error = result.message();
    if (res.result_int() != 0 && res.result() != http::status::switching_protocols)
      m.refused_status = static_cast<int>(res.result_int());
    return;
  }
  m.protocol = std::string(res[http::field::sec_websocket_protocol]);
  m.open = true;
}

WsClient::~WsClient() = default;

bool WsClient::open() const noexcept {
  return impl_->open;
}
int WsClient::refused_status() const noexcept {
  return impl_->refused_status;
}
const std::string& WsClient::accepted_protocol() const noexcept {
  return impl_->protocol;
}
const std::string& WsClient::error() const noexcept {
  return impl_->error;
}
bool WsClient::ended() const noexcept {
  return impl_->ended;
}

std::optional<std::string> WsClient::read(std::chrono::milliseconds timeout) {
  auto& m = *impl_;
  if (!m.open || m.ended) return std::nullopt;
  if (!m.reading) {
    m.reading = true;
    m.read_done = false;
    m.ws.async_read(m.buffer, [&m](beast::error_code ec, std::size_t) {
      m.read_error = ec;
      m.read_done = true;
    });
  }
  if (!run_until(m.ioc, m.read_done, timeout)) return std::nullopt;
  m.reading = false;
  if (m.read_error) {
    m.ended = true;
    m.error = m.read_error.message();
    return std::nullopt;
  }
  std::string text = beast::buffers_to_string(m.buffer.data());
  m.buffer.consume(m.buffer.size());
  return text;
}

void WsClient::close() {
  auto& m = *impl_;
  if (!m.open || m.ended) return;
  beast::error_code ignored;
  beast::get_lowest_layer(m.ws).socket().shutdown(tcp::socket::shutdown_both, ignored);
  beast::get_lowest_layer(m.ws).close();
  m.ended = true;
  // Let a pending read complete (aborted) before the stream goes away.
  if (m.reading) run_until(m.ioc, m.read_done, 1s);
}

}  // namespace ptzcov::api_test
