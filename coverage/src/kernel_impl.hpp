// The diagram kernel for one dimension: visits each row's candidate cells per camera, keeps the
// best camera per cell and adds the owner's terms of (9), (13) and (18) to its sums.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fast_exp.hpp"
#include "kernel.hpp"
#include "simd.hpp"

namespace ptzcov::coverage::detail {

// rho = (r / R)^lambda into `out`; small integer exponents (the common case) stay vectorisable.
[[gnu::always_inline]] inline void resolution_power(const KernelCamera& k, const double* r,
                                                    double* out, std::int64_t a, std::int64_t b) {
  if (k.lambda_half) {
    // x^(n + 1/2) as sqrt(x) times x^n; each case a loop of its own, so each vectorises.
    switch (k.lambda_int) {
      case 0:
        for (std::int64_t j = a; j < b; ++j) out[j] = std::sqrt(r[j] * k.inv_R);
        return;
      case 1:
        for (std::int64_t j = a; j < b; ++j) {
          const double x = r[j] * k.inv_R;
          out[j] = x * std::sqrt(x);
        }
        return;
      case 2:
        for (std::int64_t j = a; j < b; ++j) {
          const double x = r[j] * k.inv_R;
          out[j] = x * x * std::sqrt(x);
        }
        return;
      case 3:
        for (std::int64_t j = a; j < b; ++j) {
          const double x = r[j] * k.inv_R;
          out[j] = x * x * x * std::sqrt(x);
        }
        return;
      default:
        for (std::int64_t j = a; j < b; ++j) {
          const double x = r[j] * k.inv_R;
          const double x2 = x * x;
          out[j] = x2 * x2 * std::sqrt(x);
        }
        return;
    }
  }
  switch (k.lambda_int) {
    case 0:
      for (std::int64_t j = a; j < b; ++j) out[j] = 1.0;
      return;
    case 1:
      for (std::int64_t j = a; j < b; ++j) out[j] = r[j] * k.inv_R;
      return;
    case 2:
      for (std::int64_t j = a; j < b; ++j) {
        const double x = r[j] * k.inv_R;
        out[j] = x * x;
      }
      return;
    case 3:
      for (std::int64_t j = a; j < b; ++j) {
        const double x = r[j] * k.inv_R;
        out[j] = x * x * x;
      }
      return;
    case 4:
      for (std::int64_t j = a; j < b; ++j) {
        const double x = r[j] * k.inv_R;
        const double x2 = x * x;
        out[j] = x2 * x2;
      }
      return;
    default:
      for (std::int64_t j = a; j < b; ++j) out[j] = std::pow(r[j] * k.inv_R, k.lambda);
  }
}

// Dimension and sensing model are template parameters so that the inner loops carry no
// branches and vectorise.
// Keeps, per cell of [a, b), the camera with the largest q among those that see it. Strictly
// greater: ties go to the camera listed first. Visibility enters as selects, not branches.
template <Sensing kSensing>
[[gnu::always_inline]] inline void blend_best(const KernelCamera& k, const double* r,
                                              const double* s, const double* f, const double* inv,
                                              std::int64_t cam, std::int64_t a, std::int64_t b,
                                              double* best_q, double* best_r, double* best_s,
                                              double* best_f, double* best_inv,
                                              std::int64_t* owner) {
  constexpr bool limited = kSensing == Sensing::kLimited;
  constexpr double kNotSeen = -std::numeric_limits<double>::infinity();
  std::int64_t j = a;
  const vdouble c = broadcast(k.c), scale = broadcast(k.scale), a_coef = broadcast(k.a_coef);
  const vdouble rmax = broadcast(k.rmax), not_seen = broadcast(kNotSeen);
  const vint64 index = broadcast(cam);
  for (; j + kLanes <= b; j += kLanes) {
    const vdouble sj = load(s + j), rj = load(r + j), fj = load(f + j);
    vdouble q = limited ? scale * (sj - c) * (c - a_coef * rj) * fj : scale * (sj - c) * fj;
    q = sj >= c ? q : not_seen;
    if constexpr (limited) q = rj <= rmax ? q : not_seen;
    const vdouble old = load(best_q + j);
    const vint64 take = q > old;
    store(best_q + j, take ? q : old);
    if constexpr (limited) {  // only (18) needs r and s once the owner is known
      store(best_r + j, take ? rj : load(best_r + j));
      store(best_s + j, take ? sj : load(best_s + j));
    }
    store(best_f + j, take ? fj : load(best_f + j));
    store(best_inv + j, take ? load(inv + j) : load(best_inv + j));
    store(owner + j, take ? index : load(owner + j));
  }
  for (; j < b; ++j) {  // the same operations, one lane
    double q = limited ? k.scale * (s[j] - k.c) * (k.c - k.a_coef * r[j]) * f[j]
                       : k.scale * (s[j] - k.c) * f[j];
    q = s[j] >= k.c ? q : kNotSeen;
    if constexpr (limited) q = r[j] <= k.rmax ? q : kNotSeen;
    if (q > best_q[j]) {
      best_q[j] = q;
      if constexpr (limited) best_r[j] = r[j], best_s[j] = s[j];
      best_f[j] = f[j];
      best_inv[j] = inv[j];
      owner[j] = cam;
    }
  }
}

// Adds one run [a, b) of a row's cells, all owned by camera `cam`, to the camera's lane-wise
// partial sums of the row: mass, the perspective vector, the limited model's aperture integral,
// its share of H and the cell count. Vectors are aligned on the camera's candidate range.lo and
// each is summed once (lanes.next), in increasing order, and the vectors skipped between runs
// own no lane: the partial sums are those of one pass over the whole range, bit for bit, at the
// cost of the cells owned instead of every camera's whole range.
template <int D, Sensing kSensing>
[[gnu::always_inline]] inline void accumulate_run(const KernelCamera& k, std::int64_t cam,
                                                  IndexRange range, std::int64_t a, std::int64_t b,
                                                  double y, double z, const double* xs,
                                                  const double* w, const RowScratch& scratch,
                                                  LaneSums& lanes) {
  constexpr bool limited = kSensing == Sensing::kLimited;
  const double* best_q = scratch.best_q.data();
  const double* best_r = scratch.best_r.data();
  const double* best_s = scratch.best_s.data();
  const double* best_f = scratch.best_f.data();
  const double* best_inv = scratch.best_inv.data();
  const std::int64_t* owner = scratch.owner.data();
  const vdouble zero{}, one = broadcast(1.0), px = broadcast(k.p[0]), c = broadcast(k.c);
  const vdouble a_coef = broadcast(k.a_coef);
  const vdouble dy = broadcast(y - k.p[1]), dz = broadcast(D == 3 ? z - k.p[2] : 0.0);
  const vint64 index = broadcast(cam);
  vdouble mass = load(lanes.mass), v0 = load(lanes.v0), v1 = load(lanes.v1), v2 = load(lanes.v2);
  vdouble aperture = load(lanes.aperture), coverage = load(lanes.coverage);
  vint64 cells = load(lanes.cells);
  const std::int64_t vector_end = range.lo + (range.hi - range.lo) / kLanes * kLanes;
  std::int64_t j = std::max(lanes.next, range.lo + (a - range.lo) / kLanes * kLanes);
  for (; j < vector_end && j < b; j += kLanes) {
    const vint64 own = load(owner + j) == index;
    // Lanes this camera does not own may hold any finite or infinite leftovers: every term is
    // selected, never multiplied by a zero mask.
    const vdouble r = limited ? load(best_r + j) : zero;
    // 1 / r as the camera's pass computed it: the same bits as dividing here, without the cost.
    const vdouble inv = load(best_inv + j);
    const vdouble wf = own ? load(w + j) * load(best_f + j) : zero;
    const vdouble along = limited ? (c - a_coef * r) * wf : wf;
    mass += wf;
    v0 += own ? (load(xs + j) - px) * inv * along : zero;
    v1 += own ? dy * inv * along : zero;
    if constexpr (D == 3) v2 += own ? dz * inv * along : zero;
    if constexpr (limited)
      aperture += own ? (one - load(best_s + j)) * (one - a_coef * r) * wf : zero;
    coverage += own ? load(w + j) * load(best_q + j) : zero;
    cells -= own;  // a true lane is -1
  }
  lanes.next = std::max(lanes.next, j);
  store(lanes.mass, mass), store(lanes.v0, v0), store(lanes.v1, v1), store(lanes.v2, v2);
  store(lanes.aperture, aperture), store(lanes.coverage, coverage), store(lanes.cells, cells);
  for (j = std::max(vector_end, a); j < b; ++j) {  // the same terms, one lane
    const double r = limited ? best_r[j] : 0.0, inv = best_inv[j];
    const double wf = w[j] * best_f[j];
    const double along = limited ? (k.c - k.a_coef * r) * wf : wf;
    lanes.t_mass += wf;
    lanes.t_v0 += (xs[j] - k.p[0]) * inv * along;
    lanes.t_v1 += (y - k.p[1]) * inv * along;
    if constexpr (D == 3) lanes.t_v2 += (z - k.p[2]) * inv * along;
    if constexpr (limited) lanes.t_ap += (1.0 - best_s[j]) * (1.0 - k.a_coef * r) * wf;
    lanes.t_cov += w[j] * best_q[j];
    ++lanes.t_cells;
  }
}

// The row's partial sums of one camera into its cell sums, lanes after the one-lane tail.
template <int D, Sensing kSensing>
[[gnu::always_inline]] inline void add_row_sums(const LaneSums& lanes, CellSums& sum) {
  const auto reduce = [](const double* v, double tail) {
    double total = tail;
    for (int lane = 0; lane < kLanes; ++lane) total += v[lane];
    return total;
  };
  sum.mass += reduce(lanes.mass, lanes.t_mass);
  sum.vec[0] += reduce(lanes.v0, lanes.t_v0);
  sum.vec[1] += reduce(lanes.v1, lanes.t_v1);
  if constexpr (D == 3) sum.vec[2] += reduce(lanes.v2, lanes.t_v2);
  if constexpr (kSensing == Sensing::kLimited) sum.aperture += reduce(lanes.aperture, lanes.t_ap);
  sum.coverage += reduce(lanes.coverage, lanes.t_cov);
  std::int64_t cells = lanes.t_cells;
  for (int lane = 0; lane < kLanes; ++lane) cells += lanes.cells[lane];
  sum.cells += cells;
}

// Camera `cam`'s terms on cells [a, b) of a row (whose squared distance from the camera off the
// x axis is rho2, and whose v . d off the x axis is byz), blended into the row's best where the
// camera has a clear line of sight: in `runs` (the row's sight runs), or everywhere when empty.
template <Sensing kSensing>
[[gnu::always_inline]] inline void visit_cells(const KernelCamera& k, std::int64_t cam,
                                               const double* __restrict xs, double rho2, double byz,
                                               std::int64_t a, std::int64_t b,
                                               std::span<const std::int32_t> runs,
                                               RowScratch& scratch) {
  constexpr bool limited = kSensing == Sensing::kLimited;
  // Distinct buffers: without the promise the vectoriser needs more run-time overlap checks
  // than it allows and leaves the loop (and its exp) scalar, at twice the cost.
  double* __restrict rp = scratch.r.data();
  double* __restrict sp = scratch.s.data();
  double* __restrict fp = scratch.f.data();
  double* __restrict ip = scratch.inv.data();
  for (std::int64_t j = a; j < b; ++j) {
    const double d0 = xs[j] - k.p[0];
    const double rr = std::sqrt(d0 * d0 + rho2);
    // u := 0 at the camera (footnote 2); the guard keeps the division free of traps.
    const double inv = rr > 0.0 ? 1.0 / (rr > 0.0 ? rr : 1.0) : 0.0;
    rp[j] = rr;
    ip[j] = inv;
    sp[j] = (d0 * k.v[0] + byz) * inv;
    if constexpr (!limited) {  // in the same pass: r is still in a register
      const double t = rr - k.R;
      fp[j] = exp_nonpositive(-(t * t) * k.inv_two_sigma2);
    }
  }
  if constexpr (limited) resolution_power(k, rp, fp, a, b);
  if (runs.empty()) {
    blend_best<kSensing>(k, rp, sp, fp, ip, cam, a, b, scratch.best_q.data(), scratch.best_r.data(),
                         scratch.best_s.data(), scratch.best_f.data(), scratch.best_inv.data(),
                         scratch.owner.data());
    return;
  }
  // Past obstacles only the cells in sight compete; the others keep whatever camera saw them
  // before, or nobody. The terms above ran over the whole range, as vectors without run tails:
  // they cost no more than on an open site.
  for (std::size_t u = 0; u + 1 < runs.size(); u += 2) {
    const std::int64_t va = std::max<std::int64_t>(a, runs[u]);
    const std::int64_t vb = std::min<std::int64_t>(b, runs[u + 1]);
    if (va >= vb) continue;
    blend_best<kSensing>(k, rp, sp, fp, ip, cam, va, vb, scratch.best_q.data(),
                         scratch.best_r.data(), scratch.best_s.data(), scratch.best_f.data(),
                         scratch.best_inv.data(), scratch.owner.data());
  }
}

// The smallest range holding every cell of `range` that a row's sight runs keep.
inline IndexRange clip_to_sight(IndexRange range, std::span<const std::int32_t> runs) {
  std::int64_t lo = range.hi, hi = range.lo;
  for (std::size_t u = 0; u + 1 < runs.size(); u += 2) {
    const std::int64_t a = std::max<std::int64_t>(range.lo, runs[u]);
    const std::int64_t b = std::min<std::int64_t>(range.hi, runs[u + 1]);
    if (a < b) {
      lo = std::min(lo, a);
      hi = std::max(hi, b);
    }
  }
  return lo < hi ? IndexRange{lo, hi} : IndexRange{};
}

template <int D, Sensing kSensing>
[[gnu::always_inline]] inline void run_rows(const PassInput& in, std::int64_t row_begin,
                                            std::int64_t row_end, CellSums* sums,
                                            RowScratch& scratch) {
  const Site& site = *in.site;
  const std::vector<double>& xs = site.centres(0);
  const std::vector<double>& ys = site.centres(1);
  const double* zs = D == 3 ? site.centres(2).data() : nullptr;
  const std::int64_t nx = static_cast<std::int64_t>(xs.size());
  const std::int64_t ny = static_cast<std::int64_t>(ys.size());
  const double x_min = site.grid().min()[0];
  const double dx = site.grid().spacing(0);
  const double* weights = site.weights().data();
  constexpr double kNotSeen = -std::numeric_limits<double>::infinity();
  const std::size_t m = in.cameras.size();

  const bool occluded = !in.sight.empty();
  scratch.reserve(static_cast<std::size_t>(nx), m);
  auto& [best_q, best_r, best_s, best_f, best_inv, r, s, f, inv, owner, ranges, lanes] = scratch;

  for (std::int64_t row = row_begin; row < row_end; ++row) {
    const std::int64_t iy = row % ny;
    const double y = ys[static_cast<std::size_t>(iy)];
    const double z = D == 3 ? zs[row / ny] : 0.0;
    std::int64_t lo = nx, hi = 0;
    for (std::size_t i = 0; i < m; ++i) {
      ranges[i] = row_candidates(in.cameras[i], in.sensing, y, z, x_min, dx, nx);
      if (occluded) ranges[i] = clip_to_sight(ranges[i], in.sight[i]->row_runs(row));
      if (ranges[i].lo < ranges[i].hi) {
        lo = std::min(lo, ranges[i].lo);
        hi = std::max(hi, ranges[i].hi);
      }
    }
    if (lo >= hi) continue;
    for (std::int64_t j = lo; j < hi; ++j) {
      best_q[static_cast<std::size_t>(j)] = kNotSeen;
      owner[static_cast<std::size_t>(j)] = -1;
    }

    for (std::size_t i = 0; i < m; ++i) {
      const std::int64_t a = ranges[i].lo, b = ranges[i].hi;
      if (a >= b) continue;
      const KernelCamera& k = in.cameras[i];
      const double dy = y - k.p[1];
      const double dz = D == 3 ? z - k.p[2] : 0.0;
      const double rho2 = dy * dy + dz * dz;
      const double byz = dy * k.v[1] + (D == 3 ? dz * k.v[2] : 0.0);
      // An open site passes no runs: every candidate is in sight.
      visit_cells<kSensing>(k, static_cast<std::int64_t>(i), xs.data(), rho2, byz, a, b,
                            occluded ? in.sight[i]->row_runs(row) : std::span<const std::int32_t>{},
                            scratch);
    }

    // The row's owners come in runs; each run is summed for its owner alone. With wide,
    // overlapping cones a camera's candidate range is several times what it ends up owning,
    // and summing every camera over its whole range was most of the work.
    for (std::size_t i = 0; i < m; ++i) lanes[i] = LaneSums{.next = ranges[i].lo};
    const std::int64_t row_offset = row * nx;
    for (std::int64_t j = lo; j < hi;) {
      const std::int64_t o = owner[static_cast<std::size_t>(j)];
      std::int64_t end = j + 1;
      while (end < hi && owner[static_cast<std::size_t>(end)] == o) ++end;
      if (o >= 0) {
        const auto io = static_cast<std::size_t>(o);
        accumulate_run<D, kSensing>(in.cameras[io], o, ranges[io], j, end, y, z, xs.data(),
                                    weights + row_offset, scratch, lanes[io]);
      }
      j = end;
    }
    for (std::size_t i = 0; i < m; ++i) {
      if (ranges[i].lo < ranges[i].hi) add_row_sums<D, kSensing>(lanes[i], sums[i]);
    }
    if (in.raster != nullptr) {
      for (std::int64_t j = lo; j < hi; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        if (owner[uj] < 0) continue;
        in.raster->owner[static_cast<std::size_t>(row_offset + j)] =
            static_cast<std::int32_t>(owner[uj]);
        in.raster->quality[static_cast<std::size_t>(row_offset + j)] = best_q[uj];
      }
    }
  }
}

}  // namespace ptzcov::coverage::detail
