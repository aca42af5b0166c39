#include <algorithm>
#include <cmath>
#include <limits>

#include "kernel.hpp"
#include "ptzcov/coverage/quality.hpp"

namespace ptzcov::coverage::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Along the row x(e) = p + (e, dy, dz): forward (d.v >= 0) and inside the double cone
// ((d.v)^2 >= c^2 |d|^2). Their intersection, the forward cone on a line, is an interval.
struct RowCone {
  double vx, byz, rho2, c;
  bool contains(double e) const {
    const double dv = e * vx + byz;
    return dv >= 0.0 && dv * dv >= c * c * (e * e + rho2);
  }
};

// The interval of e where the row is in the forward cone, as [lo, hi] (lo > hi: empty).
// Boundaries can only be roots of the quadratic or of the forward condition; each piece between
// consecutive roots is tested at an interior point and the passing pieces' hull is returned.
void cone_interval(const RowCone& rc, double& lo, double& hi) {
  const double A = rc.vx * rc.vx - rc.c * rc.c;
  const double B = rc.byz * rc.vx;
  const double C = rc.byz * rc.byz - rc.c * rc.c * rc.rho2;
  double roots[3];
  int n = 0;
  if (rc.vx != 0.0) roots[n++] = -rc.byz / rc.vx;
  bool quadratic_roots = false;
  double q1 = 0.0, q2 = 0.0;
  if (A != 0.0) {
    const double disc = B * B - A * C;
    if (disc >= 0.0) {
      // The stable form avoids cancellation when A is tiny (axis near the cone's surface).
      const double qs = -(B + std::copysign(std::sqrt(disc), B));
      q1 = qs / A;
      q2 = qs != 0.0 ? C / qs : q1;
      roots[n++] = q1;
      roots[n++] = q2;
      quadratic_roots = true;
    }
  } else if (B != 0.0) {
    roots[n++] = -C / (2.0 * B);
  }
  lo = kInf;
  hi = -kInf;
  if (n == 0) {
    if (rc.contains(0.0)) lo = -kInf, hi = kInf;
    return;
  }
  std::sort(roots, roots + n);
  if (rc.contains(roots[0] - (1.0 + std::abs(roots[0])))) lo = -kInf, hi = roots[0];
  for (int i = 0; i + 1 < n; ++i) {
    if (rc.contains(0.5 * (roots[i] + roots[i + 1]))) {
      lo = std::min(lo, roots[i]);
      hi = std::max(hi, roots[i + 1]);
    }
  }
  if (rc.contains(roots[n - 1] + (1.0 + std::abs(roots[n - 1])))) {
    lo = std::min(lo, roots[n - 1]);
    hi = kInf;
  }
  if (lo > hi && quadratic_roots) {
    // A tangent line touches the cone in (at most) a point: keep it, the cell test decides.
    lo = std::min(q1, q2);
    hi = std::max(q1, q2);
  }
}

}  // namespace

void RowScratch::reserve(std::size_t nx, std::size_t cameras) {
  // Growing only: contents left from earlier rows are never read before being written, except
  // in lanes that the kernel's selects discard.
  for (auto* v : {&best_q, &best_r, &best_s, &best_f, &best_inv, &r, &s, &f, &inv}) {
    if (v->size() < nx) v->resize(nx);
  }
  if (owner.size() < nx) owner.resize(nx);
  if (ranges.size() < cameras) ranges.resize(cameras);
  if (lanes.size() < cameras) lanes.resize(cameras);
}

KernelCamera make_kernel_camera(const Camera& camera, Sensing sensing) {
  KernelCamera k;
  const auto dim = camera.position.size();
  for (Eigen::Index d = 0; d < dim; ++d) {
    k.p[d] = camera.position[d];
    k.v[d] = camera.direction[d];
  }
  const auto& p = camera.params;
  k.c = std::cos(camera.half_angle);
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - k.v[0] * k.v[0]));
  const double sin_alpha = std::sin(camera.half_angle);
  if (sin_alpha < sin_theta * (1.0 - 1e-6)) {
    const double sin_beta = sin_alpha / sin_theta;
    k.wedge = true;
    k.wy = k.v[1] / sin_theta;
    k.wz = k.v[2] / sin_theta;
    k.cos2_beta = std::max(0.0, 1.0 - sin_beta * sin_beta - 1e-9);
  }
  k.R = p.R;
  k.inv_R = 1.0 / p.R;
  k.lambda = p.lambda;
  if (sensing == Sensing::kUnlimited) {
    k.scale = std::pow(k.c, p.kappa) / (1.0 - k.c);
    k.inv_two_sigma2 = 1.0 / (2.0 * p.sigma * p.sigma);
    k.rmax = kInf;
  } else {
    k.scale = (p.lambda + 1.0) / (1.0 - k.c);
    k.a_coef = p.lambda / ((p.lambda + 1.0) * p.R);
    k.rmax = range_limit(camera, sensing);
    if (p.lambda == std::floor(p.lambda) && p.lambda <= 4.0) {
      k.lambda_int = static_cast<int>(p.lambda);
    } else if (p.lambda - 0.5 == std::floor(p.lambda - 0.5) && p.lambda <= 4.5) {
      // Half-integer exponents (1.5 is common for a softer range) as powers times a square
      // root, which vectorises where pow does not: pow is most of an iteration's time otherwise.
      k.lambda_int = static_cast<int>(p.lambda - 0.5);
      k.lambda_half = true;
    }
  }
  return k;
}

IndexRange row_candidates(const KernelCamera& cam, Sensing sensing, double y, double z,
                          double x_min, double dx, std::int64_t nx) {
  const double dy = y - cam.p[1];
  const double dz = z - cam.p[2];
  const RowCone rc{cam.v[0], dy * cam.v[1] + dz * cam.v[2], dy * dy + dz * dz, cam.c};
  // The range bound first: it rejects most rows of a 3-D grid for the price of a comparison.
  double range = std::numeric_limits<double>::infinity();
  if (sensing == Sensing::kLimited && std::isfinite(cam.rmax)) {
    const double h2 = cam.rmax * cam.rmax - rc.rho2;
    if (h2 < 0.0) return {};
    range = std::sqrt(h2);
  }
  if (cam.wedge) {  // most rows of a narrow cone miss it: cheaper than solving on the line
    const double along = dy * cam.wy + dz * cam.wz;
    if (along < 0.0 || along * along < cam.cos2_beta * rc.rho2) return {};
  }
  double lo, hi;
  cone_interval(rc, lo, hi);
  lo = std::max(lo, -range);
  hi = std::min(hi, range);
  if (!(lo <= hi)) return {};
  // Cell j's centre is x_min + (j + 1/2) dx; widen by a cell on each side against rounding.
  const auto to_index = [&](double e) { return (cam.p[0] + e - x_min) / dx - 0.5; };
  const double jlo = std::isfinite(lo) ? std::floor(to_index(lo)) - 1.0 : 0.0;
  const double jhi = std::isfinite(hi) ? std::ceil(to_index(hi)) + 2.0 : static_cast<double>(nx);
  const double n = static_cast<double>(nx);
  const auto a = static_cast<std::int64_t>(std::clamp(jlo, 0.0, n));
  const auto b = static_cast<std::int64_t>(std::clamp(jhi, 0.0, n));
  return {a, b};
}

}  // namespace ptzcov::coverage::detail
