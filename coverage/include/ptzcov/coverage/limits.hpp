// Physical limits: the nearest reachable direction and half-angle to a law's target.
#pragma once

#include <Eigen/Core>

#include "ptzcov/coverage/camera.hpp"

namespace ptzcov::coverage {

// The reachable unit direction closest in angle to `target` (a unit vector). Since every
// coverage objective is linear in v on a fixed cell, the closest direction is also the best
// reachable one, so clamping keeps the laws' monotonicity.
Eigen::VectorXd clamp_direction(const DirectionLimit& limit, const Eigen::VectorXd& target);

// [alpha_min, alpha_max] clamp; an unbounded camera keeps `alpha` unchanged.
double clamp_half_angle(const CameraLimits& limits, double alpha);

// Pan/tilt angles of a unit direction in a limit's mount frame (tilt is 0 in 2-D).
struct PanTilt {
  double pan;
  double tilt;
};
PanTilt to_pan_tilt(const PanTiltLimit& limit, const Eigen::VectorXd& direction);
Eigen::VectorXd from_pan_tilt(const PanTiltLimit& limit, PanTilt angles);

}  // namespace ptzcov::coverage
