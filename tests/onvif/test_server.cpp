// TestServer: async Beast sessions on a private io_context thread; stalls simply never answer.
#include "test_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <thread>

#include "ptzcov/soap/envelope.hpp"

namespace ptzcov::test {
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

std::string ServerRequest::header(const std::string& name) const {
  for (const auto& [k, v] : headers) {
    if (ptzcov::soap::iequals(k, name)) return v;
  }
  return {};
}

ServerReply ServerReply::soap(std::string body, int status) {
  ServerReply r;
  r.status = status;
  r.headers = {{"Content-Type", "application/soap+xml; charset=utf-8"}};
  r.body = std::move(body);
  return r;
}

struct TestServer::Impl {
  asio::io_context ioc;
  tcp::acceptor acceptor{ioc};
  ServerHandler handler;
  mutable std::mutex mu;
  std::vector<ServerRequest> seen;
  std::vector<std::shared_ptr<tcp::socket>> stalled;  // kept open until the server dies
  std::thread thread;

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket s) {
      if (ec) return;
      session(std::make_shared<tcp::socket>(std::move(s)));
      accept();
    });
  }

  void session(std::shared_ptr<tcp::socket> sock) {
    auto buf = std::make_shared<beast::flat_buffer>();
    auto req = std::make_shared<http::request<http::string_body>>();
    http::async_read(*sock, *buf, *req, [this, sock, buf, req](beast::error_code ec, std::size_t) {
      if (ec) return;
      ServerRequest r;
      r.method = std::string(req->method_string());
      r.target = std::string(req->target());
      for (const auto& f : *req) r.headers.emplace_back(f.name_string(), f.value());
      r.body = req->body();
      auto m = ptzcov::soap::parse_envelope(r.body);
      if (m.body_first) r.soap_op = std::string(m.body_first.local_name());
      {
        std::lock_guard lock(mu);
        seen.push_back(r);
      }
      ServerReply reply = handler(r);
      if (reply.kind == ServerReply::Kind::kStall) {
        stalled.push_back(sock);
        return;
      }
      if (reply.kind == ServerReply::Kind::kClose) {
        sock->close();
        return;
      }
      if (reply.kind == ServerReply::Kind::kRaw) {
        auto bytes = std::make_shared<std::string>(std::move(reply.body));
        asio::async_write(*sock, asio::buffer(*bytes),
                          [sock, bytes](beast::error_code, std::size_t) {
                            beast::error_code ignored;
                            sock->shutdown(tcp::socket::shutdown_both, ignored);
                          });
        return;
      }
      auto res = std::make_shared<http::response<http::string_body>>();
      res->result(static_cast<unsigned>(reply.status));
      res->version(11);
      for (const auto& [k, v] : reply.headers) res->insert(k, v);
      res->body() = std::move(reply.body);
      res->prepare_payload();
      res->keep_alive(false);
      http::async_write(*sock, *res, [sock, res](beast::error_code, std::size_t) {
        beast::error_code ignored;
        sock->shutdown(tcp::socket::shutdown_both, ignored);
      });
    });
  }
};

TestServer::TestServer(ServerHandler handler) : impl_(std::make_unique<Impl>()) {
  impl_->handler = std::move(handler);
  const tcp::endpoint ep(asio::ip::make_address("127.0.0.1"), 0);
  impl_->acceptor.open(ep.protocol());
  impl_->acceptor.set_option(asio::socket_base::reuse_address(true));
  impl_->acceptor.bind(ep);
  impl_->acceptor.listen();
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
}

TestServer::~TestServer() {
  impl_->ioc.stop();
  impl_->thread.join();
}

std::uint16_t TestServer::port() const {
  return impl_->acceptor.local_endpoint().port();
}

std::string TestServer::url(const std::string& path) const {
  return "http://127.0.0.1:" + std::to_string(port()) + path;
}

std::vector<ServerRequest> TestServer::requests() const {
  std::lock_guard lock(impl_->mu);
  return impl_->seen;
}

}  // namespace ptzcov::test
