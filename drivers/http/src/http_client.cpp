// HttpClient on Boost.Beast: each request is an async chain run under io_context::run_until.
#include "ptzcov/http/http_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "ptzcov/soap/xml.hpp"

namespace ptzcov::http {
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = asio::ip::tcp;

std::string HttpResponse::header(std::string_view name) const {
  std::string out;
  for (const auto& [k, v] : headers) {
    if (!soap::iequals(k, name)) continue;
    if (!out.empty()) out += ", ";
    out += v;
  }
  return out;
}

namespace {

// Everything one request touches. Handlers hold it by shared_ptr so a handler that fires after
// we gave up (e.g. a resolver finishing late) touches live memory and sees `abandoned`.
struct Op {
  explicit Op(asio::io_context& ioc) : resolver(ioc), stream(ioc) {}
  tcp::resolver resolver;
  beast::tcp_stream stream;
  beast::flat_buffer buffer;
  bhttp::request<bhttp::string_body> req;
  std::optional<bhttp::response_parser<bhttp::string_body>> parser;
  bool done = false;
  bool abandoned = false;
  HttpResult result;
};

HttpError classify(const beast::error_code& ec) {
  if (ec == beast::error::timeout || ec == asio::error::timed_out) return HttpError::kTimeout;
  if (ec == bhttp::error::body_limit || ec == bhttp::error::header_limit ||
      ec == bhttp::error::buffer_overflow)
    return HttpError::kTooLarge;
  if (ec.category() == bhttp::make_error_code(bhttp::error::end_of_stream).category() &&
      ec != bhttp::error::end_of_stream && ec != bhttp::error::partial_message)
    return HttpError::kProtocol;
  return HttpError::kConnect;
}

void finish(const std::shared_ptr<Op>& op, const beast::error_code& ec, const char* stage) {
  if (op->done) return;
  op->done = true;
  if (ec) {
    op->result.error = classify(ec);
    std::string what = ec.message();
    if (ec == bhttp::error::end_of_stream || ec == bhttp::error::partial_message)
      what = "connection closed before a complete response";
    op->result.message = std::string(stage) + ": " + what;
  }
  beast::error_code ignored;
  op->stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  op->stream.close();
}

}  // namespace

struct HttpClient::Impl {
  HttpLimits limits;
  asio::io_context ioc{1};
};

HttpClient::HttpClient(HttpLimits limits) : impl_(std::make_unique<Impl>()) {
  impl_->limits = limits;
}

HttpClient::~HttpClient() = default;

HttpResult HttpClient::send(const HttpRequest& r, drivers::Deadline deadline) noexcept {
  try {
    auto& ioc = impl_->ioc;
    auto op = std::make_shared<Op>(ioc);
    if (drivers::Clock::now() >= deadline) {
      op->result.error = HttpError::kTimeout;
      op->result.message = "deadline already passed before connecting";
      return op->result;
    }
    op->req.method_string(r.method);
    op->req.target(r.target);
    op->req.version(11);
    const std::string host = r.host.find(':') != std::string::npos ? "[" + r.host + "]" : r.host;
    op->req.set(bhttp::field::host, r.port == 80 ? host : host + ":" + std::to_string(r.port));
    op->req.set(bhttp::field::user_agent, "ptzcov");
    op->req.set(bhttp::field::connection, "close");
    for (const auto& [k, v] : r.headers) op->req.set(k, v);
    op->req.body() = r.body;
    op->req.prepare_payload();
    op->parser.emplace();
    op->parser->body_limit(impl_->limits.max_body);
    op->parser->header_limit(impl_->limits.max_header);

    // The stream's own timer enforces the deadline on connect/write/read; run_until is the
    // backstop for anything else (resolution).
    op->stream.expires_at(deadline);
    auto on_read = [op](beast::error_code ec, std::size_t) {
      if (op->abandoned) return;
      if (ec) return finish(op, ec, "reading the response");
      auto res = op->parser->release();
      op->result.response.status = static_cast<int>(res.result_int());
      for (const auto& f : res) {
        op->result.response.headers.emplace_back(std::string(f.name_string()),
                                                 std::string(f.value()));
      }
      op->result.response.body = std::move(res.body());
      finish(op, {}, "");
    };
    auto on_write = [op, on_read](beast::error_code ec, std::size_t) {
      if (op->abandoned) return;
      if (ec) return finish(op, ec, "sending the request");
      bhttp::async_read(op->stream, op->buffer, *op->parser, on_read);
    };
    auto on_connect = [op, on_write](beast::error_code ec, const tcp::endpoint&) {
      if (op->abandoned) return;
      if (ec) return finish(op, ec, "connecting");
      bhttp::async_write(op->stream, op->req, on_write);
    };
    const std::string port = std::to_string(r.port);
    beast::error_code addr_ec;
    const auto address = asio::ip::make_address(r.host, addr_ec);
    if (!addr_ec) {
      tcp::resolver::results_type endpoints =
          tcp::resolver::results_type::create(tcp::endpoint(address, r.port), r.host, port);
      op->stream.async_connect(endpoints, on_connect);
    } else {
      op->resolver.async_resolve(
          r.host, port, [op, on_connect](beast::error_code ec, tcp::resolver::results_type res) {
            if (op->abandoned) return;
            if (ec) return finish(op, ec, "resolving the host");
            op->stream.async_connect(res, on_connect);
          });
    }
    ioc.restart();
    ioc.run_until(deadline);
    if (!op->done) {
      op->abandoned = true;
      op->resolver.cancel();
      beast::error_code ignored;
      op->stream.socket().close(ignored);
      op->result.error = HttpError::kTimeout;
      op->result.message = "no complete response before the deadline";
      op->done = true;
    }
    // Flush the cancelled handlers that are already runnable; never wait for more.
    ioc.restart();
    ioc.poll();
    return op->result;
  } catch (const std::exception& e) {
    HttpResult out;
    out.error = HttpError::kConnect;
    out.message = std::string("HTTP client: ") + e.what();
    return out;
  }
}

}  // namespace ptzcov::http
