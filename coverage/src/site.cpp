#include "ptzcov/coverage/site.hpp"

#include <stdexcept>
#include <utility>

namespace ptzcov::coverage {

Site::Site(Grid grid, Density density) : grid_(std::move(grid)), density_(std::move(density)) {
  validate(density_, grid_.dim());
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
  for (std::size_t k = 0; k < nz; ++k) {
    if (dim == 3) x[2] = centres_[2][k];
    for (std::size_t j = 0; j < ny; ++j) {
      x[1] = centres_[1][j];
      for (std::size_t i = 0; i < nx; ++i, ++index) {
        x[0] = centres_[0][i];
        weights_[index] = density_(x) * grid_.cell_volume();
        total_weight_ += weights_[index];
      }
    }
  }
}

}  // namespace ptzcov::coverage
