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
                                              const double* s, const double* f, std::int64_t cam,
                                              std::int64_t a, std::int64_t b, double* best_q,
                                              double* best_r, double* best_s, double* best_f,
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
    store(best_r + j, take ? rj : load(best_r + j));
    if constexpr (limited) store(best_s + j, take ? sj : load(best_s + j));  // only (18c) needs s
    store(best_f + j, take ? fj : load(best_f + j));
    store(owner + j, take ? index : load(owner + j));
  }
  for (; j < b; ++j) {  // the same operations, one lane
    double q = limited ? k.scale * (s[j] - k.c) * (k.c - k.a_coef * r[j]) * f[j]
                       : k.scale * (s[j] - k.c) * f[j];
    q = s[j] >= k.c ? q : kNotSeen;
    if constexpr (limited) q = r[j] <= k.rmax ? q : kNotSeen;
    if (q > best_q[j]) {
      best_q[j] = q;
      best_r[j] = r[j];
      if constexpr (limited) best_s[j] = s[j];
      best_f[j] = f[j];
      owner[j] = cam;
    }
  }
}

// Adds one row's cells owned by camera `cam` to its sums: mass, the perspective vector, the
// limited model's aperture integral, its share of H and the cell count. Lane-wise partial sums
// in a fixed order, so the result does not depend on the ISA.
template <int D, Sensing kSensing>
[[gnu::always_inline]] inline void accumulate_owned(const KernelCamera& k, std::int64_t cam,
                                                    IndexRange range, double y, double z,
                                                    const double* xs, const double* w,
                                                    const double* best_q, const double* best_r,
                                                    const double* best_s, const double* best_f,
                                                    const std::int64_t* owner, CellSums& sum) {
  constexpr bool limited = kSensing == Sensing::kLimited;
  const vdouble zero{}, one = broadcast(1.0), px = broadcast(k.p[0]), c = broadcast(k.c);
  const vdouble a_coef = broadcast(k.a_coef);
  const vdouble dy = broadcast(y - k.p[1]), dz = broadcast(D == 3 ? z - k.p[2] : 0.0);
  const vint64 index = broadcast(cam);
  vdouble mass{}, v0{}, v1{}, v2{}, aperture{}, coverage{};
  vint64 cells{};
  std::int64_t j = range.lo;
  for (; j + kLanes <= range.hi; j += kLanes) {
    const vint64 own = load(owner + j) == index;
    // Lanes this camera does not own may hold any finite or infinite leftovers: every term is
    // selected, never multiplied by a zero mask.
    const vdouble r = load(best_r + j);
    const vdouble inv = one / (own ? r : one);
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
  double t_mass = 0, t_v0 = 0, t_v1 = 0, t_v2 = 0, t_ap = 0, t_cov = 0;
  std::int64_t t_cells = 0;
  for (; j < range.hi; ++j) {  // the same terms, one lane
    if (owner[j] != cam) continue;
    const double r = best_r[j], inv = 1.0 / r;
    const double wf = w[j] * best_f[j];
    const double along = limited ? (k.c - k.a_coef * r) * wf : wf;
    t_mass += wf;
    t_v0 += (xs[j] - k.p[0]) * inv * along;
    t_v1 += (y - k.p[1]) * inv * along;
    if constexpr (D == 3) t_v2 += (z - k.p[2]) * inv * along;
    if constexpr (limited) t_ap += (1.0 - best_s[j]) * (1.0 - k.a_coef * r) * wf;
    t_cov += w[j] * best_q[j];
    ++t_cells;
  }
  const auto reduce = [](vdouble v, double tail) {
    double total = tail;
    for (int lane = 0; lane < kLanes; ++lane) total += v[lane];
    return total;
  };
  sum.mass += reduce(mass, t_mass);
  sum.vec[0] += reduce(v0, t_v0);
  sum.vec[1] += reduce(v1, t_v1);
  if constexpr (D == 3) sum.vec[2] += reduce(v2, t_v2);
  if constexpr (limited) sum.aperture += reduce(aperture, t_ap);
  sum.coverage += reduce(coverage, t_cov);
  for (int lane = 0; lane < kLanes; ++lane) t_cells += cells[lane];
  sum.cells += t_cells;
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
  constexpr bool limited = kSensing == Sensing::kLimited;
  constexpr double kNotSeen = -std::numeric_limits<double>::infinity();
  const std::size_t m = in.cameras.size();

  const bool occluded = !in.sight.empty();
  scratch.reserve(static_cast<std::size_t>(nx), m);
  auto& [best_q, best_r, best_s, best_f, r, s, f, owner, ranges] = scratch;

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
      double* rp = r.data();
      double* sp = s.data();
      double* fp = f.data();
      const auto visit = [&](std::int64_t va, std::int64_t vb) {
        for (std::int64_t j = va; j < vb; ++j) {
          const double d0 = xs[static_cast<std::size_t>(j)] - k.p[0];
          const double rr = std::sqrt(d0 * d0 + rho2);
          // u := 0 at the camera (footnote 2); the guard keeps the division free of traps.
          const double inv = rr > 0.0 ? 1.0 / (rr > 0.0 ? rr : 1.0) : 0.0;
          rp[j] = rr;
          sp[j] = (d0 * k.v[0] + byz) * inv;
          if constexpr (!limited) {  // in the same pass: r is still in a register
            const double t = rr - k.R;
            fp[j] = exp_nonpositive(-(t * t) * k.inv_two_sigma2);
          }
        }
        if constexpr (limited) resolution_power(k, rp, fp, va, vb);
        blend_best<kSensing>(k, rp, sp, fp, static_cast<std::int64_t>(i), va, vb, best_q.data(),
                             best_r.data(), best_s.data(), best_f.data(), owner.data());
      };
      if (!occluded) {
        visit(a, b);
        continue;
      }
      // Only the cells in sight: the others keep whatever camera saw them before, or nobody.
      const auto runs = in.sight[i]->row_runs(row);
      for (std::size_t u = 0; u + 1 < runs.size(); u += 2) {
        const std::int64_t va = std::max<std::int64_t>(a, runs[u]);
        const std::int64_t vb = std::min<std::int64_t>(b, runs[u + 1]);
        if (va < vb) visit(va, vb);
      }
    }

    const std::int64_t row_offset = row * nx;
    for (std::size_t i = 0; i < m; ++i) {
      if (ranges[i].lo >= ranges[i].hi) continue;  // a camera owns only cells it sees
      accumulate_owned<D, kSensing>(in.cameras[i], static_cast<std::int64_t>(i), ranges[i], y, z,
                                    xs.data(), weights + row_offset, best_q.data(), best_r.data(),
                                    best_s.data(), best_f.data(), owner.data(), sums[i]);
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
