// FixedCamera: a camera that does not move (a fixed lens on a fixed mount), as a PtzCamera with
// no axis: no I/O, it takes part in the diagram with its direction and angle of view.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

class FixedCamera final : public PtzCamera {
 public:
  explicit FixedCamera(std::string id);

  Status connect(Deadline) override { return Status::Ok(); }
  // Always native (0, 0, 0): what fixed_calibration maps to the camera's view.
  Status read(PtzReading& out, Deadline) override;
  Status absolute_move(const MoveRequest& move, Deadline) override;
  Status stop(Deadline) override { return Status::Ok(); }
  Status snapshot(std::vector<std::uint8_t>&, Deadline) override;
  const DeviceInfo& device_info() const override { return info_; }
  const PtzRanges& ranges() const override { return ranges_; }  // no axis

 private:
  DeviceInfo info_;
  PtzRanges ranges_;
};

// The calibration under which native (0, 0, 0) is looking along `direction` (any non-zero
// vector, site frame) with half vertical angle of view `alpha` (radians, in (0, pi/2)): the
// mount's x axis along the direction and its y axis horizontal (x itself when it points
// straight up or down), the pan and tilt axes kFixedAxis, the zoom table alpha at native 0.
// nullopt with the reason when the direction is zero or not finite or alpha is out of range.
std::optional<Calibration> fixed_calibration(const Eigen::Vector3d& position,
                                             const Eigen::Vector3d& direction, double alpha,
                                             std::string& error);

}  // namespace ptzcov::drivers
