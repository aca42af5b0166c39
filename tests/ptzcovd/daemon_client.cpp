#include "daemon_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <regex>
#include <thread>

#include "ptzcov/http/http_client.hpp"

namespace ptzcov::test {
namespace fs = std::filesystem;
using nlohmann::json;
namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;

fs::path write_daemon_files(const CamsimProcess& sim, const fs::path& dir,
                            const json& loop_overrides) {
  fs::create_directories(dir);
  json doc = json::parse(sim.print_config(/*find_tags=*/false));
  doc["loop"] = {{"io_timeout_s", 1.0}, {"settle_poll_s", 0.05}, {"settle_timeout_s", 10.0},
                 {"rest_poll_s", 0.3},  {"retry_min_s", 0.2},    {"retry_max_s", 0.5}};
  for (const auto& [k, v] : loop_overrides.items()) doc["loop"][k] = v;
  const fs::path config = dir / "config.json";
  std::ofstream(config) << doc.dump(2);
  std::ofstream(dir / "tokens.txt") << "# role token\nadmin " << kAdminToken << "\noperator "
                                    << kOperatorToken << "\nviewer " << kViewerToken << "\n";
  return config;
}

std::map<std::string, std::string> state_files(const fs::path& state_dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(state_dir))
    if (e.path().filename() != "lock") files[e.path().filename().string()] = slurp(e.path());
  return files;
}

DaemonProcess::DaemonProcess(const fs::path& dir, const std::string& log_name,
                             const std::vector<std::string>& extra_args) {
  static int counter = 0;
  const fs::path log = dir / (log_name + "-" + std::to_string(counter++) + ".log");
  std::vector<std::string> argv{PTZCOVD_BIN,
                                "--config",
                                (dir / "config.json").string(),
                                "--state-dir",
                                (dir / "state").string(),
                                "--listen",
                                "127.0.0.1:0",
                                "--token-file",
                                (dir / "tokens.txt").string()};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  process_ = std::make_unique<ChildProcess>(std::move(argv), log);
  // The end of ptzcovd's own line ("listening on URL (API URLapi/v1/, dashboard URL)"), not its
  // start: at debug the API's "api: listening on 127.0.0.1:PORT" comes first.
  if (!process_->wait_for_output(", dashboard http://127.0.0.1:", std::chrono::seconds(20))) return;
  std::smatch m;
  const std::string out = process_->output();
  if (std::regex_search(out, m, std::regex("listening on http://127\\.0\\.0\\.1:([0-9]+)/"))) {
    port_ = std::stoi(m[1]);
  }
}

json Reply::json() const {
  return nlohmann::json::parse(body);
}

Reply http(int port, const std::string& method, const std::string& target, const std::string& body,
           const std::string& token) {
  http::HttpClient client;
  http::HttpRequest r;
  r.method = method;
  r.host = "127.0.0.1";
  r.port = static_cast<std::uint16_t>(port);
  r.target = target;
  if (!token.empty()) r.headers.push_back({"Authorization", "Bearer " + token});
  if (!body.empty()) r.headers.push_back({"Content-Type", "application/json"});
  r.body = body;
  const auto result = client.send(r, drivers::Clock::now() + std::chrono::seconds(15));
  if (!result.ok()) return {};
  return {result.response.status, result.response.body, result.response.header("Content-Type")};
}

std::optional<json> wait_for_state(int port, const std::function<bool(const json&)>& pred,
                                   std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    const Reply r = http(port, "GET", "/api/v1/state", {}, kViewerToken);
    if (r.status == 200) {
      const json state = r.json();
      if (pred(state)) return state;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::nullopt;
}

RawConnection::RawConnection(int port, const std::string& source) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return;
  sockaddr_in from{};
  from.sin_family = AF_INET;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, source.c_str(), &from.sin_addr) != 1 ||
      ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr) != 1 ||
      ::bind(fd, reinterpret_cast<const sockaddr*>(&from), sizeof from) != 0 ||
      ::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0) {
    ::close(fd);
    return;
  }
  fd_ = fd;
}

RawConnection::~RawConnection() {
  if (fd_ >= 0) ::close(fd_);
}

