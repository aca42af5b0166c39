// CamsimProcess: a `ptzcov camsim` network on free loopback ports, for tests that need cameras.
#pragma once

#include <memory>
#include <string>

#include "ptzcov/test/process.hpp"

namespace ptzcov::test {

class CamsimProcess {
 public:
  // Starts `ptzcov_bin camsim scene` on a pseudo-random port base, retrying other bases when the
  // ports are taken, and waits for "camsim: ready". `only` restricts it to one camera id.
  CamsimProcess(std::string ptzcov_bin, std::string scene, std::string only = {},
                int port_base = 0);

  bool ready() const noexcept { return ready_; }
  int port_base() const noexcept { return port_base_; }
  void kill() { process_->kill(); }
  // Starts it again on the same ports (after kill()); returns whether it became ready.
  bool restart();
  // `ptzcov camsim scene --port-base N --print-config [--no-tags]`: a ptzcovd configuration for
  // it; without `find_tags` the scene's density is given and no tags are looked for.
  std::string print_config(bool find_tags = true) const;

 private:
  bool launch();
  std::string bin_, scene_, only_;
  int port_base_ = 0;
  bool ready_ = false;
  std::unique_ptr<ChildProcess> process_;
};

// Test servers listen below the kernel's ephemeral port range (32768..60999 by default on
// Linux), where the tests' own client connections and the daemons' port-0 listeners take their
// ports: a base drawn in there collides with live connections during a busy run.
inline constexpr int kPortBaseMin = 20000;
inline constexpr int kPortBaseMax = 32000;  // leaves room for a scene's ports and retry steps

// A pseudo-random base in [kPortBaseMin, kPortBaseMax) that differs between concurrently running
// test processes, and for each `salt` (a retry).
int random_port_base(unsigned salt = 0);

}  // namespace ptzcov::test
