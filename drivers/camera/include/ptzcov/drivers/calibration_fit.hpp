// CalibrationFit: a calibration cut to the native ranges a camera advertises, so that no target
// computed from it is one the camera refuses.
#pragma once

#include <string>
#include <vector>

#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

struct CalibrationFit {
  // The calibration with each axis restricted to its overlap with the advertised range (the
  // same native <-> angle map, on a shorter interval), so the model's limits are the camera's.
  Calibration calibration;
  // Where moves go: the overlap per axis. An axis without overlap (or that the camera does not
  // advertise) is not present() and is never moved.
  Range pan, tilt, zoom;
  // One line per axis whose calibrated range leaves the advertised one; empty when they agree.
  std::vector<std::string> mismatches;

  // The move clamped into the overlaps (and onto a stepped axis' grid); axes that cannot move
  // are dropped.
  MoveRequest clamp(const MoveRequest& move) const;
  // Where the camera ends up when sent `pose`: clamp()'s values, the axes it cannot move as
  // they are. What the loop judges convergence by, so that a camera whose resolution cannot hit
  // the exact target still comes to rest.
  NativePose reachable(const NativePose& pose) const;
};

CalibrationFit fit_calibration(const Calibration& calibration, const PtzRanges& advertised);

}  // namespace ptzcov::drivers
