// View: what one snapshot of a camera could show: the calibration at the measured pose and the
// image's size, so that a tag's absence from it can be told from the tag being out of sight.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ptzcov/coverage/obstacle.hpp"
#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/vision/tag_pose.hpp"

namespace ptzcov::vision {

struct View {
  drivers::Calibration calibration;
  drivers::NativePose pose;  // measured, at rest
  int width = 0;
  int height = 0;
  // The site's boxes: a tag behind one is out of sight, so its absence is no miss.
  std::vector<coverage::Obstacle> obstacles;

  Intrinsics intrinsics() const;
  // Pixel position of a site point, nullopt behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point) const;
  // Whether a tag of edge `size` centred at `point` would be whole in the image, `margin_px`
  // inside its border, and span at least `min_pixels` (so a detector should decode it). The
  // tag's orientation is unknown to the caller: its circumscribed disk, facing the camera, is
  // what must fit, and the span is the edge seen face-on. A box between the camera and the point
  // (a millimetre off it towards the camera, so that a tag lying on a box's face is not hidden by
  // that box) hides it.
  bool should_see(const Eigen::Vector3d& point, double size, double min_pixels,
                  double margin_px = 2.0) const;
};

}  // namespace ptzcov::vision
