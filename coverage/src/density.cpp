#include "ptzcov/coverage/density.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ptzcov::coverage {

double Density::operator()(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  double phi = base;
  for (const auto& g : gaussians) {
    phi += g.weight * std::exp(-(x - g.mean).squaredNorm() / (2.0 * g.sigma * g.sigma));
  }
  return phi;
}

void validate(const Density& density, int dim) {
  if (!std::isfinite(density.base) || density.base < 0.0) {
    throw std::invalid_argument("base: must be finite and >= 0");
  }
  for (std::size_t k = 0; k < density.gaussians.size(); ++k) {
    const auto& g = density.gaussians[k];
    const std::string at = "gaussians[" + std::to_string(k) + "].";
    if (g.mean.size() != dim) {
      throw std::invalid_argument(at + "mean: expected " + std::to_string(dim) +
                                  " components, got " + std::to_string(g.mean.size()));
    }
    if (!g.mean.allFinite()) throw std::invalid_argument(at + "mean: must be finite");
    if (!std::isfinite(g.sigma) || g.sigma <= 0.0) {
      throw std::invalid_argument(at + "sigma: must be finite and > 0");
    }
    if (!std::isfinite(g.weight) || g.weight < 0.0) {
      throw std::invalid_argument(at + "weight: must be finite and >= 0");
    }
  }
}

}  // namespace ptzcov::coverage
