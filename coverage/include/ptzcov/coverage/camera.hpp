// Camera: one PTZ camera of the model: fixed position, unit optical axis, half-angle, sensing
// parameters (per camera, footnote 4) and the physical limits its targets are clamped to.
#pragma once

#include <numbers>
#include <variant>

#include <Eigen/Core>

namespace ptzcov::coverage {

enum class Sensing {
  kUnlimited,  // (4a)/(12): Gaussian resolution quality about the range R
  kLimited,  // (4b)/(17): beta-shaped resolution quality, effective range (lambda+1)/lambda R cos a
};

struct SensingParams {
  double R = 7.0;       // desired sensing range, > 0
  double kappa = 3.0;   // zoom exponent of (3a), > 0
  double sigma = 2.0;   // depth spread of (3a), > 0
  double lambda = 2.0;  // shape of (3b), >= 0
};

// Directions within `half_angle` of `axis` (a unit vector).
struct ConeLimit {
  Eigen::VectorXd axis;
  double half_angle = std::numbers::pi;
};

// Pan about the mount's up axis (from forward towards left) and, in 3-D, tilt as elevation
// towards up. `frame` columns: forward, left[, up] (orthonormal, right-handed in 3-D). 2-D
// cameras use pan only. Pan angles may exceed [-pi, pi]; a span >= 2 pi is a full turn.
struct PanTiltLimit {
  Eigen::MatrixXd frame;
  double pan_min = -std::numbers::pi;
  double pan_max = std::numbers::pi;
  double tilt_min = -std::numbers::pi / 2;
  double tilt_max = std::numbers::pi / 2;
};

using DirectionLimit = std::variant<std::monostate, ConeLimit, PanTiltLimit>;

struct CameraLimits {
  // No limits by default: the half-angle stays in (0, pi/2) by construction of the laws.
  double alpha_min = 0.0;
  double alpha_max = std::numbers::pi / 2;
  DirectionLimit direction;
};

struct Camera {
  Eigen::VectorXd position;
  Eigen::VectorXd direction;  // unit length
  double half_angle = 0.3;    // alpha, radians, in (0, pi/2)
  SensingParams params;
  CameraLimits limits;
};

// Throws std::invalid_argument ("position: ...", "direction: ...") when the camera is unusable
// in a `dim`-dimensional model: wrong dimensions, non-finite values, a direction not of unit
// length (1e-9), a half-angle outside (0, pi/2), parameters out of their domains, or limits
// that are empty or malformed.
void validate(const Camera& camera, int dim);

}  // namespace ptzcov::coverage
