// Calibration maths: native pan/tilt/zoom <-> (v, alpha), with nearest-reachable clamping.
#include "ptzcov/drivers/calibration.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ptzcov::drivers {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;
// Angles this close to a range's end count as inside: the ends come from linear maps and
// must survive their own round trip.
constexpr double kAngleSlack = 1e-12;

Eigen::Vector3d mount_direction(double pan, double tilt) {
  return {std::cos(tilt) * std::cos(pan), std::cos(tilt) * std::sin(pan), std::sin(tilt)};
}

double lerp_segment(double x, double x0, double x1, double y0, double y1) {
  return y0 + (y1 - y0) * ((x - x0) / (x1 - x0));
}

bool finite(double x) {
  return std::isfinite(x);
}

std::optional<std::string> validate_axis(const AxisMap& a, const std::string& name) {
  if (!finite(a.native_min) || !finite(a.native_max) || !(a.native_min < a.native_max)) {
    return name + ".native: min must be finite and below max";
  }
  if (!finite(a.angle_at_min) || !finite(a.angle_at_max) || a.angle_at_min == a.angle_at_max) {
    return name + ".angle: the two ends must be finite and distinct";
  }
  return std::nullopt;
}

}  // namespace

double AxisMap::to_angle(double native) const {
  return lerp_segment(native, native_min, native_max, angle_at_min, angle_at_max);
}

double AxisMap::to_native(double angle) const {
  return lerp_segment(angle, angle_at_min, angle_at_max, native_min, native_max);
}

double ZoomTable::alpha_lo() const {
  return std::min(points.front().second, points.back().second);
}
double ZoomTable::alpha_hi() const {
  return std::max(points.front().second, points.back().second);
}

double ZoomTable::to_alpha(double native_zoom) const {
  if (native_zoom <= points.front().first) return points.front().second;
  if (native_zoom >= points.back().first) return points.back().second;
  auto hi = std::upper_bound(points.begin(), points.end(), native_zoom,
                             [](double z, const auto& p) { return z < p.first; });
  auto lo = hi - 1;
  return lerp_segment(native_zoom, lo->first, hi->first, lo->second, hi->second);
}

double ZoomTable::to_native(double alpha) const {
  const bool falling = points.back().second < points.front().second;
  // Walk segments in zoom order; alpha is strictly monotone along them.
  auto before = [falling](double a, double b) { return falling ? a > b : a < b; };
  if (!before(points.front().second, alpha)) return points.front().first;
  if (!before(alpha, points.back().second)) return points.back().first;
  auto hi = std::upper_bound(points.begin(), points.end(), alpha,
                             [&](double a, const auto& p) { return before(a, p.second); });
  auto lo = hi - 1;
  return lerp_segment(alpha, lo->second, hi->second, lo->first, hi->first);
}

ZoomTable default_zoom_table(const Lens& lens, double native_min, double native_max, int samples) {
  if (!(lens.zoom_ratio > 1.0) || !(lens.wide_vfov > lens.tele_vfov) || !(lens.tele_vfov > 0.0) ||
      !(lens.wide_vfov < std::numbers::pi) || !(native_min < native_max) || samples < 2) {
    throw std::invalid_argument("default_zoom_table: needs zoom_ratio > 1, pi > wide > tele > 0");
  }
  const double tw = std::tan(0.5 * lens.wide_vfov);
  const double tt = std::tan(0.5 * lens.tele_vfov);
  ZoomTable t;
  t.points.reserve(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(samples - 1);
    const double z = i == samples - 1 ? native_max : native_min + (native_max - native_min) * s;
    const double inv_f = 1.0 / (1.0 + (lens.zoom_ratio - 1.0) * s);  // f_w = 1
    const double tan_alpha = tw + (tt - tw) * (inv_f - 1.0) / (1.0 / lens.zoom_ratio - 1.0);
    t.points.emplace_back(z, std::atan(tan_alpha));
  }
  return t;
}

std::optional<std::string> validate(const Calibration& cal) {
  if (!cal.position.allFinite()) return "position: must be finite";
  const Eigen::Matrix3d& r = cal.mount;
  if (!r.allFinite() || !(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      std::abs(r.determinant() - 1.0) > 1e-6) {
    return "mount: must be a rotation (orthonormal, determinant +1)";
  }
  if (auto e = validate_axis(cal.pan, "pan")) return e;
  if (auto e = validate_axis(cal.tilt, "tilt")) return e;
  if (cal.tilt.angle_lo() < -kHalfPi - kAngleSlack || cal.tilt.angle_hi() > kHalfPi + kAngleSlack) {
    return "tilt.angle: must lie within [-90, 90] degrees";
  }
  const auto& pts = cal.zoom.points;
  if (pts.size() < 2) return "zoom.table: needs at least two points";
  const bool falling = pts[1].second < pts[0].second;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto [z, a] = pts[i];
    if (!finite(z) || !finite(a) || !(a > 0.0) || !(a < kHalfPi)) {
      return "zoom.table[" + std::to_string(i) + "]: alpha must be in (0, 90) degrees";
    }
    if (i == 0) continue;
    if (!(z > pts[i - 1].first)) {
      return "zoom.table[" + std::to_string(i) + "]: native zoom must rise strictly";
    }
    if (falling ? !(a < pts[i - 1].second) : !(a > pts[i - 1].second)) {
      return "zoom.table[" + std::to_string(i) + "]: alpha must be strictly monotone";
    }
  }
  return std::nullopt;
}

