// Server: serves a scene's simulated cameras over HTTP, camera i on port_base + i (Beast inside).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "ptzcov/camsim/device.hpp"
#include "ptzcov/camsim/scene.hpp"

namespace ptzcov::camsim {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port_base = 8081;
  std::vector<std::size_t> only;  // camera indices to serve; empty = all
  int threads = 2;
  SimClock clock;  // empty = real time
};

// Session limits: a slow or hostile client cannot hold a socket or memory for long.
inline constexpr std::size_t kMaxHeaderBytes = 16u << 10;
inline constexpr std::size_t kMaxBodyBytes = 256u << 10;
inline constexpr int kReadTimeoutSeconds = 15;
inline constexpr int kSilentHoldSeconds = 30;  // how long a "silent" fault holds a connection

class Server {
 public:
  // Binds every served camera's port; throws std::runtime_error naming the port on failure.
  // The served cameras share one TagSet, starting as the scene's tags.
  Server(const Scene& scene, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  void start();  // runs the I/O threads
  void stop();   // closes listeners and sessions, joins the threads
  // Blocks SIGINT and SIGTERM in the calling thread and the threads it starts after, so that a
  // stop signal arriving before wait_for_signal() stays pending instead of killing the process
  // (camsim prints "ready" before it waits). Call it before start().
  static void block_stop_signals();
  // Waits until SIGINT or SIGTERM (which block_stop_signals() must have blocked) arrives.
  void wait_for_signal();

  // nullptr when that camera is not served (--only).
  SimDevice* device(std::size_t index);
  int port(std::size_t index) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptzcov::camsim
