#include "ptzcov/daemon/density_limits.hpp"

#include <algorithm>
#include <cstdio>

#include "ptzcov/fields/field_error.hpp"
#include "ptzcov/fields/reader.hpp"

namespace ptzcov::daemon {
namespace {

std::string number_text(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

}  // namespace

DensityLimits DensityLimits::of(const coverage::Grid& grid) {
  double finest = std::numeric_limits<double>::infinity();
  for (int d = 0; d < grid.dim(); ++d) finest = std::min(finest, grid.spacing(d));
  DensityLimits limits;
  limits.min_sigma = kMinSigmaPerSpacing * finest;
  limits.max_sigma = kMaxSigmaPerDiagonal * (grid.max() - grid.min()).norm();
  return limits;
}

void DensityLimits::check_gaussian(double sigma, double weight, const std::string& path) const {
  if (sigma < min_sigma || sigma > max_sigma) {
    throw fields::FieldError(fields::join(path, "sigma"),
                             "must be in [" + number_text(min_sigma) + ", " +
                                 number_text(max_sigma) +
                                 "] m (half the grid's finest spacing to ten times the site's "
                                 "diagonal)");
  }
  if (weight > kMaxWeight) {
    throw fields::FieldError(fields::join(path, "weight"),
                             "must be <= " + number_text(kMaxWeight) + " (the largest weight)");
  }
}

void DensityLimits::check_base(double base, const std::string& path) const {
  if (base > kMaxWeight)
    throw fields::FieldError(path,
                             "must be <= " + number_text(kMaxWeight) + " (the largest weight)");
}

void DensityLimits::check(const coverage::Density& density, const std::string& path) const {
  check_base(density.base, fields::join(path, "base"));
  for (std::size_t k = 0; k < density.gaussians.size(); ++k) {
    const auto& g = density.gaussians[k];
    check_gaussian(g.sigma, g.weight, fields::index(fields::join(path, "gaussians"), k));
  }
}

}  // namespace ptzcov::daemon
