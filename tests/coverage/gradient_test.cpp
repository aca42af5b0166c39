// The gradients (14) and (19) against central finite differences of H on a fine grid.
#include <gtest/gtest.h>

#include <cmath>

#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/gradient.hpp"
#include "random_scenarios.hpp"

namespace ptzcov {
namespace {

using coverage::Sensing;

class GradientVsFiniteDifferences : public ::testing::TestWithParam<test::ModelCase> {};

// H on a grid is piecewise smooth: a cell entering a cone enters with q = 0 and an ownership
// change happens where two qualities are equal, so H is continuous and its derivative is the
// cell sums (14)/(19) wherever no cell boundary crossing falls inside the +-h stencil. With
// h = 1e-6 rad such a crossing is rare; the tolerance admits one cell's share of the slope.
TEST_P(GradientVsFiniteDifferences, DirectionAndHalfAngle) {
  const auto [dim, sensing] = GetParam();
  coverage::Engine engine;
  const double h = 1e-6;
  int checked = 0;
  for (std::uint64_t seed = 100; seed < 106; ++seed) {
    const auto s = test::random_scenario(
        seed, {.dim = dim, .sensing = sensing, .resolution = dim == 2 ? 300 : 60, .cameras = 3});
    const auto diagram = engine.diagram(s.site, s.model, s.cameras);
    const auto grads = coverage::gradients(diagram, s.cameras, sensing);
    const auto H_at = [&](std::vector<coverage::Camera> cams) {
      return engine.diagram(s.site, s.model, cams).H;
    };
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01;
    for (std::size_t i = 0; i < s.cameras.size(); ++i) {
      if (diagram.cells[i].empty) continue;
      const auto& cam = s.cameras[i];
      const double tol =
          2e-4 * (grads[i].tangent(cam.direction).norm() + std::abs(grads[i].d_half_angle)) +
          1e-9 * diagram.H;
      // Along a random tangent direction u: d/dt H(normalize(v + t u)) = dH/dv . u.
      Eigen::VectorXd u = Eigen::VectorXd::NullaryExpr(dim, [&] { return n01(rng); });
      u -= u.dot(cam.direction) * cam.direction;
      u.normalize();
      auto plus = s.cameras, minus = s.cameras;
      plus[i].direction = (cam.direction + h * u).normalized();
      minus[i].direction = (cam.direction - h * u).normalized();
      const double fd_v = (H_at(plus) - H_at(minus)) / (2 * h);
      EXPECT_NEAR(fd_v, grads[i].d_direction.dot(u), tol) << "seed " << seed << " camera " << i;
      plus = s.cameras, minus = s.cameras;
      plus[i].half_angle += h;
      minus[i].half_angle -= h;
      const double fd_a = (H_at(plus) - H_at(minus)) / (2 * h);
      EXPECT_NEAR(fd_a, grads[i].d_half_angle, tol) << "seed " << seed << " camera " << i;
      ++checked;
    }
  }
  EXPECT_GE(checked, 12);
}

INSTANTIATE_TEST_SUITE_P(AllModels, GradientVsFiniteDifferences, test::all_model_cases(),
                         test::model_case_name);

TEST(Gradient, VanishesForAnEmptyCell) {
  coverage::CellSummary empty;
  empty.perspective = Eigen::Vector2d(0.99, 0);
  empty.aperture = 0.01;
  coverage::Camera cam;
  cam.position = Eigen::Vector2d(0, 0);
  cam.direction = Eigen::Vector2d(1, 0);
  const auto g = coverage::gradient(empty, cam, Sensing::kLimited);
  EXPECT_EQ(g.d_direction.norm(), 0.0);
  EXPECT_EQ(g.d_half_angle, 0.0);
}

}  // namespace
}  // namespace ptzcov
