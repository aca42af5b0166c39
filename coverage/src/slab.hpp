// The slab test's parameter interval, shared by the scalar form and the sight-set builder so
// that both compute the same bits.
#pragma once

#include <algorithm>

namespace ptzcov::coverage::detail {

// The t in [lo, hi] (initially [0, 1]) where p + t (x - p) lies in every slab clipped so far.
struct SlabSpan {
  double lo = 0.0;
  double hi = 1.0;
  bool empty() const { return !(lo <= hi); }
  // Clips to the slab bmin <= p + t (x - p) <= bmax along one axis.
  void clip(double bmin, double bmax, double p, double x) {
    const double dir = x - p;
    if (dir == 0.0) {
      if (!(bmin <= p && p <= bmax)) hi = -1.0;  // never inside: empty
      return;
    }
    const double t1 = (bmin - p) / dir;
    const double t2 = (bmax - p) / dir;
    lo = std::max(lo, std::min(t1, t2));
    hi = std::min(hi, std::max(t1, t2));
  }
};

}  // namespace ptzcov::coverage::detail
