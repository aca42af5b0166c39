// The checks are minima of linear functions over cells: a linear function on the sphere has no
// critical point but its two poles, and along a cell's edge it is a sinusoid in the free angle.
#include "scan_cells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

namespace ptzcov::vision::scan {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
// What every check keeps in hand (a cosine), so that the views the calibration's round trip
// through native units returns still pass.
constexpr double kCellMargin = 1e-9;
constexpr int kBisections = 60;

double min_cos(double u1, double u2) {
  if (in_circular(kPi, u1, u2)) return -1.0;
  return std::min(std::cos(u1), std::cos(u2));
}

std::array<Eigen::Vector3d, 4> side_normals(double tan_x, double tan_y) {
  return {Eigen::Vector3d(-1.0, 0.0, tan_x).normalized(),
          Eigen::Vector3d(1.0, 0.0, tan_x).normalized(),
          Eigen::Vector3d(0.0, -1.0, tan_y).normalized(),
          Eigen::Vector3d(0.0, 1.0, tan_y).normalized()};
}

}  // namespace

Eigen::Vector3d mount_dir(double pan, double tilt) {
  return {std::cos(tilt) * std::cos(pan), std::cos(tilt) * std::sin(pan), std::sin(tilt)};
}

Eigen::Matrix3d optical_in_mount(double pan, double tilt) {
  const Eigen::Vector3d z = mount_dir(pan, tilt);
  const Eigen::Vector3d y(std::sin(tilt) * std::cos(pan), std::sin(tilt) * std::sin(pan),
                          -std::cos(tilt));
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

bool in_circular(double x, double lo, double hi) {
  return x + kTwoPi * std::ceil((lo - x) / kTwoPi) <= hi;
}

double cell_min(const Eigen::Vector3d& g, double p1, double p2, double t1, double t2) {
  const double r = std::hypot(g.x(), g.y());
  const double phi = std::atan2(g.y(), g.x());
  double m = std::numeric_limits<double>::infinity();
  for (double t : {t1, t2}) {
    m = std::min(m, std::cos(t) * r * min_cos(p1 - phi, p2 - phi) + g.z() * std::sin(t));
  }
  for (double p : {p1, p2}) {
    const double a = g.x() * std::cos(p) + g.y() * std::sin(p);
    const double psi = std::atan2(g.z(), a);
    m = std::min(m, std::hypot(a, g.z()) * min_cos(t1 - psi, t2 - psi));
  }
  const double low_tilt = std::atan2(-g.z(), r);
  if (low_tilt > t1 && low_tilt < t2 && (r == 0.0 || in_circular(phi + kPi, p1, p2))) {
    m = -g.norm();
  }
  return m;
}

Frustum make_frustum(double alpha, int width, int height, double overlap, double sin_margin) {
  const double tan_y = std::tan(alpha);
  const double tan_x = tan_y * static_cast<double>(width) / static_cast<double>(height);
  return {side_normals((1.0 - overlap) * tan_x, (1.0 - overlap) * tan_y),
          side_normals(tan_x, tan_y), sin_margin};
}

bool cell_fits(const Frustum& f, double pan, double tilt, double p1, double p2, double t1,
               double t2) {
  const Eigen::Matrix3d r = optical_in_mount(pan, tilt);
  for (const auto& n : f.inner) {
    if (cell_min(r * n, p1, p2, t1, t2) < kCellMargin) return false;
  }
  for (const auto& n : f.outer) {
    if (cell_min(r * n, p1, p2, t1, t2) < f.sin_margin + kCellMargin) return false;
  }
  return true;
}

// Cells about one view are nested, so the test is monotone in the step; the view's frame turns
// with pan, so pan 0 stands for every pan of the row.
double widest_step(const Frustum& f, double t1, double t2, double span) {
  const double tilt = 0.5 * (t1 + t2);
  auto fits = [&](double step) { return cell_fits(f, 0.0, tilt, -0.5 * step, 0.5 * step, t1, t2); };
  if (fits(span)) return span;
  double lo = 1e-9 * span;
  double hi = span;
  if (!fits(lo)) return 0.0;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  return lo;
}

double cap_edge(const Frustum& f, bool south, double limit) {
  const double pole = south ? -0.5 * kPi : 0.5 * kPi;
  auto fits = [&](double edge) {
    return south ? cell_fits(f, 0.0, pole, 0.0, kTwoPi, pole, edge)
                 : cell_fits(f, 0.0, pole, 0.0, kTwoPi, edge, pole);
  };
  if (fits(limit)) return limit;
  double lo = pole, hi = limit;  // lo fits (an empty cap), hi does not
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  return std::abs(lo - pole) < 1e-9 ? std::numeric_limits<double>::quiet_NaN() : lo;
}

}  // namespace ptzcov::vision::scan
