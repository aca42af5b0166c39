// DensityLimits: what a density may hold on a given site so that every iteration stays finite.
#pragma once

#include <limits>
#include <string>

#include "ptzcov/coverage/density.hpp"
#include "ptzcov/coverage/grid.hpp"

namespace ptzcov::daemon {

// Weights (and the base) up to kMaxWeight; Gaussians no narrower than half the grid's finest
// spacing (a narrower one falls between cell centres: it vanishes, or spikes one cell) and no
// wider than ten times the site's diagonal (beyond that it is the base). A weight of 1e308 was
// accepted before these, and every later iteration failed on non-finite directions.
struct DensityLimits {
  static constexpr double kMaxWeight = 1e6;
  static constexpr double kMinSigmaPerSpacing = 0.5;
  static constexpr double kMaxSigmaPerDiagonal = 10.0;

  double min_sigma = 0.0;
  double max_sigma = std::numeric_limits<double>::infinity();

  static DensityLimits of(const coverage::Grid& grid);

  // Throw fields::FieldError naming "<path>.sigma", "<path>.weight" or `path` (the base).
  void check_gaussian(double sigma, double weight, const std::string& path) const;
  void check_base(double base, const std::string& path) const;
  // Every component, named "<path>.gaussians[i]..." ("gaussians[i]..." when path is empty).
  void check(const coverage::Density& density, const std::string& path) const;
};

}  // namespace ptzcov::daemon
