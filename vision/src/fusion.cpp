// Robust start, then reweighting: a few iterations at most for the handful of sightings a tag has.
#include "ptzcov/vision/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace ptzcov::vision {

namespace {

double weighted_median(std::span<const Observation> obs, int axis) {
  std::vector<std::size_t> order(obs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return obs[a].position[axis] < obs[b].position[axis];
  });
  double total = 0.0;
  for (const auto& o : obs) total += 1.0 / (o.sigma_m * o.sigma_m);
  double acc = 0.0;
  for (std::size_t i : order) {
    acc += 1.0 / (obs[i].sigma_m * obs[i].sigma_m);
    if (acc >= 0.5 * total) return obs[i].position[axis];
  }
  return obs[order.back()].position[axis];
}

}  // namespace

Fused fuse(std::span<const Observation> obs, const FusionOptions& options) {
  if (obs.empty()) throw std::invalid_argument("observations: at least one is needed");
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!(std::isfinite(obs[i].sigma_m) && obs[i].sigma_m > 0.0) || !obs[i].position.allFinite()) {
      throw std::invalid_argument("observations[" + std::to_string(i) +
                                  "]: sigma_m must be > 0 and the position finite");
    }
  }
  Eigen::Vector3d centre(weighted_median(obs, 0), weighted_median(obs, 1), weighted_median(obs, 2));
  Fused out;
  std::vector<bool> inlier(obs.size(), false);
  for (int iteration = 0; iteration < 10; ++iteration) {
    std::vector<bool> next(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const double gate =
          std::max(options.outlier_floor_m, options.outlier_sigmas * obs[i].sigma_m);
      next[i] = (obs[i].position - centre).norm() <= gate;
    }
    if (std::none_of(next.begin(), next.end(), [](bool b) { return b; })) {
      // Nobody agrees with the consensus: trust the single best-constrained sighting.
      const auto best = std::min_element(obs.begin(), obs.end(), [](const auto& a, const auto& b) {
        return a.sigma_m < b.sigma_m;
      });
      next[static_cast<std::size_t>(best - obs.begin())] = true;
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight = 0.0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      if (!next[i]) continue;
      const double w = 1.0 / (obs[i].sigma_m * obs[i].sigma_m);
      sum += w * obs[i].position;
      weight += w;
    }
    centre = sum / weight;
    out.uncertainty_m = 1.0 / std::sqrt(weight);
    const bool stable = next == inlier;
    inlier = std::move(next);
    if (stable) break;
  }
  out.position = centre;
  for (std::size_t i = 0; i < obs.size(); ++i)
    (inlier[i] ? out.inliers : out.outliers).push_back(i);
  return out;
}

}  // namespace ptzcov::vision
