#include "ptzcov/coverage/centroid.hpp"

#include <cmath>
#include <stdexcept>

namespace ptzcov::coverage {
namespace {

void require_aperture(double delta) {
  if (!(delta > 0.0 && delta < 1.0)) {
    throw std::invalid_argument("delta: centroidal aperture must be in (0, 1)");
  }
}

}  // namespace

double centroidal_half_angle_unlimited(double delta, double kappa) {
  require_aperture(delta);
  if (!(kappa > 0.0) || !std::isfinite(kappa)) throw std::invalid_argument("kappa: must be > 0");
  const double k1 = kappa - 1.0;
  return std::acos(1.0 - (k1 * delta + std::sqrt(k1 * k1 * delta * delta + 4.0 * kappa * delta)) /
                             (2.0 * kappa));
}

double centroidal_half_angle_limited(double delta) {
  require_aperture(delta);
  return std::acos(1.0 - std::sqrt(delta));
}

}  // namespace ptzcov::coverage
