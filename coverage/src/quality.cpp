#include "ptzcov/coverage/quality.hpp"

#include <cmath>
#include <limits>

namespace ptzcov::coverage {

double perspective(const Camera& camera, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::VectorXd d = x - camera.position;
  const double r = d.norm();
  return r > 0.0 ? d.dot(camera.direction) / r : 0.0;
}

double range_limit(const Camera& camera, Sensing sensing) {
  const auto& p = camera.params;
  if (sensing == Sensing::kUnlimited || p.lambda == 0.0) {
    return std::numeric_limits<double>::infinity();
  }
  return (p.lambda + 1.0) / p.lambda * p.R * std::cos(camera.half_angle);
}

bool sees(const Camera& camera, Sensing sensing, const Eigen::Ref<const Eigen::VectorXd>& x) {
  return perspective(camera, x) >= std::cos(camera.half_angle) &&
         (x - camera.position).norm() <= range_limit(camera, sensing);
}

double quality(const Camera& camera, Sensing sensing, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const auto& p = camera.params;
  const double c = std::cos(camera.half_angle);
  const double s = perspective(camera, x);
  const double r = (x - camera.position).norm();
  if (sensing == Sensing::kUnlimited) {
    const double t = r - p.R;
    return std::pow(c, p.kappa) / (1.0 - c) * (s - c) *
           std::exp(-t * t / (2.0 * p.sigma * p.sigma));
  }
  return (p.lambda + 1.0) / (1.0 - c) * (s - c) * (c - p.lambda * r / ((p.lambda + 1.0) * p.R)) *
         std::pow(r / p.R, p.lambda);
}

}  // namespace ptzcov::coverage
