// The diagram kernel's inputs and outputs: per-camera constants and per-cell-integral sums.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "lanes.hpp"
#include "ptzcov/coverage/camera.hpp"
#include "ptzcov/coverage/diagram.hpp"
#include "ptzcov/coverage/sight.hpp"
#include "ptzcov/coverage/site.hpp"

// No clones under the sanitizers: the clones' ifunc resolvers run while the dynamic loader
// relocates the program, before the sanitizer's runtime is up, and instrumented they crash there
// (under TSan: SIGSEGV in run_rows_2d's resolver, called from _dl_relocate_object).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define PTZCOV_KERNEL_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define PTZCOV_KERNEL_CLONES
#endif

namespace ptzcov::coverage::detail {

// A camera's constants for one pass, precomputed once instead of per cell.
struct KernelCamera {
  double p[3] = {0, 0, 0};
  double v[3] = {0, 0, 0};
  double c = 1.0;      // cos(alpha)
  double scale = 0.0;  // unlimited: cos^kappa / (1 - c); limited: (lambda + 1) / (1 - c)
  double R = 1.0;
  double inv_two_sigma2 = 0.0;
  double rmax = 0.0;  // limited effective range; +inf when lambda = 0
  double inv_R = 1.0;
  double a_coef = 0.0;  // lambda / ((lambda + 1) R)
  double lambda = 0.0;
  int lambda_int = -1;       // lambda as a small integer, or -1
  bool lambda_half = false;  // lambda is lambda_int + 1/2: (r/R)^lambda_int sqrt(r/R)
  // Seen along x, a cone that holds neither x direction is a wedge about (wy, wz) whose
  // half-angle beta has sin(beta) = sin(alpha) / sin(theta), theta the axis's angle from x: a
  // row, which projects to one point, can meet the cone only inside it.
  bool wedge = false;
  double wy = 0.0, wz = 0.0;
  double cos2_beta = 0.0;  // cos^2(beta), less a margin against rounding
};

KernelCamera make_kernel_camera(const Camera& camera, Sensing sensing);

// Sums over one camera's cell; the engine adds these up across row chunks in a fixed order.
struct CellSums {
  double mass = 0.0;
  double vec[3] = {0, 0, 0};
  double aperture = 0.0;  // limited: integral of (1 - s)(1 - a r) rho phi
  double coverage = 0.0;
  std::int64_t cells = 0;
};

// The x-index range [lo, hi) of a row's cells that may lie in the camera's field of view: a
// superset (padded by a cell) of the exact set, so an explicit per-cell test stays exact.
struct IndexRange {
  std::int64_t lo = 0;
  std::int64_t hi = 0;
};
// One camera's lane-wise partial sums over one row, and the first vector not yet summed.
// Plain arrays, not vector types: a std::vector of over-aligned elements is not reliably
// aligned here, and the vector types' aligned moves fault on it.
struct LaneSums {
  double mass[kLanes]{}, v0[kLanes]{}, v1[kLanes]{}, v2[kLanes]{}, aperture[kLanes]{},
      coverage[kLanes]{};
  std::int64_t cells[kLanes]{};
  double t_mass = 0, t_v0 = 0, t_v1 = 0, t_v2 = 0, t_ap = 0, t_cov = 0;  // one-lane tail
  std::int64_t t_cells = 0;
  std::int64_t next = 0;
};

// Row buffers, kept per thread across passes so that no pass allocates or clears memory.
struct RowScratch {
  // r, s, f, inv: one camera's distance, perspective, resolution factor and 1 / r per cell;
  // best_*: the same of the best camera so far (best_r only in the limited model).
  std::vector<double> best_q, best_r, best_s, best_f, best_inv, r, s, f, inv;
  std::vector<std::int64_t> owner;
  std::vector<IndexRange> ranges;  // per camera: its candidate cells in the row
  std::vector<LaneSums> lanes;     // per camera: its partial sums of the row
  void reserve(std::size_t nx, std::size_t cameras);
};

struct PassInput {
  const Site* site = nullptr;
  Sensing sensing = Sensing::kUnlimited;
  std::span<const KernelCamera> cameras;
  Raster* raster = nullptr;  // written for the rows processed, when non-null
  // One set per camera on a site with obstacles, empty otherwise (every cell in sight).
  std::span<const SightSet* const> sight;
};

// Rows are lines of cells along x: row index iy (2-D) or iy + ny iz (3-D).
// `sums` has one entry per camera and is added to.
void run_rows_2d(const PassInput& in, std::int64_t row_begin, std::int64_t row_end, CellSums* sums,
                 RowScratch& scratch);
void run_rows_3d(const PassInput& in, std::int64_t row_begin, std::int64_t row_end, CellSums* sums,
                 RowScratch& scratch);

IndexRange row_candidates(const KernelCamera& cam, Sensing sensing, double y, double z,
                          double x_min, double dx, std::int64_t nx);

}  // namespace ptzcov::coverage::detail
