// ptzcov: dispatches to one subcommand per capability.
#include <cstdio>
#include <string_view>
#include <vector>

#include "commands.hpp"

namespace {

struct Command {
  std::string_view name;
  int (*run)(ptzcov::cli::Args);
  std::string_view summary;
};

constexpr Command kCommands[] = {
    {"simulate", ptzcov::cli::run_simulate,
     "run a coverage law offline on a scenario, print the trajectory, render PNGs"},
    {"plan", ptzcov::cli::run_plan,
     "choose N camera mounts among candidates by the converged H, with their poses"},
    {"camsim", ptzcov::cli::run_camsim, "serve a scene's simulated ONVIF PTZ cameras on loopback"},
    {"probe", ptzcov::cli::run_probe,
     "query one ONVIF camera: device, profiles, PTZ ranges, status"},
    {"detect", ptzcov::cli::run_detect, "detect AprilTags in images, with their poses"},
    {"token", ptzcov::cli::run_token, "new, list and revoke ptzcovd's API tokens (hashes at rest)"},
    {"calibrate", ptzcov::cli::run_calibrate,
     "measure a camera's angle of view and pan/tilt maps; write its calibration block"},
};

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: ptzcov COMMAND [ARGS...]\n\ncommands:\n");
  for (const auto& c : kCommands) {
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  }
  std::fprintf(out, "\n'ptzcov COMMAND --help' describes one command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string_view name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return 0;
  }
  std::vector<std::string_view> args(argv + 2, argv + argc);
  for (const auto& c : kCommands) {
    if (c.name == name) return c.run(args);
  }
  std::fprintf(stderr, "ptzcov: unknown command '%.*s'\n", static_cast<int>(name.size()),
               name.data());
  print_usage(stderr);
  return 2;
}
