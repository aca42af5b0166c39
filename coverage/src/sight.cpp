#include "ptzcov/coverage/sight.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sight_builder.hpp"
#include "slab.hpp"

namespace ptzcov::coverage {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The x-index range of a row's cells that the box may hide from p, given T, the slab span left
// by the row's fixed coordinates: a superset (padded by a cell) of the exact set, which the
// per-cell slab test then decides. For t in T the hidden x satisfy t (x - p) in [a, b], and the
// union over t of [a / t, b / t] is an interval bounded at T's ends.
std::pair<std::int64_t, std::int64_t> hidden_candidates(const detail::SlabSpan& T, double a,
                                                        double b, double px, double x_min,
                                                        double dx, std::int64_t nx) {
  if (!(T.hi > 0.0)) return {0, 0};  // only p itself, which is outside every box
  const double lo = a < 0.0 ? (T.lo > 0.0 ? a / T.lo : -kInf) : a / T.hi;
  const double hi = b > 0.0 ? (T.lo > 0.0 ? b / T.lo : kInf) : b / T.hi;
  const auto to_index = [&](double e) { return (px + e - x_min) / dx - 0.5; };
  const double n = static_cast<double>(nx);
  const double jlo = std::isfinite(lo) ? std::floor(to_index(lo)) - 1.0 : 0.0;
  const double jhi = std::isfinite(hi) ? std::ceil(to_index(hi)) + 2.0 : n;
  return {static_cast<std::int64_t>(std::clamp(jlo, 0.0, n)),
          static_cast<std::int64_t>(std::clamp(jhi, 0.0, n))};
}

void check_position(const Site& site, const Eigen::VectorXd& position) {
  const int dim = site.grid().dim();
  if (position.size() != dim) {
    throw std::invalid_argument("position: expected " + std::to_string(dim) + " numbers");
  }
  if (!position.allFinite()) throw std::invalid_argument("position: not finite");
  const auto& boxes = site.obstacles();
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    if (contains(boxes[k], position)) {
      throw std::invalid_argument("position: inside obstacles[" + std::to_string(k) + "]");
    }
  }
}

}  // namespace

bool SightSet::sees(std::int64_t flat_index) const {
  const std::int64_t row = flat_index / nx_;
  const auto x = static_cast<std::int32_t>(flat_index % nx_);
  const auto runs = row_runs(row);
  for (std::size_t k = 0; k + 1 < runs.size(); k += 2) {
    if (x < runs[k]) return false;
    if (x < runs[k + 1]) return true;
  }
  return false;
}

SightSetBuilder::SightSetBuilder(const Site& site, const Eigen::VectorXd& position)
    : site_(site), position_(position) {
  check_position(site, position);
}

