#include "ptzcov/test/camsim_process.hpp"

#include <unistd.h>

#include <cstdio>
#include <random>

namespace ptzcov::test {

int random_port_base(unsigned salt) {
  std::mt19937 rng((static_cast<unsigned>(::getpid()) + salt * 7919u) * 2654435761u);
  return kPortBaseMin +
         static_cast<int>(rng() % static_cast<unsigned>(kPortBaseMax - kPortBaseMin));
}

CamsimProcess::CamsimProcess(std::string ptzcov_bin, std::string scene, std::string only,
                             int port_base)
    : bin_(std::move(ptzcov_bin)), scene_(std::move(scene)), only_(std::move(only)) {
  port_base_ = port_base > 0 ? port_base : random_port_base();
  // A taken port makes camsim exit at once: try another base, drawn afresh so that a crowded
  // neighbourhood of ports is left rather than stepped through.
  for (unsigned attempt = 1; attempt <= 8 && !launch(); ++attempt)
    port_base_ = port_base > 0 ? port_base_ + 7 : random_port_base(attempt);
}

bool CamsimProcess::launch() {
  std::vector<std::string> args{bin_, "camsim", scene_, "--port-base", std::to_string(port_base_)};
  if (!only_.empty()) args.insert(args.end(), {"--only", only_});
  const auto log =
      scratch_dir("camsim") / ("camsim-" + std::to_string(port_base_) + only_ + ".log");
  process_ = std::make_unique<ChildProcess>(args, log);
  ready_ = process_->wait_for_output("camsim: ready", std::chrono::seconds(10));
  return ready_;
}

bool CamsimProcess::restart() {
  process_->kill();
  return launch();
}

std::string CamsimProcess::print_config(bool find_tags) const {
  std::vector<std::string> args = {
      bin_, "camsim", scene_, "--port-base", std::to_string(port_base_), "--print-config"};
  if (!find_tags) args.push_back("--no-tags");
  const Outcome o = run(args);
  return o.code == 0 ? o.out : std::string{};
}

}  // namespace ptzcov::test
