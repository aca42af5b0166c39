// Camera model: a calibrated camera as the coverage core sees it (its limits, and a pose as a
// coverage::Camera), shared by the daemon's loop and the offline simulator so both model the
// same cameras.
#pragma once

#include "ptzcov/coverage/camera.hpp"
#include "ptzcov/drivers/calibration.hpp"

namespace ptzcov::drivers {

// The physical limits the core clamps targets to: pan/tilt ranges about the mount's axes and
// the zoom table's half-angle range.
coverage::CameraLimits limits_of(const Calibration& calibration);

// The core's camera at `pose` with the calibration's limits. The half-angle is kept inside the
// core's open (0, 90) degrees and the half-angle limits widened to hold it: the law's clamp
// must never pull a camera off a pose it already has (H could fall).
coverage::Camera model_camera(const Calibration& calibration, const ModelPose& pose,
                              const coverage::SensingParams& params);

// Which axes a camera moves (a zoom-only unit: no pan or tilt; a fixed camera: none).
struct MovableAxes {
  bool pan = true;
  bool tilt = true;
  bool zoom = true;
};

// As above, with every axis the camera cannot move pinned where it is: a degenerate pan or tilt
// range at the pose's angle, a half-angle range of the pose's alpha. The law then moves only the
// axes the camera has, and each camera's step is still an ascent step on its own cell (its
// target clamped to a set that holds its pose), so H still never falls (Theorem 4).
coverage::Camera model_camera(const Calibration& calibration, const ModelPose& pose,
                              const coverage::SensingParams& params, const MovableAxes& movable);

}  // namespace ptzcov::drivers