Eigen::Vector3d direction(const Calibration& cal, double native_pan, double native_tilt) {
  return cal.mount * mount_direction(cal.pan.to_angle(native_pan), cal.tilt.to_angle(native_tilt));
}

ModelPose to_model(const Calibration& cal, const NativePose& native) {
  return {direction(cal, native.pan, native.tilt), cal.zoom.to_alpha(native.zoom)};
}

NativePose to_native(const Calibration& cal, const Eigen::Vector3d& v, double alpha,
                     const std::optional<NativePose>& hint) {
  const Eigen::Vector3d d = (cal.mount.transpose() * v).normalized();
  const double pan_lo = cal.pan.angle_lo();
  const double pan_hi = cal.pan.angle_hi();
  const double tilt_lo = std::max(cal.tilt.angle_lo(), -kHalfPi);
  const double tilt_hi = std::min(cal.tilt.angle_hi(), kHalfPi);
  const double pan_mid = 0.5 * (pan_lo + pan_hi);
  const double pan_pref = hint ? std::clamp(cal.pan.to_angle(hint->pan), pan_lo, pan_hi) : pan_mid;

  const double horiz = std::hypot(d.x(), d.y());
  const double tilt_star = std::atan2(d.z(), horiz);

  struct Candidate {
    double pan, tilt;
  };
  std::vector<Candidate> candidates;
  if (horiz < 1e-15) {
    // At the pole pan is free: keep the preferred one.
    candidates.push_back({pan_pref, std::clamp(tilt_star, tilt_lo, tilt_hi)});
  } else {
    const double pan_star = std::atan2(d.y(), d.x());
    // Every copy of pan_star (mod 2 pi) inside the range; prefer the one nearest pan_pref.
    const double k_lo = std::ceil((pan_lo - kAngleSlack - pan_star) / kTwoPi);
    const double k_hi = std::floor((pan_hi + kAngleSlack - pan_star) / kTwoPi);
    std::optional<double> best_copy;
    for (double k = k_lo; k <= k_hi; k += 1.0) {
      const double p = std::clamp(pan_star + k * kTwoPi, pan_lo, pan_hi);
      if (!best_copy || std::abs(p - pan_pref) < std::abs(*best_copy - pan_pref)) best_copy = p;
    }
    if (best_copy) candidates.push_back({*best_copy, std::clamp(tilt_star, tilt_lo, tilt_hi)});
    // Otherwise the nearest direction lies on a boundary meridian; on one, the angle to d is
    // a sinusoid in tilt peaking at atan2(B, A), so its clamp or an end of the range wins.
    for (double pb : {pan_lo, pan_hi}) {
      if (best_copy) break;
      const double a = std::cos(tilt_star) * std::cos(pb - pan_star);
      const double b = std::sin(tilt_star);
      for (double t : {std::clamp(std::atan2(b, a), tilt_lo, tilt_hi), tilt_lo, tilt_hi}) {
        candidates.push_back({pb, t});
      }
    }
  }
  const Candidate* best = &candidates.front();
  double best_dot = -2.0;
  for (const auto& c : candidates) {
    const double dot = mount_direction(c.pan, c.tilt).dot(d);
    if (dot > best_dot) {
      best_dot = dot;
      best = &c;
    }
  }
  NativePose out;
  out.pan = std::clamp(cal.pan.to_native(best->pan), cal.pan.native_min, cal.pan.native_max);
  out.tilt = std::clamp(cal.tilt.to_native(best->tilt), cal.tilt.native_min, cal.tilt.native_max);
  out.zoom = cal.zoom.to_native(alpha);
  return out;
}

Eigen::Matrix3d optical_rotation(const Calibration& cal, const NativePose& native) {
  const double p = cal.pan.to_angle(native.pan);
  const double t = cal.tilt.to_angle(native.tilt);
  const Eigen::Vector3d z = cal.mount * mount_direction(p, t);
  const Eigen::Vector3d y = cal.mount * Eigen::Vector3d(std::sin(t) * std::cos(p),
                                                        std::sin(t) * std::sin(p), -std::cos(t));
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

Eigen::Matrix3d rotation_ypr(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace ptzcov::drivers
