// What the ptzcovd tests drive: the daemon process, a REST client and a WebSocket client.
#pragma once

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "ptzcov/test/camsim_process.hpp"
#include "ptzcov/test/process.hpp"

namespace ptzcov::test {

inline const std::string kAdminToken = "admin-token-for-tests-0001";
inline const std::string kOperatorToken = "operator-token-for-tests-01";
inline const std::string kViewerToken = "viewer-token-for-tests-0001";

// A JSON [x, y, z] as a vector, and the angle between two vectors in degrees: what the tests
// compare states and the simulator's output with.
inline Eigen::Vector3d vec(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}
inline double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

// Writes a ptzcovd config for `sim` (loop timings shortened for tests) and a token file into
// `dir`; returns the config's path.
std::filesystem::path write_daemon_files(const CamsimProcess& sim, const std::filesystem::path& dir,
                                         const nlohmann::json& loop_overrides = {});

// Every file of a state directory but its lock, name -> bytes: what a test compares to show that
// something changed nothing.
std::map<std::string, std::string> state_files(const std::filesystem::path& state_dir);

class DaemonProcess {
 public:
  // ptzcovd --config dir/config.json --state-dir dir/state --listen 127.0.0.1:0
  //         --token-file dir/tokens.txt [extra_args...]; waits for its "listening on" line.
  explicit DaemonProcess(const std::filesystem::path& dir, const std::string& log_name = "ptzcovd",
                         const std::vector<std::string>& extra_args = {});
  bool ready() const noexcept { return port_ > 0; }
  int port() const noexcept { return port_; }
  ChildProcess& process() { return *process_; }

 private:
  std::unique_ptr<ChildProcess> process_;
  int port_ = 0;
};

struct Reply {
  int status = 0;  // 0: no response
  std::string body;
  std::string content_type;
  nlohmann::json json() const;
};

Reply http(int port, const std::string& method, const std::string& target,
           const std::string& body = {}, const std::string& token = kAdminToken);

// Polls GET /state until `pred` holds; returns the state, or nothing at the timeout.
std::optional<nlohmann::json> wait_for_state(int port,
                                             const std::function<bool(const nlohmann::json&)>& pred,
                                             std::chrono::milliseconds timeout);

// A raw TCP connection to 127.0.0.1:port from `source` (any 127.0.0.0/8 address: another peer
// to the daemon), for half-sent requests. Every read has a deadline.
class RawConnection {
 public:
  RawConnection(int port, const std::string& source = "127.0.0.1");
  ~RawConnection();
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;
  bool connected() const noexcept { return fd_ >= 0; }
  bool send(const std::string& bytes);  // false: the connection is gone
  // Reads until the peer closes (true) or `timeout` passes (false); what came is appended.
  bool closed_within(std::chrono::milliseconds timeout, std::string* received = nullptr);
  // Reads until `received` holds a complete response head and its Content-Length body, the
  // peer closes, or `timeout` passes; returns the status (0: no complete response).
  int response_within(std::chrono::milliseconds timeout, std::string* received);

 private:
  int fd_ = -1;
  bool eof_ = false;
};

// The status and body of an HTTP response at the start of `raw` (0 when there is none).
Reply parse_response(const std::string& raw);

class StreamClient {
 public:
  StreamClient(int port, const std::string& token = kViewerToken);
  ~StreamClient();
  bool connected() const noexcept { return connected_; }
  // The next message, or nothing when none came within `timeout` or the connection closed.
  std::optional<nlohmann::json> next(std::chrono::milliseconds timeout);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool connected_ = false;
};

}  // namespace ptzcov::test
