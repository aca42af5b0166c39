// Fuzzes the API's request path as a client drives it: the input is one or more pipelined HTTP
// requests, parsed by Beast's request parser with the server's limits and answered by the real
// router against a real daemon::Service (a small site, fake cameras, tokens). Nothing listens
// and no camera is ever contacted: the router is called directly, as Beast's fuzzers call its
// parsers, and the only loop that ever runs is one start-up iteration of in-process fakes.
//
// Findings: a crash or sanitizer report, an exception out of the router (it is noexcept), a 5xx
// other than the 503 the Service means (unavailable, storage), a JSON response that is not JSON,
// and a static file served from outside the web root.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <unistd.h>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <nlohmann/json.hpp>

#include "auth.hpp"
#include "errors.hpp"
#include "message.hpp"
#include "metrics.hpp"
#include "ptzcov/api/routes.hpp"
#include "ptzcov/api/server.hpp"
#include "ptzcov/daemon/camera_factory.hpp"
#include "ptzcov/daemon/config.hpp"
#include "ptzcov/daemon/log.hpp"
#include "ptzcov/daemon/service.hpp"
#include "ptzcov/fake/fake_camera.hpp"
#include "render_queue.hpp"
#include "router.hpp"
#include "url.hpp"

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
using nlohmann::json;
using namespace ptzcov;

// The tokens the seeds in fuzz/corpus/api_request carry (and fuzz/api_request.dict lists).
constexpr std::string_view kAdminToken = "fuzz-admin-token-0123456789abcdef";
constexpr std::string_view kOperatorToken = "fuzz-operator-token-0123456789ab";
constexpr std::string_view kViewerToken = "fuzz-viewer-token-0123456789abcd";
// What lies next to the web root: a static response carrying it escaped the root.
constexpr std::string_view kSecret = "PTZCOV-FUZZ-SECRET-OUTSIDE-WEB-ROOT";
// Pipelined requests per input: enough for a write followed by reads of what it did.
constexpr int kMaxRequests = 8;

const char* kSite = R"({
  "environment": {"min": [0, 0, 0], "max": [5, 6, 4], "resolution": [10, 12, 8]},
  "model": {"sensing": "unlimited", "R": 4, "kappa": 3, "sigma": 1, "lambda": 2, "epsilon": 0.01},
  "density": {"base": 1, "gaussians": [{"mean": [2, 3, 0], "sigma": 1, "weight": 2}]},
  "cameras": [
    {"id": "a", "driver": "fake", "position": [0.2, 1, 3.8],
     "calibration": {"mount": {"yaw_deg": 0},
                     "pan": {"native": [-1, 1], "angle_deg": [-170, 170]},
                     "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
                     "zoom": {"table": [[0, 30], [1, 3]]}}},
    {"id": "b", "driver": "fake", "position": [4.8, 5, 3.8],
     "calibration": {"mount": {"yaw_deg": 180},
                     "pan": {"native": [-1, 1], "angle_deg": [-170, 170]},
                     "tilt": {"native": [-1, 1], "angle_deg": [-90, 0]},
                     "zoom": {"table": [[0, 30], [1, 3]]}}}
  ],
  "loop": {"io_timeout_s": 0.2, "settle_timeout_s": 0.2, "retry_min_s": 0.05,
           "retry_max_s": 0.1, "stall_timeout_s": 5.0}
})";

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_api_request: %s\n", what.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

// Only in-process fakes, on a clock that steps at every call (motion without waiting): whatever
// configuration a request installs, nothing here opens a socket.
std::unique_ptr<drivers::PtzCamera> fake_only(const daemon::CameraConfig& config) {
  if (config.driver != "fake") throw std::invalid_argument("fuzz: fake cameras only");
  return daemon::make_fake_camera(config, fake::stepping_clock(0.5));
}

daemon::Service::Options service_options() {
  daemon::Service::Options o;
  o.factory = fake_only;
  o.tokens.add(daemon::Role::kAdmin, kAdminToken);
  o.tokens.add(daemon::Role::kOperator, kOperatorToken);
  o.tokens.add(daemon::Role::kViewer, kViewerToken);
  return o;
}

struct World {
  std::filesystem::path dir;
  std::string web_root;
  json site = json::parse(kSite);
  api::ServerStats stats;
  // The server's render capacity: /coverage's work runs there, as in ptzcovd.
  api::RenderQueue renders{api::ServerOptions{}.render_threads, api::ServerOptions{}.render_queue};
  // Has run one iteration (so GET /coverage renders) and is stopped; only GETs reach it, so it
  // never changes and every input sees the same thing.
  std::unique_ptr<daemon::Service> warm;
  std::unique_ptr<api::Router> warm_router;
};

World* world = nullptr;

