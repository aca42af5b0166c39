// Obstacles in the core: line-of-sight sets against the spec's slab test, the kernel against the
// definition, and the laws' theorems over each camera's visible cell, on seeded random sites.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/laws.hpp"
#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/coverage/quality.hpp"
#include "ptzcov/coverage/sight.hpp"
#include "random_scenarios.hpp"

namespace ptzcov {
namespace {

using coverage::Obstacle;
using coverage::Sensing;

test::RandomOptions with_boxes(int dim, Sensing sensing, int resolution, int cameras, int boxes) {
  return {.dim = dim,
          .sensing = sensing,
          .resolution = resolution,
          .cameras = cameras,
          .heterogeneous = true,
          .obstacles = boxes};
}

// Every cell of a random site, from random positions around and inside it (not in a box).
TEST(SightSet, AgreesWithTheSlabTestOnEveryCell) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  for (int dim : {2, 3}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const auto s = test::random_scenario(
          seed * 31 + static_cast<std::uint64_t>(dim),
          with_boxes(dim, Sensing::kUnlimited, dim == 2 ? 70 : 22, 1, 3 + static_cast<int>(seed)));
      const auto& g = s.site.grid();
      for (int trial = 0; trial < 6; ++trial) {
        Eigen::VectorXd p(dim);
        do {
          for (int k = 0; k < dim; ++k) p[k] = g.min()[k] + u(rng) * (g.max()[k] - g.min()[k]);
        } while (!coverage::clear_line_of_sight(s.site.obstacles(), p, p));
        const coverage::SightSet set = coverage::compute_sight_set(s.site, p);
        std::int64_t visible = 0, differing = 0;
        for (std::int64_t j = 0; j < g.cell_count(); ++j) {
          const bool clear = coverage::clear_line_of_sight(s.site.obstacles(), p, g.centre(j));
          visible += clear;
          differing += clear != set.sees(j);
        }
        EXPECT_EQ(differing, 0) << "dim " << dim << " seed " << seed << " trial " << trial;
        EXPECT_EQ(set.visible_cells(), visible);
        EXPECT_LT(visible, g.cell_count());  // the boxes hide something: the test can fail
      }
    }
  }
}

TEST(SightSet, EngineBuildsTheSameSetsOnItsWorkers) {
  const auto s = test::random_scenario(5, with_boxes(3, Sensing::kLimited, 30, 4, 6));
  std::vector<Eigen::VectorXd> positions;
  for (const auto& c : s.cameras) positions.push_back(c.position);
  coverage::Engine engine({.threads = 3});
  const auto sets = engine.sight_sets(s.site, positions);
  ASSERT_EQ(sets.size(), positions.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto one = coverage::compute_sight_set(s.site, positions[i]);
    ASSERT_EQ(sets[i].rows(), one.rows());
    for (std::int64_t r = 0; r < one.rows(); ++r) {
      const auto a = sets[i].row_runs(r), b = one.row_runs(r);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << "row " << r;
    }
  }
}

TEST(SightSet, RefusesAPositionInsideABoxNamingIt) {
  const auto s = test::random_scenario(3, with_boxes(2, Sensing::kUnlimited, 40, 1, 2));
  const Obstacle& box = s.site.obstacles()[1];
  const Eigen::VectorXd inside = 0.5 * (box.min + box.max);
  EXPECT_THROW(
      {
        try {
          coverage::compute_sight_set(s.site, inside);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "position: inside obstacles[1]");
          throw;
        }
      },
      std::invalid_argument);
  coverage::Engine engine;
  auto cams = s.cameras;
  cams[0].position = box.min;  // on its face: the box is closed
  try {
    engine.diagram(s.site, s.model, cams);
    FAIL() << "a camera on a box's face was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cameras[0].position: inside obstacles[1]");
  }
}

