// SightSet: the cell centres one camera position sees past a site's obstacles, as runs per row.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "ptzcov/coverage/site.hpp"

namespace ptzcov::coverage {

// Cameras do not translate, so a camera's set is computed once per position and obstacle list.
// A row is a line of cells along x (row index iy in 2-D, iy + ny iz in 3-D); each row holds its
// visible cells as half-open runs [lo, hi) of x indices, sorted and disjoint. Cells inside a box
// are never visible: the segment's end lies in the box.
class SightSet {
 public:
  SightSet() = default;

  const Eigen::VectorXd& position() const noexcept { return position_; }
  std::int64_t rows() const noexcept { return static_cast<std::int64_t>(row_begin_.size()) - 1; }
  // The row's runs as flat pairs lo0, hi0, lo1, hi1, ...
  std::span<const std::int32_t> row_runs(std::int64_t row) const noexcept {
    const auto r = static_cast<std::size_t>(row);
    return {runs_.data() + row_begin_[r], runs_.data() + row_begin_[r + 1]};
  }
  // Cell `flat_index` (x fastest) is seen from position().
  bool sees(std::int64_t flat_index) const;
  std::int64_t visible_cells() const noexcept { return visible_cells_; }
  std::size_t memory_bytes() const noexcept {
    return runs_.capacity() * sizeof(std::int32_t) + row_begin_.capacity() * sizeof(std::size_t);
  }

 private:
  friend class SightSetBuilder;
  Eigen::VectorXd position_;
  std::int64_t nx_ = 0;
  std::vector<std::size_t> row_begin_;  // rows + 1 offsets into runs_
  std::vector<std::int32_t> runs_;
  std::int64_t visible_cells_ = 0;
};

// The set seen from `position` on `site`, on the calling thread (Engine::sight_sets spreads
// several over its workers). Throws std::invalid_argument when the position has the wrong
// dimension, is not finite or lies inside an obstacle ("position: inside obstacles[k]").
SightSet compute_sight_set(const Site& site, const Eigen::VectorXd& position);

}  // namespace ptzcov::coverage
