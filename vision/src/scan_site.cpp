// Exact geometry of the scanned planes seen from the camera: candidates for the nearest and
// farthest points, and the range of tilt over a convex polygon of a plane (whose edges are
// great-circle arcs).
#include "scan_site.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "scan_cells.hpp"

namespace ptzcov::vision::scan {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kHalfPi = 0.5 * kPi;
// Directions this close (radians) to the reachable range's edge count as inside: the ends come
// from linear maps, and candidates computed on them must survive the round trip.
constexpr double kSlack = 1e-9;

using Polygon = std::vector<Eigen::Vector3d>;  // convex, in one plane, counter-clockwise from +z

Polygon rectangle(const Site& s, double z) {
  return {{s.x0, s.y0, z}, {s.x1, s.y0, z}, {s.x1, s.y1, z}, {s.x0, s.y1, z}};
}

// The part of `poly` where n . (q - c) >= 0.
Polygon clip(const Polygon& poly, const Eigen::Vector3d& n, const Eigen::Vector3d& c) {
  Polygon out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    const double va = n.dot(a - c), vb = n.dot(b - c);
    if (va >= 0.0) out.push_back(a);
    if ((va >= 0.0) != (vb >= 0.0)) out.push_back(a + (va / (va - vb)) * (b - a));
  }
  return out;
}

// The point where the ray from c along d meets the polygon's plane lies inside the polygon.
bool ray_inside(const Polygon& poly, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  if (poly.size() < 3) return false;
  const double z = poly.front().z();
  if (!(d.z() * (z - c.z()) > 0.0)) return false;
  const Eigen::Vector3d p = c + ((z - c.z()) / d.z()) * d;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d e = poly[(i + 1) % poly.size()] - poly[i];
    const Eigen::Vector3d w = p - poly[i];
    if (e.x() * w.y() - e.y() * w.x() < 0.0) return false;
  }
  return true;
}

// [min, max] of up . u over the directions u from c to the polygon.
std::array<double, 2> sine_range(const Polygon& poly, const Eigen::Vector3d& c,
                                 const Eigen::Vector3d& up) {
  double lo = 1.0, hi = -1.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d a = (poly[i] - c).normalized();
    const Eigen::Vector3d b = (poly[(i + 1) % poly.size()] - c).normalized();
    lo = std::min(lo, up.dot(a));
    hi = std::max(hi, up.dot(a));
    const Eigen::Vector3d e = b - b.dot(a) * a;
    if (e.norm() < 1e-15) continue;
    const double end = std::atan2(a.cross(b).norm(), a.dot(b));
    const double ea = up.dot(a), eb = up.dot(e.normalized());
    const double psi = std::atan2(eb, ea);  // up . u(theta) = R cos(theta - psi)
    if (in_circular(psi, 0.0, end)) hi = std::max(hi, std::hypot(ea, eb));
    if (in_circular(psi + kPi, 0.0, end)) lo = std::min(lo, -std::hypot(ea, eb));
  }
  if (ray_inside(poly, c, up)) hi = 1.0;
  if (ray_inside(poly, c, -up)) lo = -1.0;
  return {lo, hi};
}

Extent extent_on(const Reach& r, const Site& site, double z) {
  const Eigen::Vector3d c = r.position;
  const Eigen::Vector3d up = r.mount.col(2);  // the pan axis, site frame
  const Polygon corner = rectangle(site, z);
  std::vector<double> pan_ends, tilt_ends;
  if (!r.wraps) pan_ends = {r.pan_lo, r.pan_hi};
  for (double t : {r.tilt_lo, r.tilt_hi}) {
    if (std::abs(t) < kHalfPi - 1e-12) tilt_ends.push_back(t);
  }
  Polygon cand;
  auto on_edge = [&](const Eigen::Vector3d& q0, const Eigen::Vector3d& e, double s) {
    if (s >= 0.0 && s <= 1.0) cand.push_back(q0 + s * e);
  };
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d& q0 = corner[i];
    const Eigen::Vector3d e = corner[(i + 1) % 4] - q0;
    const Eigen::Vector3d x0 = q0 - c;
    cand.push_back(q0);
    on_edge(q0, e, -x0.dot(e) / e.squaredNorm());  // nearest point of the edge's line
    for (double p : pan_ends) {
      const Eigen::Vector3d n = r.mount * Eigen::Vector3d(-std::sin(p), std::cos(p), 0.0);
      if (n.dot(e) != 0.0) on_edge(q0, e, -n.dot(x0) / n.dot(e));
    }
    for (double t : tilt_ends) {
      // (up . x)^2 = sin^2 t |x|^2 along x0 + s e; the other nappe fails reachable() below.
      const double s2 = std::sin(t) * std::sin(t);
      const double ue = up.dot(e), ux = up.dot(x0);
      const double a = ue * ue - s2 * e.squaredNorm();
      const double b = 2.0 * (ux * ue - s2 * x0.dot(e));
      const double k = ux * ux - s2 * x0.squaredNorm();
      if (std::abs(a) < 1e-15 * e.squaredNorm()) {
        if (b != 0.0) on_edge(q0, e, -k / b);
        continue;
      }
      const double disc = b * b - 4.0 * a * k;
      if (disc < -1e-12 * b * b) continue;
      const double root = std::sqrt(std::max(disc, 0.0));
      on_edge(q0, e, (-b - root) / (2.0 * a));
      on_edge(q0, e, (-b + root) / (2.0 * a));
    }
  }
  auto hit = [&](const Eigen::Vector3d& d) {
    if (d.z() * (z - c.z()) > 0.0) cand.push_back(c + ((z - c.z()) / d.z()) * d);
  };
  // The foot of the camera on the plane, and its nearest points on the pan planes' lines.
  cand.emplace_back(c.x(), c.y(), z);
  for (double p : pan_ends) {
    const Eigen::Vector3d n = r.mount * Eigen::Vector3d(-std::sin(p), std::cos(p), 0.0);
    const Eigen::Vector3d line = n.cross(Eigen::Vector3d::UnitZ());
    if (line.norm() < 1e-12) continue;
    // The point of the line nearest c: in the pan plane, at height z, below c along n x line.
    const Eigen::Vector3d across = line.cross(n).normalized();
    if (std::abs(across.z()) > 1e-12) cand.push_back(c + ((z - c.z()) / across.z()) * across);
  }
  // The range's corners (the poles among them, where pan does not matter).
  const std::vector<double> corner_pans = r.wraps ? std::vector<double>{0.0} : pan_ends;
  for (double p : corner_pans) {
    for (double t : {r.tilt_lo, r.tilt_hi}) hit(r.mount * mount_dir(p, t));
  }
  // Along the conic of tilt t the distance is |z - c.z| / |d_z|, extreme where d_z is.
  const Eigen::Vector3d site_up = r.mount.transpose() * Eigen::Vector3d::UnitZ();
  const double phi = std::atan2(site_up.y(), site_up.x());
  for (double t : tilt_ends) {
    for (double p : {phi, phi + kPi, 0.0}) hit(r.mount * mount_dir(p, t));
  }
  Extent out{std::numeric_limits<double>::infinity(), 0.0};
  for (const auto& q : cand) {
    const double tol = 1e-9 * (1.0 + std::abs(q.x()) + std::abs(q.y()));
    if (q.x() < site.x0 - tol || q.x() > site.x1 + tol || q.y() < site.y0 - tol ||
        q.y() > site.y1 + tol || !reachable(r, q)) {
      continue;
    }
    out.near = std::min(out.near, (q - c).norm());
    out.far = std::max(out.far, (q - c).norm());
  }
  return out;
}

}  // namespace

