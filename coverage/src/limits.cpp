#include "ptzcov/coverage/limits.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ptzcov::coverage {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Any unit vector perpendicular to `axis`, chosen deterministically.
Eigen::VectorXd some_perpendicular(const Eigen::VectorXd& axis) {
  Eigen::Index least = 0;
  axis.cwiseAbs().minCoeff(&least);
  Eigen::VectorXd e = Eigen::VectorXd::Unit(axis.size(), least);
  e -= e.dot(axis) * axis;
  return e.normalized();
}

Eigen::VectorXd clamp_to_cone(const ConeLimit& cone, const Eigen::VectorXd& v) {
  if (cone.half_angle >= std::numbers::pi) return v;
  const double c = std::clamp(v.dot(cone.axis), -1.0, 1.0);
  if (std::acos(c) <= cone.half_angle) return v;
  Eigen::VectorXd w = v - c * cone.axis;
  const double wn = w.norm();
  w = wn > 1e-12 ? Eigen::VectorXd(w / wn) : some_perpendicular(cone.axis);
  return std::cos(cone.half_angle) * cone.axis + std::sin(cone.half_angle) * w;
}

// Pan in [pan_min, pan_max] nearest to `pan` on the circle; `inside` tells whether it moved.
double clamp_pan(const PanTiltLimit& limit, double pan, bool& inside) {
  inside = true;
  if (limit.pan_max - limit.pan_min >= kTwoPi) return pan;
  double p = limit.pan_min + std::fmod(pan - limit.pan_min, kTwoPi);
  if (p < limit.pan_min) p += kTwoPi;
  if (p <= limit.pan_max) return p;
  inside = false;
  const double past_max = p - limit.pan_max;
  const double before_min = limit.pan_min + kTwoPi - p;
  return past_max <= before_min ? limit.pan_max : limit.pan_min;
}

Eigen::VectorXd clamp_to_pan_tilt(const PanTiltLimit& limit, const Eigen::VectorXd& v) {
  const PanTilt pt = to_pan_tilt(limit, v);
  bool inside = true;
  const double pan = clamp_pan(limit, pt.pan, inside);
  if (v.size() == 2) return from_pan_tilt(limit, {pan, 0.0});
  if (inside)
    return from_pan_tilt(limit, {pan, std::clamp(pt.tilt, limit.tilt_min, limit.tilt_max)});
  // Outside the pan range the nearest point lies on a boundary meridian (a great half-circle
  // through the up axis). On each, closeness is cos(tilt - t*) for the projection's angle t*,
  // which may lie beyond +-90 degrees, so the nearest tilt is t* if in range, else the end
  // nearer around the circle: compare the candidates directly.
  const Eigen::VectorXd up = limit.frame.col(2);
  Eigen::VectorXd best;
  double best_dot = -2.0;
  for (const double b : {limit.pan_min, limit.pan_max}) {
    const Eigen::VectorXd h = std::cos(b) * limit.frame.col(0) + std::sin(b) * limit.frame.col(1);
    const double projected = std::atan2(v.dot(up), v.dot(h));
    for (const double tilt :
         {limit.tilt_min, limit.tilt_max, std::clamp(projected, limit.tilt_min, limit.tilt_max)}) {
      Eigen::VectorXd d = from_pan_tilt(limit, {b, tilt});
      if (const double dot = d.dot(v); dot > best_dot) {
        best_dot = dot;
        best = std::move(d);
      }
    }
  }
  return best;
}

}  // namespace

PanTilt to_pan_tilt(const PanTiltLimit& limit, const Eigen::VectorXd& direction) {
  const double f = direction.dot(limit.frame.col(0));
  const double l = direction.dot(limit.frame.col(1));
  if (direction.size() == 2) return {std::atan2(l, f), 0.0};
  const double u = direction.dot(limit.frame.col(2));
  return {std::atan2(l, f), std::atan2(u, std::hypot(f, l))};
}

Eigen::VectorXd from_pan_tilt(const PanTiltLimit& limit, PanTilt angles) {
  const double ct = std::cos(angles.tilt);
  Eigen::VectorXd v =
      ct * (std::cos(angles.pan) * limit.frame.col(0) + std::sin(angles.pan) * limit.frame.col(1));
  if (limit.frame.cols() == 3) v += std::sin(angles.tilt) * limit.frame.col(2);
  return v;
}

Eigen::VectorXd clamp_direction(const DirectionLimit& limit, const Eigen::VectorXd& target) {
  if (const auto* cone = std::get_if<ConeLimit>(&limit)) return clamp_to_cone(*cone, target);
  if (const auto* pt = std::get_if<PanTiltLimit>(&limit)) return clamp_to_pan_tilt(*pt, target);
  return target;
}

double clamp_half_angle(const CameraLimits& limits, double alpha) {
  return std::clamp(alpha, limits.alpha_min, limits.alpha_max);
}

}  // namespace ptzcov::coverage
