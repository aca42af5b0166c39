// Seeded random scenarios (2-D and 3-D, both sensing models) and a brute-force reference
// diagram, for property tests of the core.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ptzcov/coverage/camera.hpp"
#include "ptzcov/coverage/diagram.hpp"
#include "ptzcov/coverage/site.hpp"

namespace ptzcov::test {

struct RandomScenario {
  coverage::Site site;
  coverage::Model model;
  std::vector<coverage::Camera> cameras;
};

struct RandomOptions {
  int dim = 2;
  coverage::Sensing sensing = coverage::Sensing::kUnlimited;
  int resolution = 80;  // cells per axis (3-D: per axis too)
  int cameras = 3;
  bool heterogeneous = true;  // per-camera R, kappa, sigma, lambda
  // Boxes in the middle of the site (cameras stay on its faces, outside every box); some are
  // zero-thickness walls and some have faces on cell centres, the closed boundary's hard case.
  int obstacles = 0;
};

// Cameras on the box's faces looking inwards, random half-angles in [8, 45] degrees,
// a base plus 1-3 Gaussians.
RandomScenario random_scenario(std::uint64_t seed, const RandomOptions& options);

// The diagram by definition: every cell, every camera, scalar code from quality.hpp and
// obstacle.hpp (a camera sees a cell only along a clear line of sight).
coverage::Diagram brute_force_diagram(const coverage::Site& site, const coverage::Model& model,
                                      const std::vector<coverage::Camera>& cameras);

// The four model variants property tests run on, as gtest parameters.
struct ModelCase {
  int dim;
  coverage::Sensing sensing;
};

inline auto all_model_cases() {
  using coverage::Sensing;
  return ::testing::Values(ModelCase{2, Sensing::kUnlimited}, ModelCase{2, Sensing::kLimited},
                           ModelCase{3, Sensing::kUnlimited}, ModelCase{3, Sensing::kLimited});
}

inline std::string model_case_name(const ::testing::TestParamInfo<ModelCase>& info) {
  return std::to_string(info.param.dim) + "d_" +
         (info.param.sensing == coverage::Sensing::kLimited ? "limited" : "unlimited");
}

}  // namespace ptzcov::test
