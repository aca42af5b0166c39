// Seeded random calibrations and poses.
#include "random_calibration.hpp"

#include <numbers>
#include <utility>

#include <Eigen/Geometry>

namespace ptzcov::calibration_test {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

drivers::Calibration random_calibration(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  drivers::Calibration c;
  c.position = Eigen::Vector3d(u(rng) * 5, u(rng) * 6.5, 3 + u(rng));
  c.mount = random_rotation(rng);
  const bool generic = u(rng) < 0.5;
  const double pan_span = u(rng) < 0.5 ? 360.0 : 60.0 + 280.0 * u(rng);
  const double pan_start = -180.0 + 90.0 * u(rng);
  c.pan = {generic ? -1.0 : pan_start, generic ? 1.0 : pan_start + pan_span, pan_start * kDeg,
           (pan_start + pan_span) * kDeg};
  const double t0 = -90.0 + 60.0 * u(rng);
  const double t1 = t0 + 20.0 + (90.0 - t0 - 20.0) * u(rng);
  c.tilt = {generic ? 0.0 : t0, generic ? 1.0 : t1, t0 * kDeg, t1 * kDeg};
  if (u(rng) < 0.5) std::swap(c.tilt.angle_at_min, c.tilt.angle_at_max);
  if (u(rng) < 0.3) std::swap(c.pan.angle_at_min, c.pan.angle_at_max);
  const drivers::Lens lens{(20.0 + 40.0 * u(rng)) * kDeg, (1.0 + 4.0 * u(rng)) * kDeg,
                           10.0 + 20.0 * u(rng)};
  c.zoom = drivers::default_zoom_table(lens, 0.0, generic ? 1.0 : 9999.0);
  return c;
}

drivers::NativePose random_inside(const drivers::Calibration& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.001, 0.999);
  auto pick = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  return {pick(c.pan.native_min, c.pan.native_max), pick(c.tilt.native_min, c.tilt.native_max),
          pick(c.zoom.native_min(), c.zoom.native_max())};
}

}  // namespace ptzcov::calibration_test
