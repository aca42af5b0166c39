#include "harness.hpp"

#include <atomic>
#include <fstream>
#include <map>
#include <stdexcept>

#include "ptzcov/test/process.hpp"

namespace ptzcov::api_test {

namespace fs = std::filesystem;

namespace {

const std::string kScene = test::demo_scene_path();

nlohmann::json demo_config(int port_base) {
  const test::Outcome o = test::run({PTZCOV_BIN, "camsim", kScene, "--port-base",
                                     std::to_string(port_base), "--print-config", "--no-tags"});
  if (o.code != 0) throw std::runtime_error("camsim --print-config failed: " + o.err);
  auto doc = nlohmann::json::parse(o.out);
  // Short deadlines as in the loop's own tests, and a coarser grid: these tests are about the
  // API, and iterations should be quick under the sanitizers too.
  doc["loop"] = {{"io_timeout_s", 1.0}, {"settle_poll_s", 0.05}, {"settle_timeout_s", 10.0},
                 {"retry_min_s", 0.2},  {"retry_max_s", 0.4},    {"rest_poll_s", 0.5}};
  doc["environment"]["resolution"] = {25, 32, 20};
  return doc;
}

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace

Harness::Harness(Options options) {
  static std::atomic<int> instance{0};
  const fs::path root = test::scratch_dir("api") / ("h" + std::to_string(instance++));
  fs::remove_all(root);
  state_dir_ = root / "state";
  web_root_ = root / "web";
  fs::create_directories(state_dir_);
  write_file(web_root_ / "index.html", "<!doctype html><title>ptzcov</title>\n");
  write_file(web_root_ / "app.js", "console.log('ptzcov');\n");
  write_file(web_root_ / "style.css", "body { margin: 0 }\n");
  write_file(web_root_ / "sub" / "index.html", "<p>sub</p>\n");
  write_file(root / "secret.txt", "outside the web root\n");

  int port_base = test::random_port_base();
  if (options.cameras) {
    camsim_.emplace(PTZCOV_BIN, kScene);
    if (!camsim_->ready()) throw std::runtime_error("camsim did not start");
    port_base = camsim_->port_base();
  }
  daemon::Service::Options so;
  so.state_dir = state_dir_;
  if (options.tokens) {
    so.tokens.add(daemon::Role::kViewer, kViewer);
    so.tokens.add(daemon::Role::kOperator, kOperator);
    so.tokens.add(daemon::Role::kAdmin, kAdmin);
  }
  service_ = std::make_unique<daemon::Service>(demo_config(port_base), std::move(so));

  api::ServerOptions o;
  o.port = 0;
  o.web_root = web_root_.string();
  o.idle_timeout_s = 30;
  if (options.server) options.server(o);
  server_ = std::make_unique<api::Server>(*service_, o);
  server_->start();
  port_ = server_->port();
  if (options.cameras) {
    if (options.paused) service_->pause();
    service_->start();
  }
}

Harness::~Harness() {
  server_->stop();
  service_->stop();
}

HttpReply Harness::get(const std::string& target, const std::string& token) {
  return request(port_, "GET", target, {}, token.empty() ? Headers{} : bearer(token));
}

HttpReply Harness::send(const std::string& method, const std::string& target,
                        const nlohmann::json& body, const std::string& token) {
  Headers h = bearer(token);
  h.emplace_back("Content-Type", "application/json");
  return request(port_, method, target, body.is_null() ? std::string() : body.dump(), h);
}

std::string snapshot_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = test::slurp(e.path());
  }
  std::string out;
  for (const auto& [name, content] : files) out += name + "\n" + content + "\n";
  return out;
}

}  // namespace ptzcov::api_test
