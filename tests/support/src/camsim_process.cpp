#include "ptzcov/test/camsim_process.hpp"

#include <unistd.h>

#include <cstdio>
#include <random>

namespace ptzcov::test {

int random_port_base() {
  std::mt19937 rng(static_cast<unsigned>(::getpid()) * 2654435761u);
  return 20000 + static_cast<int>(rng() % 30000);
}

CamsimProcess::CamsimProcess(std::string ptzcov_bin, std::string scene, std::string only,
                             int port_base)
    : bin_(std::move(ptzcov_bin)), scene_(std::move(scene)), only_(std::move(only)) {
  port_base_ = port_base > 0 ? port_base : random_port_base();
  // A taken port makes camsim exit at once; step to other bases (they are 7 apart so that a
  // scene's consecutive ports never overlap the previous attempt's).
  for (int attempt = 0; attempt < 5 && !launch(); ++attempt) port_base_ += 7;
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
