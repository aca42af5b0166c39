// The same pinhole as localisation (intrinsics_at), so "should see" and "did see" agree.
#include "ptzcov/vision/view.hpp"

#include <algorithm>
#include <cmath>

#include "ptzcov/vision/localise.hpp"

namespace ptzcov::vision {

Intrinsics View::intrinsics() const {
  return intrinsics_at(calibration, pose.zoom, width, height);
}

std::optional<Eigen::Vector2d> View::project(const Eigen::Vector3d& point) const {
  const Eigen::Matrix3d optical = drivers::optical_rotation(calibration, pose);
  const Eigen::Vector3d pc = optical.transpose() * (point - calibration.position);
  if (pc.z() <= 1e-9) return std::nullopt;
  const Intrinsics k = intrinsics();
  return Eigen::Vector2d(k.fx * pc.x() / pc.z() + k.cx, k.fy * pc.y() / pc.z() + k.cy);
}

bool View::should_see(const Eigen::Vector3d& point, double size, double min_pixels,
                      double margin_px) const {
  const auto px = project(point);
  if (!px) return false;
  const Intrinsics k = intrinsics();
  const double distance = (point - calibration.position).norm();
  const double edge_px = k.fy * size / distance;
  if (edge_px < min_pixels) return false;
  const double radius_px = edge_px * std::sqrt(0.5) + margin_px;
  if (!(px->x() >= radius_px && px->x() <= width - radius_px && px->y() >= radius_px &&
        px->y() <= height - radius_px)) {
    return false;
  }
  if (obstacles.empty()) return true;
  const Eigen::Vector3d off_surface =
      point + std::min(1e-3, distance) * (calibration.position - point) / distance;
  return coverage::clear_line_of_sight(obstacles, calibration.position, off_surface);
}

}  // namespace ptzcov::vision
