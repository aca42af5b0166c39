// The ptzcov subcommands: each takes its own arguments (after the command name) and returns
// the process exit code.
#pragma once

#include "ptzcov/cli/args.hpp"

namespace ptzcov::cli {

int run_simulate(Args args);
int run_plan(Args args);       // tools/ptzcov/plan.cpp: choose camera mounts among candidates
int run_camsim(Args args);     // tools/ptzcov/camsim.cpp: serve simulated ONVIF cameras
int run_probe(Args args);      // tools/ptzcov/probe.cpp: query one ONVIF camera
int run_detect(Args args);     // tools/ptzcov/detect.cpp: AprilTags in image files
int run_calibrate(Args args);  // tools/ptzcov/calibrate.cpp: measure a camera's calibration
int run_token(Args args);      // tools/ptzcov/token.cpp: the daemon's token file

}  // namespace ptzcov::cli
