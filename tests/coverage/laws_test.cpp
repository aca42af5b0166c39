// The laws' defining properties: monotone H (Theorems 3, 4), valid half-angles, fixed points
// that satisfy Theorems 1 and 2, and the paper's qualitative Fig. 4 results.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/scenario/scenario.hpp"
#include "random_scenarios.hpp"

namespace ptzcov {
namespace {

using coverage::Sensing;

scenario::Scenario load(const std::string& name) {
  std::ifstream in(std::string(PTZCOV_SHARED_DIR) + "/spec/scenarios/" + name);
  std::stringstream text;
  text << in.rdbuf();
  return scenario::parse_scenario_text(text.str());
}

class LawProperties : public ::testing::TestWithParam<test::ModelCase> {};

// Theorem 4: H never decreases along (24) (up to the rounding of a sum, 1e-12 relative), and
// every half-angle stays in (0, pi/2).
TEST_P(LawProperties, DiscreteLawNeverDecreasesH) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  for (std::uint64_t seed = 200; seed < 210; ++seed) {
    auto s = test::random_scenario(
        seed, {.dim = dim, .sensing = sensing, .resolution = dim == 2 ? 120 : 36, .cameras = 4});
    const auto traj = coverage::simulate(engine, s.site, s.model, s.cameras, {.iterations = 25});
    for (std::size_t k = 1; k < traj.size(); ++k) {
      EXPECT_GE(traj[k].H, traj[k - 1].H - 1e-12 * std::abs(traj[k - 1].H))
          << "seed " << seed << " iteration " << k;
      for (const auto& c : traj[k].cameras) {
        EXPECT_GT(c.half_angle, 0.0);
        EXPECT_LT(c.half_angle, std::numbers::pi / 2);
        EXPECT_NEAR(c.direction.norm(), 1.0, 1e-12);
      }
    }
    EXPECT_GT(traj.back().H, traj.front().H);
  }
}

// Theorem 3: with a small Euler step the continuous law increases H too.
TEST_P(LawProperties, ContinuousLawWithSmallStepNeverDecreasesH) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  for (std::uint64_t seed = 300; seed < 306; ++seed) {
    auto s = test::random_scenario(
        seed, {.dim = dim, .sensing = sensing, .resolution = dim == 2 ? 120 : 36, .cameras = 3});
    coverage::SimulationOptions opt{.law = coverage::Law::kContinuous,
                                    .iterations = 20,
                                    .continuous = {.dt = 0.02, .k_v = 1.0, .k_alpha = 1.0}};
    const auto traj = coverage::simulate(engine, s.site, s.model, s.cameras, opt);
    for (std::size_t k = 1; k < traj.size(); ++k) {
      EXPECT_GE(traj[k].H, traj[k - 1].H - 1e-9 * std::abs(traj[k - 1].H))
          << "seed " << seed << " iteration " << k;
    }
    EXPECT_GT(traj.back().H, traj.front().H);
  }
}

// Theorems 1 and 2: at convergence every camera looks at its normalised centroidal perspective
// with its centroidal half-angle. On a grid the law reaches an exact fixed point; we state
// 1e-9 for both residuals after 400 iterations.
TEST_P(LawProperties, ConvergedCamerasSatisfyOptimalityConditions) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  for (std::uint64_t seed = 400; seed < 404; ++seed) {
    auto s = test::random_scenario(
        seed, {.dim = dim, .sensing = sensing, .resolution = dim == 2 ? 100 : 30, .cameras = 3});
    const auto traj = coverage::simulate(engine, s.site, s.model, s.cameras, {.iterations = 400});
    const auto& cams = traj.back().cameras;
    const auto d = engine.diagram(s.site, s.model, cams);
    for (std::size_t i = 0; i < cams.size(); ++i) {
      if (d.cells[i].empty) continue;
      EXPECT_LT((cams[i].direction - d.cells[i].perspective.normalized()).norm(), 1e-9)
          << "seed " << seed << " camera " << i;
      EXPECT_NEAR(cams[i].half_angle, d.cells[i].centroidal_half_angle, 1e-9)
          << "seed " << seed << " camera " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, LawProperties, test::all_model_cases(), test::model_case_name);

// Fig. 4 (bottom)(b, d): four corner cameras on a uniform density each settle on the region
// around the adjacent corner in circular order: camera i's cell is centred nearest corner i+1.
TEST(Fig4, FourCornerCamerasCoverTheNextCorner) {
  for (const char* name : {"fig4_four_unlimited_uniform.json", "fig4_four_limited_uniform.json"}) {
    auto sc = load(name);
    coverage::Engine engine;
    const auto traj =
        coverage::simulate(engine, sc.site, sc.model, sc.cameras, {.iterations = 100});
    const auto d = engine.diagram(sc.site, sc.model, traj.back().cameras, {.raster = true});
    std::vector<Eigen::Vector2d> centroid(4, Eigen::Vector2d::Zero());
    std::vector<double> weight(4, 0.0);
    for (std::int64_t j = 0; j < sc.site.grid().cell_count(); ++j) {
      const int o = d.raster->owner[static_cast<std::size_t>(j)];
      if (o < 0) continue;
      centroid[static_cast<std::size_t>(o)] += sc.site.grid().centre(j);
      weight[static_cast<std::size_t>(o)] += 1.0;
    }
    for (std::size_t i = 0; i < 4; ++i) {
      centroid[i] /= weight[i];
      std::size_t nearest = 0;
      for (std::size_t c = 1; c < 4; ++c) {
        if ((sc.cameras[c].position - centroid[i]).norm() <
            (sc.cameras[nearest].position - centroid[i]).norm()) {
          nearest = c;
        }
      }
      EXPECT_EQ(nearest, (i + 1) % 4) << name << " camera " << sc.ids[i];
    }
  }
}

// Fig. 4 (top)(c, e): with the density (31) the single camera points at (7, 3).
TEST(Fig4, SingleCameraPointsAtThePeak) {
  for (const char* name : {"fig4_one_unlimited_peak73.json", "fig4_one_limited_peak73.json"}) {
    auto sc = load(name);
    coverage::Engine engine;
    const auto traj = coverage::simulate(engine, sc.site, sc.model, sc.cameras, {.iterations = 60});
    const Eigen::VectorXd v = traj.back().cameras[0].direction;
    const Eigen::VectorXd to_peak = (Eigen::Vector2d(7, 3) - sc.cameras[0].position).normalized();
    // 0.01 degree: the cell is the peak's neighbourhood, symmetric about the axis to the peak up
    // to the radial weighting, which tilts the centroid by far less than a degree.
    EXPECT_LT(std::acos(std::min(1.0, v.dot(to_peak))) * 180 / std::numbers::pi, 0.01) << name;
    // The camera zooms in: a much smaller angle of view than for area coverage.
    EXPECT_LT(traj.back().cameras[0].half_angle, sc.cameras[0].half_angle);
  }
}

}  // namespace
}  // namespace ptzcov