TEST(Site, CellsInsideABoxWeighNothingAndABoxCoveringAllIsRefused) {
  coverage::Grid grid(Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 2), Eigen::Vector2i(4, 2));
  coverage::Density density{1.0, {}};
  // Closed box: the cell centred at (1.5, 0.5) lies on its face and leaves the site.
  const coverage::Site site(grid, density, {{Eigen::Vector2d(0, 0), Eigen::Vector2d(1.5, 0.5)}});
  for (std::int64_t j = 0; j < grid.cell_count(); ++j) {
    const Eigen::VectorXd x = grid.centre(j);
    const bool in = x[0] <= 1.5 && x[1] <= 0.5;
    EXPECT_EQ(site.weights()[static_cast<std::size_t>(j)], in ? 0.0 : 1.0) << "cell " << j;
  }
  EXPECT_EQ(site.total_weight(), 6.0);
  EXPECT_THROW(
      coverage::Site(grid, density, {{Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(3.5, 1.5)}}),
      std::invalid_argument);
  EXPECT_THROW(coverage::Site(grid, density, {{Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 2)}}),
               std::invalid_argument);  // min > max
}

class ObstacleProperties : public ::testing::TestWithParam<test::ModelCase> {};

TEST_P(ObstacleProperties, KernelMatchesTheDefinitionCellByCell) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const auto s = test::random_scenario(
        seed * 104729 + static_cast<std::uint64_t>(dim),
        with_boxes(dim, sensing, dim == 2 ? 90 : 28, 2 + static_cast<int>(seed % 4),
                   2 + static_cast<int>(seed % 5)));
    const auto fast = engine.diagram(s.site, s.model, s.cameras, {.raster = true});
    const auto ref = test::brute_force_diagram(s.site, s.model, s.cameras);
    std::size_t mismatches = 0;
    for (std::size_t j = 0; j < ref.raster->owner.size(); ++j) {
      mismatches += fast.raster->owner[j] != ref.raster->owner[j];
    }
    EXPECT_EQ(mismatches, 0u) << "seed " << seed;
    EXPECT_NEAR(fast.H, ref.H, 1e-12 * std::abs(ref.H)) << "seed " << seed;
    for (std::size_t i = 0; i < s.cameras.size(); ++i) {
      EXPECT_EQ(fast.cells[i].cells, ref.cells[i].cells);
      EXPECT_LT((fast.cells[i].perspective - ref.cells[i].perspective).norm(), 1e-11);
      EXPECT_NEAR(fast.cells[i].centroidal_half_angle, ref.cells[i].centroidal_half_angle, 1e-9);
    }
  }
}

// Theorem 4 with obstacles: the line-of-sight set acts as a per-camera density.
TEST_P(ObstacleProperties, DiscreteLawNeverDecreasesHAndNoHiddenCellIsEverOwned) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  for (std::uint64_t seed = 500; seed < 506; ++seed) {
    const auto s = test::random_scenario(seed, with_boxes(dim, sensing, dim == 2 ? 100 : 30, 4, 5));
    const auto traj = coverage::simulate(engine, s.site, s.model, s.cameras, {.iterations = 20});
    std::int64_t checked = 0;
    for (std::size_t k = 0; k < traj.size(); ++k) {
      if (k > 0) {
        EXPECT_GE(traj[k].H, traj[k - 1].H - 1e-12 * std::abs(traj[k - 1].H))
            << "seed " << seed << " iteration " << k;
      }
      if (k % 5 != 0) continue;
      const auto d = engine.diagram(s.site, s.model, traj[k].cameras, {.raster = true});
      const auto& g = s.site.grid();
      for (std::int64_t j = 0; j < g.cell_count(); ++j) {
        const int owner = d.raster->owner[static_cast<std::size_t>(j)];
        if (owner < 0) continue;
        ++checked;
        ASSERT_TRUE(coverage::clear_line_of_sight(
            s.site.obstacles(), traj[k].cameras[static_cast<std::size_t>(owner)].position,
            g.centre(j)))
            << "seed " << seed << " iteration " << k << " cell " << j << " camera " << owner;
      }
    }
    EXPECT_GT(checked, 0);
    EXPECT_GT(traj.back().H, traj.front().H);
  }
}

// Theorems 1 and 2 over the visible cell, at the fixed point the law reaches on a grid.
TEST_P(ObstacleProperties, ConvergedCamerasSatisfyOptimalityOverTheirVisibleCells) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  for (std::uint64_t seed = 600; seed < 603; ++seed) {
    const auto s = test::random_scenario(seed, with_boxes(dim, sensing, dim == 2 ? 100 : 30, 3, 4));
    const auto traj = coverage::simulate(engine, s.site, s.model, s.cameras, {.iterations = 400});
    const auto& cams = traj.back().cameras;
    const auto d = engine.diagram(s.site, s.model, cams);
    const auto ref = test::brute_force_diagram(s.site, s.model, cams);
    for (std::size_t i = 0; i < cams.size(); ++i) {
      if (d.cells[i].empty) continue;
      // Against the definition's cell, so that the residual is over the visible cell itself.
      EXPECT_LT((cams[i].direction - ref.cells[i].perspective.normalized()).norm(), 1e-9)
          << "seed " << seed << " camera " << i;
      EXPECT_NEAR(cams[i].half_angle, ref.cells[i].centroidal_half_angle, 1e-9)
          << "seed " << seed << " camera " << i;
    }
  }
}

