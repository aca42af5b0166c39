// Builds a SightSet row chunk by row chunk, so that the engine can spread the rows over threads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "ptzcov/coverage/sight.hpp"

namespace ptzcov::coverage {

class SightSetBuilder {
 public:
  // Throws std::invalid_argument as compute_sight_set does.
  SightSetBuilder(const Site& site, const Eigen::VectorXd& position);

  struct RowChunk {
    std::vector<std::int32_t> runs;
    std::vector<std::size_t> counts;  // run entries (two per run) of each row
  };
  std::int64_t rows() const;
  // `hidden` is per-thread scratch of at least nx bytes (grown here).
  void build_rows(std::int64_t row_begin, std::int64_t row_end, RowChunk& out,
                  std::vector<std::uint8_t>& hidden) const;
  // The chunks in row order.
  SightSet assemble(std::span<const RowChunk> chunks) const;

 private:
  const Site& site_;
  Eigen::VectorXd position_;
};

}  // namespace ptzcov::coverage
