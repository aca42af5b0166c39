// Camera pose from the calibration, tag pose from the corners; the error model is first order.
#include "ptzcov/vision/localise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ptzcov::vision {

Intrinsics intrinsics_at(const drivers::Calibration& cal, double zoom, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image: width and height must be > 0");
  const double alpha = cal.zoom.to_alpha(zoom);
  const double f = 0.5 * height / std::tan(alpha);
  return {f, f, 0.5 * width, 0.5 * height};
}

Sighting locate(const Detection& d, double tag_size, const drivers::Calibration& cal,
                const drivers::NativePose& measured, int width, int height,
                const LocaliseOptions& o) {
  const Intrinsics k = intrinsics_at(cal, measured.zoom, width, height);
  const TagPose pose = estimate_pose(d, k, tag_size);
  const Eigen::Matrix3d optical = drivers::optical_rotation(cal, measured);
  Sighting s;
  s.family = d.family;
  s.id = d.id;
  s.size_m = tag_size;
  s.position = cal.position + optical * pose.t;
  s.rotation = optical * pose.R;
  s.distance_m = pose.t.norm();
  s.apparent_px = d.apparent_size();
  s.decision_margin = d.decision_margin;
  s.pose_error = pose.error;
  // Depth comes from the tag's apparent scale (relative error ~ corner noise over the edge
  // length, averaged over four edges); the two lateral axes from the centre's pixel position and
  // from the head's pointing.
  const double corner_px =
      o.corner_noise_px * std::max(1.0, o.margin_reference / std::max(d.decision_margin, 1.0));
  const double depth = s.distance_m * corner_px / (2.0 * std::max(s.apparent_px, 1.0));
  const double lateral = s.distance_m * std::hypot(corner_px / (2.0 * k.fy), o.pointing_noise_rad);
  s.sigma_m = std::sqrt(depth * depth + 2.0 * lateral * lateral);
  return s;
}

}  // namespace ptzcov::vision
