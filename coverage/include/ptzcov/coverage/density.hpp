// Density: the event density phi, a non-negative base plus a sum of isotropic Gaussians.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ptzcov::coverage {

struct Gaussian {
  Eigen::VectorXd mean;
  double sigma = 1.0;   // standard deviation, > 0
  double weight = 1.0;  // peak height, >= 0 (not normalised)
};

struct Density {
  double base = 0.0;
  std::vector<Gaussian> gaussians;

  // phi(x) = base + sum_k weight_k exp(-|x - mean_k|^2 / (2 sigma_k^2)).
  double operator()(const Eigen::Ref<const Eigen::VectorXd>& x) const;
};

// Throws std::invalid_argument naming the offending component when the density is not finite,
// negative, has a non-positive sigma or a mean of the wrong dimension.
void validate(const Density& density, int dim);

}  // namespace ptzcov::coverage