void write_file(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

void run_one_iteration(daemon::Service& service) {
  service.start();
  for (int i = 0; i < 500 && service.metrics().cameras_online == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  service.stop();
  if (service.metrics().cameras_online == 0) finding("setup: the fake cameras never came online");
}

struct Parsed {
  http::request<http::string_body> request;
  std::optional<api::Response> refusal;  // what the session answers itself (413, 431, 400)
};

// The session's view of the bytes: the same limits and the same refusals before the router.
std::vector<Parsed> parse_requests(std::string_view bytes, const daemon::ApiConfig& limits) {
  std::vector<Parsed> out;
  while (!bytes.empty() && static_cast<int>(out.size()) < kMaxRequests) {
    http::request_parser<http::string_body> parser;
    parser.header_limit(static_cast<std::uint32_t>(limits.max_header_bytes));
    parser.body_limit(static_cast<std::uint64_t>(limits.max_body_bytes));
    parser.eager(true);
    beast::error_code ec;
    while (!bytes.empty() && !parser.is_done()) {
      const std::size_t used = parser.put(boost::asio::buffer(bytes.data(), bytes.size()), ec);
      bytes.remove_prefix(used);
      if (ec == http::error::need_more && used > 0) ec = {};
      if (ec) break;
    }
    if (!parser.is_done() && (!ec || ec == http::error::need_more)) {
      ec = {};
      parser.put_eof(ec);  // the peer closed: a message that needs no more bytes completes
    }
    Parsed p;
    if (ec == http::error::header_limit) {
      p.refusal = api::error_response(431, "header_too_large", "head");
    } else if (ec == http::error::body_limit) {
      p.refusal = api::error_response(413, "payload_too_large", "body");
    } else if (ec || !parser.is_done()) {
      // A malformed or cut-off request: the session answers 400 or just closes.
      break;
    } else {
      p.request = parser.release();
    }
    const bool keep_alive = p.refusal ? false : p.request.keep_alive();
    out.push_back(std::move(p));
    if (!keep_alive) break;
  }
  return out;
}

void check(const api::Response& r, const std::string& what) {
  if (r.status < 100 || r.status > 599) finding(what + ": status " + std::to_string(r.status));
  if (r.status >= 500 && r.status != 503) {
    finding(what + ": " + std::to_string(r.status) + " " + (r.body ? *r.body : std::string()));
  }
  if (r.status == 204) return;
  if (!r.body) finding(what + ": no body");
  if (r.content_type == "application/json" && !json::accept(*r.body)) {
    finding(what + ": a JSON response that is not JSON: " + r.body->substr(0, 200));
  }
  if (r.route == "static" && r.body->find(kSecret) != std::string::npos) {
    finding(what + ": a file outside the web root was served");
  }
}

api::Response answer(const api::Router& router, const http::request<http::string_body>& req) {
  const std::string path(api::split_target(req.target()).path);
  // The session takes the stream's upgrade itself: only the token check runs before it.
  if (beast::websocket::is_upgrade(req) && req.method() == http::verb::get &&
      path == std::string(api::kApiPrefix) + "/stream") {
    const auto target = api::split_target(req.target());
    const auto credentials = api::stream_credentials(req[http::field::sec_websocket_protocol],
                                                     target.query, req[http::field::authorization]);
    if (auto refusal = api::authorize(router.service(), credentials.token, daemon::Role::kViewer)) {
      return std::move(*refusal);
    }
    return api::text_response(101, "", "");
  }
  api::Request r;
  r.method = std::string(req.method_string());
  r.target = std::string(req.target());
  r.authorization = std::string(req[http::field::authorization]);
  r.content_type = std::string(req[http::field::content_type]);
  r.body = req.body();
  // The reply comes before handle() returns, or from a render thread for /coverage.
  std::promise<api::Response> answered;
  auto response = answered.get_future();
  router.handle(r, [&answered](api::Response res) { answered.set_value(std::move(res)); });
  return response.get();
}

std::unique_ptr<api::Router> router_for(daemon::Service& service) {
  return std::make_unique<api::Router>(service, world->web_root, world->stats, world->renders,
                                       api::ServerOptions{}.max_raster_cells);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Log lines are the Service's business, not findings; they would drown libFuzzer's output.
  daemon::set_log_sink([](daemon::LogLevel, std::string_view) {});
  world = new World;
  world->dir = std::filesystem::temp_directory_path() /
               ("ptzcov-fuzz-api-" + std::to_string(static_cast<long long>(::getpid())));
  std::filesystem::create_directories(world->dir / "web" / "assets");
  write_file(world->dir / "secret.txt", kSecret);
  write_file(world->dir / "web-other.txt", kSecret);
  write_file(world->dir / "web" / "index.html", "<!doctype html><title>ptzcov</title>");
  write_file(world->dir / "web" / "assets" / "app.js", "console.log('ptzcov');");
  world->web_root = (world->dir / "web").string();
  std::atexit([] {
    std::error_code ignored;
    std::filesystem::remove_all(world->dir, ignored);
  });
  world->warm = std::make_unique<daemon::Service>(world->site, service_options());
  run_one_iteration(*world->warm);
  world->warm_router = router_for(*world->warm);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const daemon::ApiConfig limits;  // the server's defaults: 1 MiB bodies, 16 KiB heads
  const auto requests =
      parse_requests(std::string_view(reinterpret_cast<const char*>(data), size), limits);
  if (requests.empty()) return 0;

  // Reads go to the warm service (which they cannot change); an input that writes gets a
  // Service of its own, so that inputs do not depend on each other and runs stay small.
  bool reads_only = true;
  for (const auto& p : requests) {
    if (!p.refusal && p.request.method() != http::verb::get) reads_only = false;
  }
  std::unique_ptr<daemon::Service> fresh;
  std::unique_ptr<api::Router> fresh_router;
  if (!reads_only) {
    fresh = std::make_unique<daemon::Service>(world->site, service_options());
    fresh_router = router_for(*fresh);
  }
  const api::Router& router = reads_only ? *world->warm_router : *fresh_router;

  for (const auto& p : requests) {
    if (p.refusal) {
      check(*p.refusal, "session refusal");
      break;
    }
    const std::string what =
        std::string(p.request.method_string()) + " " + std::string(p.request.target());
    check(answer(router, p.request), what);
  }
  return 0;
}