bool RawConnection::send(const std::string& bytes) {
  std::size_t sent = 0;
  while (fd_ >= 0 && sent < bytes.size()) {
    const auto n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return fd_ >= 0;
}

bool RawConnection::closed_within(std::chrono::milliseconds timeout, std::string* received) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (fd_ >= 0 && !eof_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return false;
    char buf[4096];
    const auto n = ::recv(fd_, buf, sizeof buf, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      eof_ = true;  // an orderly close or a reset: either way the server let go
      break;
    }
    if (received != nullptr) received->append(buf, static_cast<std::size_t>(n));
  }
  return true;
}

int RawConnection::response_within(std::chrono::milliseconds timeout, std::string* received) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const Reply r = parse_response(*received);
    if (r.status != 0) return r.status;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (eof_ || fd_ < 0 || left.count() <= 0) return 0;
    // A short read step: the response may be complete before the server closes.
    closed_within(std::min(left, std::chrono::milliseconds(50)), received);
  }
}

Reply parse_response(const std::string& raw) {
  const auto head_end = raw.find("\r\n\r\n");
  if (head_end == std::string::npos || raw.rfind("HTTP/1.", 0) != 0) return {};
  const std::string head = raw.substr(0, head_end);
  std::smatch m;
  std::size_t length = 0;
  if (std::regex_search(head, m, std::regex("\r\n[Cc]ontent-[Ll]ength: *([0-9]+)")))
    length = std::stoul(m[1]);
  if (raw.size() < head_end + 4 + length) return {};
  Reply r;
  r.status = std::stoi(raw.substr(9, 3));
  r.body = raw.substr(head_end + 4, length);
  if (std::regex_search(head, m, std::regex("\r\n[Cc]ontent-[Tt]ype: *([^\r]*)")))
    r.content_type = m[1];
  return r;
}

struct StreamClient::Impl {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws{ioc};
  beast::flat_buffer buffer;
  bool broken = false;
};

StreamClient::StreamClient(int port, const std::string& token) : impl_(std::make_unique<Impl>()) {
  try {
    net::ip::tcp::endpoint ep(net::ip::make_address("127.0.0.1"),
                              static_cast<unsigned short>(port));
    beast::get_lowest_layer(impl_->ws).expires_after(std::chrono::seconds(10));
    beast::get_lowest_layer(impl_->ws).connect(ep);
    // The handshake too has a deadline: a test must fail, not hang, when the server is stuck.
    beast::get_lowest_layer(impl_->ws).expires_after(std::chrono::seconds(20));
    beast::error_code handshake_ec = net::error::timed_out;
    impl_->ws.async_handshake("127.0.0.1:" + std::to_string(port), "/api/v1/stream?token=" + token,
                              [&](beast::error_code ec) { handshake_ec = ec; });
    impl_->ioc.run();
    beast::get_lowest_layer(impl_->ws).expires_never();
    connected_ = !handshake_ec;
  } catch (const std::exception&) {
    connected_ = false;
  }
}

StreamClient::~StreamClient() {
  if (!connected_ || impl_->broken) return;
  beast::error_code ec;
  beast::get_lowest_layer(impl_->ws).socket().close(ec);
}

std::optional<json> StreamClient::next(std::chrono::milliseconds timeout) {
  if (!connected_ || impl_->broken) return std::nullopt;
  bool done = false;
  beast::error_code result;
  impl_->buffer.clear();
  impl_->ws.async_read(impl_->buffer, [&](beast::error_code ec, std::size_t) {
    done = true;
    result = ec;
  });
  impl_->ioc.restart();
  impl_->ioc.run_for(timeout);
  if (!done) {
    // A cancelled read leaves the stream unusable; the client is finished.
    impl_->broken = true;
    beast::get_lowest_layer(impl_->ws).cancel();
    impl_->ioc.restart();
    impl_->ioc.run();
    return std::nullopt;
  }
  if (result) {
    impl_->broken = true;
    return std::nullopt;
  }
  return json::parse(beast::buffers_to_string(impl_->buffer.data()));
}

}  // namespace ptzcov::test
