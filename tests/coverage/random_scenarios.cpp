#include "random_scenarios.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "ptzcov/coverage/centroid.hpp"
#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/coverage/quality.hpp"

namespace ptzcov::test {

using coverage::Camera;
using coverage::Sensing;

RandomScenario random_scenario(std::uint64_t seed, const RandomOptions& o) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int d = o.dim;
  Eigen::VectorXd lo = Eigen::VectorXd::Zero(d);
  Eigen::VectorXd hi(d);
  for (int k = 0; k < d; ++k) hi[k] = 6.0 + 6.0 * u01(rng);
  coverage::Grid grid(lo, hi, Eigen::VectorXi::Constant(d, o.resolution));
  coverage::Density density;
  density.base = 0.2 + u01(rng);
  const int n_gauss = 1 + static_cast<int>(u01(rng) * 3.0);
  for (int g = 0; g < n_gauss; ++g) {
    coverage::Gaussian gs;
    gs.mean =
        lo + (hi - lo).cwiseProduct(Eigen::VectorXd::NullaryExpr(d, [&] { return u01(rng); }));
    gs.sigma = 0.5 + 2.0 * u01(rng);
    gs.weight = 10.0 * u01(rng);
    density.gaussians.push_back(gs);
  }
  std::vector<coverage::Obstacle> boxes;
  for (int b = 0; b < o.obstacles; ++b) {
    coverage::Obstacle box{Eigen::VectorXd(d), Eigen::VectorXd(d)};
    for (int k = 0; k < d; ++k) {
      const double extent = hi[k] - lo[k];
      double a = lo[k] + extent * (0.15 + 0.6 * u01(rng));
      double size = extent * (0.02 + 0.2 * u01(rng));
      if (k == b % d && b % 3 == 1) size = 0.0;  // a wall of no thickness
      if (b % 3 == 2) {                          // snap the lower face onto a row of cell centres
        const double dx = extent / o.resolution;
        a = grid.centre(k, static_cast<std::int64_t>((a - lo[k]) / dx));
      }
      box.min[k] = a;
      box.max[k] = std::min(a + size, lo[k] + 0.85 * extent);
    }
    boxes.push_back(box);
  }
  RandomScenario s{coverage::Site(grid, density, boxes), {o.sensing, 0.01}, {}};
  for (int i = 0; i < o.cameras; ++i) {
    Camera c;
    // On a random face, looking at a random interior point.
    c.position =
        lo + (hi - lo).cwiseProduct(Eigen::VectorXd::NullaryExpr(d, [&] { return u01(rng); }));
    const int axis = static_cast<int>(u01(rng) * d) % d;
    c.position[axis] = u01(rng) < 0.5 ? lo[axis] : hi[axis];
    const Eigen::VectorXd target = lo + (hi - lo).cwiseProduct(Eigen::VectorXd::NullaryExpr(
                                            d, [&] { return 0.2 + 0.6 * u01(rng); }));
    c.direction = (target - c.position).normalized();
    c.half_angle = (8.0 + 37.0 * u01(rng)) * std::numbers::pi / 180.0;
    if (o.heterogeneous) {
      c.params.R = 3.0 + 5.0 * u01(rng);
      c.params.kappa = 1.0 + 4.0 * u01(rng);
      c.params.sigma = 1.0 + 2.0 * u01(rng);
      c.params.lambda = static_cast<double>(1 + static_cast<int>(u01(rng) * 3.0));
    }
    s.cameras.push_back(c);
  }
  return s;
}

coverage::Diagram brute_force_diagram(const coverage::Site& site, const coverage::Model& model,
                                      const std::vector<Camera>& cameras) {
  const auto& grid = site.grid();
  const int d = grid.dim();
  const std::size_t m = cameras.size();
  std::vector<double> mass(m, 0.0), aperture(m, 0.0), coverage_sum(m, 0.0);
  std::vector<Eigen::VectorXd> vec(m, Eigen::VectorXd::Zero(d));
  std::vector<std::int64_t> count(m, 0);
  coverage::Diagram out;
  out.raster =
      coverage::Raster{std::vector<std::int32_t>(static_cast<std::size_t>(grid.cell_count()), -1),
                       std::vector<double>(static_cast<std::size_t>(grid.cell_count()), 0.0)};
  for (std::int64_t j = 0; j < grid.cell_count(); ++j) {
    const Eigen::VectorXd x = grid.centre(j);
    int best = -1;
    double best_q = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < m; ++i) {
      if (!coverage::sees(cameras[i], model.sensing, x)) continue;
      if (!coverage::clear_line_of_sight(site.obstacles(), cameras[i].position, x)) continue;
      const double q = coverage::quality(cameras[i], model.sensing, x);
      if (q > best_q) best_q = q, best = static_cast<int>(i);
    }
    if (best < 0) continue;
    const Camera& c = cameras[static_cast<std::size_t>(best)];
    const auto b = static_cast<std::size_t>(best);
    const double w = site.density()(x) * grid.cell_volume();
    const Eigen::VectorXd diff = x - c.position;
    const double r = diff.norm();
    const Eigen::VectorXd u = diff / r;
    const double s = u.dot(c.direction);
    if (model.sensing == Sensing::kUnlimited) {
      const double g =
          std::exp(-(r - c.params.R) * (r - c.params.R) / (2 * c.params.sigma * c.params.sigma));
      mass[b] += w * g;
      vec[b] += w * g * u;
    } else {
      const double rho = std::pow(r / c.params.R, c.params.lambda);
      const double a = c.params.lambda * r / ((c.params.lambda + 1) * c.params.R);
      mass[b] += w * rho;
      vec[b] += w * (std::cos(c.half_angle) - a) * rho * u;
      aperture[b] += w * (1 - s) * (1 - a) * rho;
    }
    coverage_sum[b] += w * best_q;
    ++count[b];
    out.raster->owner[static_cast<std::size_t>(j)] = best;
    out.raster->quality[static_cast<std::size_t>(j)] = best_q;
  }
  for (std::size_t i = 0; i < m; ++i) {
    coverage::CellSummary cell;
    cell.mass = mass[i];
    cell.cells = count[i];
    cell.coverage = coverage_sum[i];
    cell.empty = !(mass[i] > 0);
    if (cell.empty) {
      cell.perspective = (1 - model.epsilon) * cameras[i].direction;
      cell.aperture = model.epsilon;
    } else {
      cell.perspective = vec[i] / mass[i];
      cell.aperture = model.sensing == Sensing::kUnlimited
                          ? 1 - cell.perspective.dot(cameras[i].direction)
                          : aperture[i] / mass[i];
    }
    cell.centroidal_half_angle =
        model.sensing == Sensing::kUnlimited
            ? coverage::centroidal_half_angle_unlimited(cell.aperture, cameras[i].params.kappa)
            : coverage::centroidal_half_angle_limited(cell.aperture);
    out.H += coverage_sum[i];
    out.cells.push_back(cell);
  }
  return out;
}

}  // namespace ptzcov::test
