// The diagram kernel against the model's definition, cell by cell, on seeded random scenarios.
#include <gtest/gtest.h>

#include <cmath>

#include "kernel.hpp"
#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/quality.hpp"
#include "random_scenarios.hpp"

namespace ptzcov {
namespace {

using coverage::Sensing;

class KernelVsDefinition : public ::testing::TestWithParam<test::ModelCase> {};

TEST_P(KernelVsDefinition, SameOwnersAndIntegralsAsBruteForce) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const auto s = test::random_scenario(seed * 7919 + static_cast<std::uint64_t>(dim),
                                         {.dim = dim,
                                          .sensing = sensing,
                                          .resolution = dim == 2 ? 90 : 28,
                                          .cameras = 2 + static_cast<int>(seed % 4)});
    const auto fast = engine.diagram(s.site, s.model, s.cameras, {.raster = true});
    const auto ref = test::brute_force_diagram(s.site, s.model, s.cameras);
    // Row culling may skip no visible cell: owners agree everywhere (q differs only in the last
    // bits of exp, far below any gap between two cameras' qualities on these scenarios).
    std::size_t mismatches = 0;
    for (std::size_t j = 0; j < ref.raster->owner.size(); ++j) {
      mismatches += fast.raster->owner[j] != ref.raster->owner[j];
      EXPECT_NEAR(fast.raster->quality[j], ref.raster->quality[j], 1e-13) << "cell " << j;
    }
    EXPECT_EQ(mismatches, 0u) << "seed " << seed;
    EXPECT_NEAR(fast.H, ref.H, 1e-12 * std::abs(ref.H)) << "seed " << seed;
    for (std::size_t i = 0; i < s.cameras.size(); ++i) {
      const auto& a = fast.cells[i];
      const auto& b = ref.cells[i];
      EXPECT_EQ(a.cells, b.cells);
      EXPECT_EQ(a.empty, b.empty);
      EXPECT_NEAR(a.mass, b.mass, 1e-11 * std::max(1.0, b.mass));
      EXPECT_LT((a.perspective - b.perspective).norm(), 1e-11);
      EXPECT_NEAR(a.aperture, b.aperture, 1e-11);
      EXPECT_NEAR(a.centroidal_half_angle, b.centroidal_half_angle, 1e-9);
      EXPECT_NEAR(a.coverage, b.coverage, 1e-11 * std::max(1.0, std::abs(b.coverage)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, KernelVsDefinition, test::all_model_cases(),
                         test::model_case_name);

TEST(Kernel, ResultsDoNotDependOnThreadCount) {
  const auto s = test::random_scenario(42, {.dim = 3, .resolution = 30, .cameras = 5});
  coverage::Engine one({.threads = 1});
  coverage::Engine three({.threads = 3});
  const auto a = one.diagram(s.site, s.model, s.cameras);
  const auto b = three.diagram(s.site, s.model, s.cameras);
  EXPECT_EQ(a.H, b.H);  // bit-identical, not merely close
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    EXPECT_EQ(a.cells[i].mass, b.cells[i].mass);
    EXPECT_EQ(a.cells[i].perspective, b.cells[i].perspective);
    EXPECT_EQ(a.cells[i].centroidal_half_angle, b.cells[i].centroidal_half_angle);
  }
}

// The candidate interval of a row must contain every cell the camera sees, for any pose.
TEST(Kernel, RowCandidatesCoverEveryVisibleCell) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::int64_t nx = 64;
  const double x_min = -4.0, dx = 0.125;
  for (int trial = 0; trial < 4000; ++trial) {
    coverage::Camera cam;
    cam.position = Eigen::Vector3d(3 * u(rng), 3 * u(rng), 3 * u(rng));
    Eigen::Vector3d v(u(rng), u(rng), u(rng));
    if (trial % 5 == 0) v = Eigen::Vector3d(1, 0, 0) + 1e-9 * v;  // axis along the row
    cam.direction = v.normalized();
    cam.half_angle = (0.5 + 44.0 * (u(rng) + 1.0)) * std::numbers::pi / 180.0;
    const Sensing sensing = trial % 2 ? Sensing::kLimited : Sensing::kUnlimited;
    const auto k = coverage::detail::make_kernel_camera(cam, sensing);
    const double y = trial % 7 == 0 ? cam.position[1] : 3 * u(rng);  // rows through the apex too
    const double z = trial % 7 == 0 ? cam.position[2] : 3 * u(rng);
    const auto range = coverage::detail::row_candidates(k, sensing, y, z, x_min, dx, nx);
    for (std::int64_t j = 0; j < nx; ++j) {
      const Eigen::Vector3d x(x_min + (static_cast<double>(j) + 0.5) * dx, y, z);
      if (coverage::sees(cam, sensing, x)) {
        ASSERT_TRUE(j >= range.lo && j < range.hi) << "trial " << trial << " cell " << j;
      }
    }
  }
}

}  // namespace
}  // namespace ptzcov
