// Harness: a real daemon::Service on the demo scene's configuration (state in a scratch
// directory, three tokens), an in-process api::Server on an ephemeral loopback port, and,
// when the loop runs, real `ptzcov camsim` cameras.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "client.hpp"
#include "ptzcov/api/server.hpp"
#include "ptzcov/daemon/service.hpp"
#include "ptzcov/test/camsim_process.hpp"

namespace ptzcov::api_test {

inline const std::string kViewer = "viewer-token-0123456789abcdef";
inline const std::string kOperator = "operator-token-0123456789abcdef";
inline const std::string kAdmin = "admin-token-0123456789abcdef";

inline Headers bearer(const std::string& token) {
  return {{"Authorization", "Bearer " + token}};
}

class Harness {
 public:
  struct Options {
    bool cameras = false;  // start camsim and the Service's loop (paused first when asked)
    bool paused = true;    // with cameras: pause before the loop starts; iterate with step()
    bool tokens = true;    // false: a Service without any token
    std::function<void(api::ServerOptions&)> server;  // adjust the server's options
  };
  explicit Harness(Options options);
  ~Harness();

  daemon::Service& service() { return *service_; }
  api::Server& server() { return *server_; }
  unsigned short port() const { return port_; }
  const std::filesystem::path& state_dir() const { return state_dir_; }
  const std::filesystem::path& web_root() const { return web_root_; }

  HttpReply get(const std::string& target, const std::string& token = kViewer);
  HttpReply send(const std::string& method, const std::string& target, const nlohmann::json& body,
                 const std::string& token = kAdmin);

 private:
  std::optional<test::CamsimProcess> camsim_;
  std::filesystem::path state_dir_, web_root_;
  std::unique_ptr<daemon::Service> service_;
  std::unique_ptr<api::Server> server_;
  unsigned short port_ = 0;
};

// Every file under `dir` with its content, for byte-identity checks.
std::string snapshot_files(const std::filesystem::path& dir);

}  // namespace ptzcov::api_test
