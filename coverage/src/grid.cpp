#include "ptzcov/coverage/grid.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ptzcov::coverage {

Grid::Grid(const Eigen::VectorXd& min, const Eigen::VectorXd& max,
           const Eigen::VectorXi& resolution, std::int64_t max_cells)
    : dim_(static_cast<int>(min.size())), min_(min), max_(max), resolution_(resolution) {
  if (dim_ != 2 && dim_ != 3) {
    throw std::invalid_argument("min: dimension must be 2 or 3, got " + std::to_string(dim_));
  }
  if (max.size() != min.size()) throw std::invalid_argument("max: dimension differs from min");
  if (resolution.size() != min.size()) {
    throw std::invalid_argument("resolution: dimension differs from min");
  }
  cell_count_ = 1;
  cell_volume_ = 1.0;
  for (int d = 0; d < dim_; ++d) {
    const std::string axis = "[" + std::to_string(d) + "]";
    if (!std::isfinite(min[d]) || !std::isfinite(max[d])) {
      throw std::invalid_argument("min" + axis + ": bounds must be finite");
    }
    if (!(max[d] > min[d])) throw std::invalid_argument("max" + axis + ": must exceed min" + axis);
    if (resolution[d] < 1) throw std::invalid_argument("resolution" + axis + ": must be >= 1");
    cell_count_ *= resolution[d];
    if (cell_count_ > max_cells) {
      throw std::invalid_argument("resolution: grid has more than " + std::to_string(max_cells) +
                                  " cells (the cell budget)");
    }
    spacing_[static_cast<std::size_t>(d)] = (max[d] - min[d]) / resolution[d];
    cell_volume_ *= spacing_[static_cast<std::size_t>(d)];
  }
}

double Grid::centre(int axis, std::int64_t index) const noexcept {
  // Written exactly as the spec's formula so that two implementations agree to the last bit.
  return min_[axis] + (static_cast<double>(index) + 0.5) * (max_[axis] - min_[axis]) /
                          static_cast<double>(resolution_[axis]);
}

Eigen::VectorXd Grid::centre(std::int64_t flat_index) const {
  Eigen::VectorXd x(dim_);
  for (int d = 0; d < dim_; ++d) {
    x[d] = centre(d, flat_index % resolution_[d]);
    flat_index /= resolution_[d];
  }
  return x;
}

}  // namespace ptzcov::coverage
