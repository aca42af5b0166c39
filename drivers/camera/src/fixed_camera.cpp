// FixedCamera and the calibration that places its one view.
#include "ptzcov/drivers/fixed_camera.hpp"

#include <cmath>
#include <numbers>

#include "ptzcov/drivers/calibration_spec.hpp"

namespace ptzcov::drivers {

FixedCamera::FixedCamera(std::string id) {
  info_.manufacturer = "ptzcov";
  info_.model = "fixed camera";
  info_.serial = std::move(id);
}

Status FixedCamera::read(PtzReading& out, Deadline) {
  out = {};
  return Status::Ok();
}

Status FixedCamera::absolute_move(const MoveRequest& move, Deadline) {
  if (!move.pan && !move.tilt && !move.zoom) return Status::Ok();
  return Status::Failure(StatusCode::kUnsupported, "absolute_move: a fixed camera has no axis");
}

Status FixedCamera::snapshot(std::vector<std::uint8_t>&, Deadline) {
  return Status::Failure(StatusCode::kUnsupported, "snapshot: a fixed camera has no image here");
}

std::optional<Calibration> fixed_calibration(const Eigen::Vector3d& position,
                                             const Eigen::Vector3d& direction, double alpha,
                                             std::string& error) {
  if (!direction.allFinite() || !(direction.norm() > 0.0)) {
    error = "direction: must be a finite, non-zero vector";
    return std::nullopt;
  }
  if (!(alpha > 0.0) || !(alpha < 0.5 * std::numbers::pi)) {
    error = "half_angle_deg: must be in (0, 90)";
    return std::nullopt;
  }
  const Eigen::Vector3d x = direction.normalized();
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(x);
  if (y.norm() < 1e-9) y = Eigen::Vector3d::UnitY();  // straight up or down: any horizontal
  y.normalize();
  Calibration c;
  c.position = position;
  c.mount.col(0) = x;
  c.mount.col(1) = y;
  c.mount.col(2) = x.cross(y);
  c.pan = kFixedAxis;
  c.tilt = kFixedAxis;
  // Strictly monotone as a table must be; only native 0 is ever read.
  c.zoom.points = {{0.0, alpha}, {1.0, 0.5 * alpha}};
  if (auto e = validate(c)) {
    error = *e;
    return std::nullopt;
  }
  return c;
}

}  // namespace ptzcov::drivers