Reach make_reach(const drivers::Calibration& cal) {
  Reach r;
  r.position = cal.position;
  r.mount = cal.mount;
  r.pan_lo = cal.pan.angle_lo();
  r.pan_hi = cal.pan.angle_hi();
  r.tilt_lo = std::max(cal.tilt.angle_lo(), -kHalfPi);
  r.tilt_hi = std::min(cal.tilt.angle_hi(), kHalfPi);
  r.wraps = r.pan_hi - r.pan_lo >= kTwoPi;
  r.span = r.wraps ? kTwoPi : r.pan_hi - r.pan_lo;
  return r;
}

bool reachable(const Reach& r, const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = r.mount.transpose() * (q - r.position);
  const double horiz = std::hypot(d.x(), d.y());
  if (horiz == 0.0 && d.z() == 0.0) return false;
  const double tilt = std::atan2(d.z(), horiz);
  if (tilt < r.tilt_lo - kSlack || tilt > r.tilt_hi + kSlack) return false;
  if (r.wraps || horiz < 1e-12 * std::abs(d.z())) return true;
  return in_circular(std::atan2(d.y(), d.x()), r.pan_lo - kSlack, r.pan_hi + kSlack);
}

// The distance is convex, so its maximum over the reachable part K of a plane's rectangle is at
// an extreme point of K's hull, on K's boundary: a rectangle corner, where a range edge (pan
// plane, tilt cone) crosses a rectangle edge, a corner of the range, or where the distance peaks
// along a tilt cone's conic. Its minimum is the camera's foot when that is in K, or else on the
// boundary too: at one of those points, or the nearest point of a rectangle edge or pan line.
// Every one of those is a candidate.
Extent extent(const Reach& r, const Site& site) {
  Extent out{std::numeric_limits<double>::infinity(), 0.0};
  for (double z : site.planes) {
    const Extent e = extent_on(r, site, z);
    out.near = std::min(out.near, e.near);
    out.far = std::max(out.far, e.far);
  }
  if (out.far == 0.0) out.near = 0.0;
  return out;
}

// A pan wedge of at most pi is the intersection of two half-spaces through the pan axis; over
// the rectangle clipped to it the tilt takes every value between its extremes (the polygon is
// convex, so connected), and those are exact.
bool sees(const Reach& r, const Site& site, double p1, double p2, double t1, double t2) {
  const double width = p2 - p1;
  if (width > kPi + 1e-12 && width < kTwoPi - 1e-12) {
    const double mid = 0.5 * (p1 + p2);
    return sees(r, site, p1, mid, t1, t2) || sees(r, site, mid, p2, t1, t2);
  }
  const Eigen::Vector3d up = r.mount.col(2);
  const Eigen::Vector3d n1 = r.mount * Eigen::Vector3d(-std::sin(p1), std::cos(p1), 0.0);
  const Eigen::Vector3d n2 = r.mount * Eigen::Vector3d(std::sin(p2), -std::cos(p2), 0.0);
  for (double z : site.planes) {
    Polygon poly = rectangle(site, z);
    if (width < kTwoPi - 1e-12) poly = clip(clip(poly, n1, r.position), n2, r.position);
    if (poly.empty()) continue;
    const auto [lo, hi] = sine_range(poly, r.position, up);
    if (lo <= std::sin(t2) + 1e-12 && hi >= std::sin(t1) - 1e-12) return true;
  }
  return false;
}

}  // namespace ptzcov::vision::scan
