#include "ptzcov/coverage/site.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace ptzcov::coverage {

Site::Site(Grid grid, Density density, std::vector<Obstacle> obstacles)
    : grid_(std::move(grid)), density_(std::move(density)), obstacles_(std::move(obstacles)) {
  validate(density_, grid_.dim());
  validate(obstacles_, grid_.dim());
  const int dim = grid_.dim();
  for (int d = 0; d < dim; ++d) {
    auto& c = centres_[d];
    c.resize(static_cast<std::size_t>(grid_.resolution()[d]));
    for (std::size_t j = 0; j < c.size(); ++j) c[j] = grid_.centre(d, static_cast<std::int64_t>(j));
  }
  weights_.resize(static_cast<std::size_t>(grid_.cell_count()));
  Eigen::VectorXd x(dim);
  const std::size_t nx = centres_[0].size();
  const std::size_t ny = centres_[1].size();
  const std::size_t nz = dim == 3 ? centres_[2].size() : 1;
  std::size_t index = 0;
  std::int64_t free_cells = 0;
  const auto inside = [&](const Eigen::VectorXd& at) {
    return std::any_of(obstacles_.begin(), obstacles_.end(),
                       [&](const Obstacle& b) { return contains(b, at); });
  };
  for (std::size_t k = 0; k < nz; ++k) {
    if (dim == 3) x[2] = centres_[2][k];
    for (std::size_t j = 0; j < ny; ++j) {
      x[1] = centres_[1][j];
      for (std::size_t i = 0; i < nx; ++i, ++index) {
        x[0] = centres_[0][i];
        if (!obstacles_.empty() && inside(x)) {
          weights_[index] = 0.0;
          continue;
        }
        ++free_cells;
        weights_[index] = density_(x) * grid_.cell_volume();
        total_weight_ += weights_[index];
      }
    }
  }
  if (free_cells == 0) {
    throw std::invalid_argument("obstacles: cover every cell centre of the environment");
  }
}

}  // namespace ptzcov::coverage