void SightSetBuilder::build_rows(std::int64_t row_begin, std::int64_t row_end, RowChunk& out,
                                 std::vector<std::uint8_t>& hidden) const {
  const Grid& grid = site_.grid();
  const int dim = grid.dim();
  const auto& xs = site_.centres(0);
  const auto& ys = site_.centres(1);
  const std::int64_t nx = static_cast<std::int64_t>(xs.size());
  const std::int64_t ny = static_cast<std::int64_t>(ys.size());
  const double x_min = grid.min()[0];
  const double dx = grid.spacing(0);
  const double px = position_[0];
  const auto& boxes = site_.obstacles();
  if (hidden.size() < static_cast<std::size_t>(nx)) hidden.resize(static_cast<std::size_t>(nx));
  out.runs.clear();
  out.counts.assign(static_cast<std::size_t>(row_end - row_begin), 0);
  for (std::int64_t row = row_begin; row < row_end; ++row) {
    const double y = ys[static_cast<std::size_t>(row % ny)];
    const double z = dim == 3 ? site_.centres(2)[static_cast<std::size_t>(row / ny)] : 0.0;
    std::int64_t touched_lo = nx, touched_hi = 0;
    for (const Obstacle& box : boxes) {
      detail::SlabSpan T;
      T.clip(box.min[1], box.max[1], position_[1], y);
      if (dim == 3) T.clip(box.min[2], box.max[2], position_[2], z);
      if (T.empty()) continue;
      const auto [a, b] = hidden_candidates(T, box.min[0] - px, box.max[0] - px, px, x_min, dx, nx);
      if (a >= b) continue;
      if (touched_lo >= touched_hi) {
        std::fill(hidden.begin() + a, hidden.begin() + b, std::uint8_t{0});
        touched_lo = a;
        touched_hi = b;
      } else {
        // Widen the cleared span to cover [a, b) before marking it.
        if (a < touched_lo) std::fill(hidden.begin() + a, hidden.begin() + touched_lo, 0);
        if (b > touched_hi) std::fill(hidden.begin() + touched_hi, hidden.begin() + b, 0);
        touched_lo = std::min(touched_lo, a);
        touched_hi = std::max(touched_hi, b);
      }
      for (std::int64_t j = a; j < b; ++j) {
        detail::SlabSpan t = T;
        t.clip(box.min[0], box.max[0], px, xs[static_cast<std::size_t>(j)]);
        hidden[static_cast<std::size_t>(j)] |= static_cast<std::uint8_t>(!t.empty());
      }
    }
    const std::size_t before = out.runs.size();
    if (touched_lo >= touched_hi) {
      out.runs.push_back(0);
      out.runs.push_back(static_cast<std::int32_t>(nx));
    } else {
      // Runs of visible cells: [0, touched_lo), the clear stretches inside, [touched_hi, nx).
      std::int64_t start = 0;
      bool open = touched_lo > 0;
      for (std::int64_t j = touched_lo; j < touched_hi; ++j) {
        const bool visible = hidden[static_cast<std::size_t>(j)] == 0;
        if (visible && !open) {
          start = j;
          open = true;
        } else if (!visible && open) {
          out.runs.push_back(static_cast<std::int32_t>(start));
          out.runs.push_back(static_cast<std::int32_t>(j));
          open = false;
        }
      }
      if (touched_hi < nx && !open) {
        start = touched_hi;
        open = true;
      }
      if (open) {
        out.runs.push_back(static_cast<std::int32_t>(start));
        out.runs.push_back(static_cast<std::int32_t>(nx));
      }
    }
    out.counts[static_cast<std::size_t>(row - row_begin)] = out.runs.size() - before;
  }
}

SightSet SightSetBuilder::assemble(std::span<const RowChunk> chunks) const {
  SightSet set;
  set.position_ = position_;
  set.nx_ = site_.grid().resolution()[0];
  std::size_t total = 0, rows = 0;
  for (const RowChunk& c : chunks) {
    total += c.runs.size();
    rows += c.counts.size();
  }
  set.runs_.reserve(total);
  set.row_begin_.reserve(rows + 1);
  set.row_begin_.push_back(0);
  for (const RowChunk& c : chunks) {
    set.runs_.insert(set.runs_.end(), c.runs.begin(), c.runs.end());
    for (std::size_t n : c.counts) set.row_begin_.push_back(set.row_begin_.back() + n);
  }
  for (std::size_t k = 0; k + 1 < set.runs_.size(); k += 2) {
    set.visible_cells_ += set.runs_[k + 1] - set.runs_[k];
  }
  return set;
}

std::int64_t SightSetBuilder::rows() const {
  const auto& res = site_.grid().resolution();
  return site_.grid().dim() == 2 ? res[1] : std::int64_t{res[1]} * res[2];
}

SightSet compute_sight_set(const Site& site, const Eigen::VectorXd& position) {
  const SightSetBuilder builder(site, position);
  std::vector<SightSetBuilder::RowChunk> chunk(1);
  std::vector<std::uint8_t> hidden;
  builder.build_rows(0, builder.rows(), chunk[0], hidden);
  return builder.assemble(chunk);
}

}  // namespace ptzcov::coverage
