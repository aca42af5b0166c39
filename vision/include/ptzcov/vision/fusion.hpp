// Fusion: one position for a tag from several sightings (cameras, snapshots), weighted by how well
// each fixes it, with the sightings far from the consensus rejected.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace ptzcov::vision {

struct Observation {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double sigma_m = 0.0;  // > 0
};

// A sighting is an outlier when it is farther from the consensus than
// max(outlier_floor_m, outlier_sigmas * its own sigma).
struct FusionOptions {
  double outlier_sigmas = 4.0;
  double outlier_floor_m = 0.15;
};

struct Fused {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double uncertainty_m = 0.0;        // 1-sigma of the weighted mean of the inliers
  std::vector<std::size_t> inliers;  // indices into the input, rising
  std::vector<std::size_t> outliers;
};

// Starts from the weighted median of each coordinate (robust to a minority of outliers), then
// alternates inverse-variance means and rejection until the inlier set is stable. Throws
// std::invalid_argument for no observations or a non-positive sigma.
Fused fuse(std::span<const Observation> observations, const FusionOptions& options = {});

}  // namespace ptzcov::vision
