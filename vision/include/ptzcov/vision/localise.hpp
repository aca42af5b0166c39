// Localisation: a detected tag's pose in the camera into the site frame, through the camera's
// calibration at the pose it measured, with an estimate of how well the sighting fixes the tag.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/vision/detector.hpp"
#include "ptzcov/vision/tag_pose.hpp"

namespace ptzcov::vision {

// The calibration's pinhole at native zoom `zoom` for an image of width x height pixels: square
// pixels, principal point at the image centre, fy = (height / 2) / tan(alpha) (alpha is half the
// vertical angle of view). The image size is the snapshot's own, so a camera that streams a
// different resolution than configured is still measured right.
Intrinsics intrinsics_at(const drivers::Calibration& cal, double zoom, int width, int height);

// The error model behind Sighting::sigma_m. A corner is located to corner_noise_px at a clean
// tag, worse in proportion below margin_reference decision margin; the head's measured pan/tilt
// is good to pointing_noise_rad.
struct LocaliseOptions {
  double corner_noise_px = 0.3;
  double margin_reference = 40.0;
  double pointing_noise_rad = 0.0015;  // about 0.09 degrees: a PTZ head's repeatability
};

struct Sighting {
  std::string family;
  int id = 0;
  double size_m = 0.0;                                 // the tag size the pose was computed with
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // tag centre, site frame (m)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // library tag frame -> site
  double sigma_m = 0.0;                                    // predicted 1-sigma position error (m)
  double distance_m = 0.0;                                 // camera to tag
  double apparent_px = 0.0;                                // mean edge length in the image
  double decision_margin = 0.0;
  double pose_error = 0.0;  // the pose solver's object-space error
};

// The tag's site pose from a detection in a snapshot of `width` x `height` taken at `measured`.
// std::invalid_argument for a non-positive size or image.
Sighting locate(const Detection& detection, double tag_size, const drivers::Calibration& cal,
                const drivers::NativePose& measured, int width, int height,
                const LocaliseOptions& options = {});

}  // namespace ptzcov::vision
