// A tag's pose in the camera's optical frame from its detected corners, a pinhole camera and the
// tag's size.
#pragma once

#include <Eigen/Core>

#include "ptzcov/vision/detector.hpp"

namespace ptzcov::vision {

// Pinhole intrinsics in pixels, in the detector's pixel convention (top-left corner at (0, 0)).
struct Intrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};

// p_camera = R * p_tag + t. Camera frame: x right, y down, z forward (OpenCV's). Tag frame as
// the library gives it: origin at the tag's centre, x right and y down on the printed face, z
// into the face (so a tag facing the camera has z along the optical axis).
struct TagPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  // metres
  double error = 0.0;  // the library's object-space error (m^2) of the chosen solution
};

// Orthogonal iteration from the homography, the better of the planar pose's two minima.
// std::invalid_argument when the size or the intrinsics are not positive and finite.
TagPose estimate_pose(const Detection& detection, const Intrinsics& k, double tag_size);

}  // namespace ptzcov::vision