// A box that no field of view reaches (behind every camera) changes no owner and no integral.
TEST_P(ObstacleProperties, ABoxOutOfEverySightLineChangesNothing) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(dim);
  const Eigen::VectorXd hi = Eigen::VectorXd::Constant(dim, 10.0);
  const coverage::Grid grid(lo, hi, Eigen::VectorXi::Constant(dim, dim == 2 ? 100 : 30));
  coverage::Density density{0.5, {{Eigen::VectorXd::Constant(dim, 6.0), 2.0, 8.0}}};
  std::vector<coverage::Camera> cams(3);
  for (std::size_t i = 0; i < cams.size(); ++i) {
    cams[i].position = Eigen::VectorXd::Constant(dim, 5.0);
    cams[i].position[0] = 2.0;
    cams[i].position[1] = 2.0 + 3.0 * static_cast<double>(i);
    Eigen::VectorXd v = Eigen::VectorXd::Constant(dim, 0.2 * static_cast<double>(i) - 0.2);
    v[0] = 1.0;
    cams[i].direction = v.normalized();
    cams[i].half_angle = 0.5;  // every cone opens to +x within 60 degrees of it
  }
  // Behind every camera (x < 2 - margin) in a slab the forward cones never enter.
  Eigen::VectorXd bmin = Eigen::VectorXd::Constant(dim, 3.0),
                  bmax = Eigen::VectorXd::Constant(dim, 7.0);
  bmin[0] = 0.3;
  bmax[0] = 1.2;
  const coverage::Site open(grid, density);
  const coverage::Site boxed(grid, density, {{bmin, bmax}});
  const auto a = engine.diagram(open, {sensing, 0.01}, cams, {.raster = true});
  const auto b = engine.diagram(boxed, {sensing, 0.01}, cams, {.raster = true});
  EXPECT_EQ(a.raster->owner, b.raster->owner);
  EXPECT_NEAR(a.H, b.H, 1e-12 * a.H);
  for (std::size_t i = 0; i < cams.size(); ++i) {
    EXPECT_EQ(a.cells[i].cells, b.cells[i].cells);
    EXPECT_LT((a.cells[i].perspective - b.cells[i].perspective).norm(), 1e-12);
  }
  // The same box in front of the cameras does change the diagram: the comparison can fail.
  bmin[0] = 4.0;
  bmax[0] = 5.0;
  const coverage::Site blocking(grid, density, {{bmin, bmax}});
  EXPECT_LT(engine.diagram(blocking, {sensing, 0.01}, cams).H, a.H * (1.0 - 1e-3));
}

INSTANTIATE_TEST_SUITE_P(AllModels, ObstacleProperties, test::all_model_cases(),
                         test::model_case_name);

// The engine keys its sets on the position: a camera that moves gets a new one.
TEST(SightCache, AMovedCameraSeesFromItsNewPosition) {
  auto s = test::random_scenario(77, with_boxes(2, Sensing::kUnlimited, 80, 3, 5));
  coverage::Engine engine;
  engine.diagram(s.site, s.model, s.cameras);
  for (int move = 0; move < 3; ++move) {
    s.cameras[0].position[1] =
        s.site.grid().min()[1] +
        (0.2 + 0.3 * move) * (s.site.grid().max()[1] - s.site.grid().min()[1]);
    const auto fast = engine.diagram(s.site, s.model, s.cameras, {.raster = true});
    const auto ref = test::brute_force_diagram(s.site, s.model, s.cameras);
    EXPECT_EQ(fast.raster->owner, ref.raster->owner) << "move " << move;
    EXPECT_NEAR(fast.H, ref.H, 1e-12 * ref.H);
  }
}

}  // namespace
}  // namespace ptzcov
