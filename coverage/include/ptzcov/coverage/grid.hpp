// Grid: an axis-aligned box in R^2 or R^3 cut into equal cells, each represented by its centre.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace ptzcov::coverage {

class Grid {
 public:
  // Throws std::invalid_argument when the box is empty, a size is < 1, or the dimension is not
  // 2 or 3, or the cell count exceeds max_cells.
  Grid(const Eigen::VectorXd& min, const Eigen::VectorXd& max, const Eigen::VectorXi& resolution,
       std::int64_t max_cells = kDefaultMaxCells);

  static constexpr std::int64_t kDefaultMaxCells = 50'000'000;

  int dim() const noexcept { return dim_; }
  const Eigen::VectorXd& min() const noexcept { return min_; }
  const Eigen::VectorXd& max() const noexcept { return max_; }
  const Eigen::VectorXi& resolution() const noexcept { return resolution_; }
  double spacing(int axis) const noexcept { return spacing_[static_cast<std::size_t>(axis)]; }
  double cell_volume() const noexcept { return cell_volume_; }
  std::int64_t cell_count() const noexcept { return cell_count_; }

  // Centre of cell `index` along `axis`: min + (index + 1/2) (max - min) / resolution.
  double centre(int axis, std::int64_t index) const noexcept;
  // Flat index, x fastest: i + nx (j + ny k).
  Eigen::VectorXd centre(std::int64_t flat_index) const;

 private:
  int dim_;
  Eigen::VectorXd min_, max_;
  Eigen::VectorXi resolution_;
  std::array<double, 3> spacing_{};
  double cell_volume_;
  std::int64_t cell_count_;
};

}  // namespace ptzcov::coverage
