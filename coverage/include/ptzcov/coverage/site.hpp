// Site: the discretised environment, a grid with every cell's weight phi(x_j) * cell volume, and
// the obstacles that take cells out of it and block the cameras' sight.
#pragma once

#include <vector>

#include "ptzcov/coverage/density.hpp"
#include "ptzcov/coverage/grid.hpp"
#include "ptzcov/coverage/obstacle.hpp"

namespace ptzcov::coverage {

class Site {
 public:
  // Throws std::invalid_argument when the density or an obstacle does not fit the grid (see
  // validate()), or when the obstacles cover every cell centre.
  Site(Grid grid, Density density, std::vector<Obstacle> obstacles = {});

  const Grid& grid() const noexcept { return grid_; }
  const Density& density() const noexcept { return density_; }
  const std::vector<Obstacle>& obstacles() const noexcept { return obstacles_; }
  // phi(x_j) * cell_volume, flat index x fastest; 0 for a cell whose centre lies in an obstacle.
  const std::vector<double>& weights() const noexcept { return weights_; }
  // Cell centres along each axis, exactly Grid::centre().
  const std::vector<double>& centres(int axis) const noexcept {
    return centres_[static_cast<std::size_t>(axis)];
  }
  // The integral of phi over the box (sum of weights): an upper bound scale for H.
  double total_weight() const noexcept { return total_weight_; }

 private:
  Grid grid_;
  Density density_;
  std::vector<Obstacle> obstacles_;
  std::vector<double> weights_;
  std::vector<double> centres_[3];
  double total_weight_ = 0.0;
};

}  // namespace ptzcov::coverage
