// The diagram kernel for one dimension: visits each row's candidate cells per camera, keeps the
// best camera per cell and adds the owner's terms of (9), (13) and (18) to its sums.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "fast_exp.hpp"
#include "kernel.hpp"

namespace ptzcov::coverage::detail {

// rho = (r / R)^lambda into `out`; small integer exponents (the common case) stay vectorisable.
inline void resolution_power(const KernelCamera& k, const double* r, double* out, std::int64_t a,
                             std::int64_t b) {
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

template <int D>
void run_rows(const PassInput& in, std::int64_t row_begin, std::int64_t row_end,
              CellSums* sums) {
  const Site& site = *in.site;
  const std::vector<double>& xs = site.centres(0);
  const std::vector<double>& ys = site.centres(1);
  const double* zs = D == 3 ? site.centres(2).data() : nullptr;
  const std::int64_t nx = static_cast<std::int64_t>(xs.size());
  const std::int64_t ny = static_cast<std::int64_t>(ys.size());
  const double x_min = site.grid().min()[0];
  const double dx = site.grid().spacing(0);
  const double* weights = site.weights().data();
  const bool limited = in.sensing == Sensing::kLimited;
  const std::size_t m = in.cameras.size();

  const auto n = static_cast<std::size_t>(nx);
  std::vector<double> best_q(n), best_r(n), best_s(n), best_f(n), r(n), s(n), f(n);
  std::vector<std::int32_t> owner(n);
  std::vector<IndexRange> ranges(m);

  for (std::int64_t row = row_begin; row < row_end; ++row) {
    const std::int64_t iy = row % ny;
    const double y = ys[static_cast<std::size_t>(iy)];
    const double z = D == 3 ? zs[row / ny] : 0.0;
    std::int64_t lo = nx, hi = 0;
    for (std::size_t i = 0; i < m; ++i) {
      ranges[i] = row_candidates(in.cameras[i], in.sensing, y, z, x_min, dx, nx);
      if (ranges[i].lo < ranges[i].hi) {
        lo = std::min(lo, ranges[i].lo);
        hi = std::max(hi, ranges[i].hi);
      }
    }
    if (lo >= hi) continue;
    for (std::int64_t j = lo; j < hi; ++j) {
      best_q[static_cast<std::size_t>(j)] = -std::numeric_limits<double>::infinity();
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
      for (std::int64_t j = a; j < b; ++j) {
        const double d0 = xs[static_cast<std::size_t>(j)] - k.p[0];
        const double rr = std::sqrt(d0 * d0 + rho2);
        const double inv = rr > 0.0 ? 1.0 / rr : 0.0;  // u := 0 at the camera (footnote 2)
        rp[j] = rr;
        sp[j] = (d0 * k.v[0] + byz) * inv;
      }
      if (limited) {
        resolution_power(k, rp, fp, a, b);
      } else {
        for (std::int64_t j = a; j < b; ++j) {
          const double t = rp[j] - k.R;
          fp[j] = exp_nonpositive(-(t * t) * k.inv_two_sigma2);
        }
      }
      const auto cam_index = static_cast<std::int32_t>(i);
      double* bq = best_q.data();
      double* br = best_r.data();
      double* bs = best_s.data();
      double* bf = best_f.data();
      std::int32_t* ow = owner.data();
      for (std::int64_t j = a; j < b; ++j) {
        const double sj = sp[j];
        const double rj = rp[j];
        const bool visible = limited ? (sj >= k.c) & (rj <= k.rmax) : sj >= k.c;
        const double q = limited ? k.scale * (sj - k.c) * (k.c - k.a_coef * rj) * fp[j]
                                 : k.scale * (sj - k.c) * fp[j];
        // Strictly greater: ties go to the camera listed first.
        const bool take = visible & (q > bq[j]);
        bq[j] = take ? q : bq[j];
        br[j] = take ? rj : br[j];
        bs[j] = take ? sj : bs[j];
        bf[j] = take ? fp[j] : bf[j];
        ow[j] = take ? cam_index : ow[j];
      }
    }

    const std::int64_t row_offset = row * nx;
    for (std::int64_t j = lo; j < hi; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      const std::int32_t o = owner[uj];
      if (o < 0) continue;
      const KernelCamera& k = in.cameras[static_cast<std::size_t>(o)];
      CellSums& sum = sums[o];
      const double w = weights[row_offset + j];
      const double rr = best_r[uj];
      const double inv = 1.0 / rr;
      const double u0 = (xs[uj] - k.p[0]) * inv;
      const double u1 = (y - k.p[1]) * inv;
      const double u2 = D == 3 ? (z - k.p[2]) * inv : 0.0;
      const double wf = w * best_f[uj];
      sum.mass += wf;
      const double along = limited ? (k.c - k.a_coef * rr) * wf : wf;
      sum.vec[0] += u0 * along;
      sum.vec[1] += u1 * along;
      if constexpr (D == 3) sum.vec[2] += u2 * along;
      if (limited) sum.aperture += (1.0 - best_s[uj]) * (1.0 - k.a_coef * rr) * wf;
      sum.coverage += w * best_q[uj];
      ++sum.cells;
      if (in.raster != nullptr) {
        in.raster->owner[static_cast<std::size_t>(row_offset + j)] = o;
        in.raster->quality[static_cast<std::size_t>(row_offset + j)] = best_q[uj];
      }
    }
  }
}

}  // namespace ptzcov::coverage::detail
