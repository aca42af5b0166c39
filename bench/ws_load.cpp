// ws_load: N WebSocket clients on ptzcovd's /api/v1/stream for a while; counts what each got.
// Usage: ws_load PORT TOKEN CLIENTS SECONDS  ->  one JSON line {"clients", "connected",
//        "messages", "min_per_client", "max_per_client", "closed_early"}.
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

struct Client : std::enable_shared_from_this<Client> {
  explicit Client(net::io_context& ioc) : ws(ioc) {}
  websocket::stream<beast::tcp_stream> ws;
  beast::flat_buffer buffer;
  long messages = 0;
  bool connected = false;
  bool closed = false;

  void start(const tcp::endpoint& ep, const std::string& host, const std::string& target) {
    auto self = shared_from_this();
    beast::get_lowest_layer(ws).expires_after(std::chrono::seconds(10));
    beast::get_lowest_layer(ws).async_connect(ep, [self, host, target](beast::error_code ec) {
      if (ec) return;
      beast::get_lowest_layer(self->ws).expires_never();
      self->ws.async_handshake(host, target, [self](beast::error_code hec) {
        if (hec) return;
        self->connected = true;
        self->read();
      });
    });
  }
  void read() {
    auto self = shared_from_this();
    ws.async_read(buffer, [self](beast::error_code ec, std::size_t) {
      if (ec) {
        self->closed = true;
        return;
      }
      ++self->messages;
      self->buffer.clear();
      self->read();
    });
  }
};

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: ws_load PORT TOKEN CLIENTS SECONDS\n");
    return 2;
  }
  const auto port = static_cast<unsigned short>(std::stoi(argv[1]));
  const std::string token = argv[2];
  const int n = std::stoi(argv[3]);
  const int seconds = std::stoi(argv[4]);
  net::io_context ioc;
  const tcp::endpoint ep(net::ip::make_address("127.0.0.1"), port);
  std::vector<std::shared_ptr<Client>> clients;
  for (int i = 0; i < n; ++i) {
    clients.push_back(std::make_shared<Client>(ioc));
    clients.back()->start(ep, "127.0.0.1:" + std::to_string(port), "/api/v1/stream?token=" + token);
  }
  ioc.run_for(std::chrono::seconds(seconds));
  long total = 0, lo = -1, hi = 0;
  int connected = 0, closed = 0;
  for (const auto& c : clients) {
    total += c->messages;
    lo = lo < 0 ? c->messages : std::min(lo, c->messages);
    hi = std::max(hi, c->messages);
    connected += c->connected ? 1 : 0;
    closed += c->closed ? 1 : 0;
  }
  std::printf(
      "{\"clients\": %d, \"connected\": %d, \"messages\": %ld, \"min_per_client\": %ld, "
      "\"max_per_client\": %ld, \"closed_early\": %d}\n",
      n, connected, total, lo, hi, closed);
  return connected == n && closed == 0 ? 0 : 1;
}
