// Calibration: maps a camera's native pan/tilt/zoom to the model's (v, alpha) and back.
//
// Conventions (all angles in radians in this API; configuration files use degrees):
// - Site frame: right-handed, z up, metres (the scenario's environment frame).
// - Mount frame: origin at the camera's optical centre (`position`). Its z axis is the pan
//   axis; pan is a right-handed rotation about +z_m, tilt is the elevation above the mount's
//   x-y plane towards +z_m. Pan 0, tilt 0 looks along +x_m. `mount` rotates mount vectors
//   into the site frame. A level ceiling camera has `mount` = a yaw about z and looks down
//   with negative tilt; a tilted or upside-down mount is just another rotation.
// - Direction: d_m(pan, tilt) = (cos t cos p, cos t sin p, sin t); v = mount * d_m.
// - Optical frame (OpenCV's: x right, y down, z forward), for rendering and projection:
//   z_c = v, y_c = -mount * dd_m/dtilt (the image's up points towards increasing tilt, i.e.
//   zero roll relative to the mount), x_c = y_c x z_c.
// - Native pan/tilt: each axis is linear, native_range.min <-> angle_at_min and
//   native_range.max <-> angle_at_max (either sign, so reversed axes are just swapped ends).
// - Zoom: alpha is HALF the vertical angle of view (the paper's aperture uses vertical
//   angles). The zoom table is a strictly monotone list of (native zoom, alpha) points,
//   linearly interpolated, so native -> alpha -> native is exact on every segment.
// - Reachability: pan in its angle range (a span >= 2 pi wraps: every pan is reachable),
//   tilt within [-pi/2, pi/2] and its range, alpha within the table's ends. A target outside
//   clamps to the reachable direction nearest in angle, and alpha to the nearest end.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ptzcov/drivers/axis_map.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::drivers {

// Native zoom <-> alpha (half the vertical angle of view, radians).
struct ZoomTable {
  std::vector<std::pair<double, double>> points;  // (native zoom, alpha), zoom strictly rising

  double to_alpha(double native_zoom) const;  // clamps to the table's ends
  double to_native(double alpha) const;       // clamps to the table's ends
  double native_min() const { return points.front().first; }
  double native_max() const { return points.back().first; }
  double alpha_lo() const;
  double alpha_hi() const;
};

// A zoom lens as datasheets give it: vertical angles of view (full, radians) at both ends
// and the optical zoom ratio (f_tele / f_wide).
struct Lens {
  double wide_vfov = 0.0;
  double tele_vfov = 0.0;
  double zoom_ratio = 1.0;
};

// Table with `samples` points evenly spaced in native zoom, focal length linear in native
// zoom from f_w to zoom_ratio * f_w. tan(alpha) follows 1/f, pinned to the datasheet angles
// at both ends (where the datasheet is self-consistent this is the exact pinhole law).
ZoomTable default_zoom_table(const Lens& lens, double native_min, double native_max,
                             int samples = 33);

struct Calibration {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d mount = Eigen::Matrix3d::Identity();  // mount -> site
  AxisMap pan;
  AxisMap tilt;
  ZoomTable zoom;
};

// The model's view of a pose.
struct ModelPose {
  Eigen::Vector3d v = Eigen::Vector3d::UnitX();  // unit direction, site frame
  double alpha = 0.0;                            // half vertical angle of view
};

// Empty when valid; otherwise "field: reason" naming the first bad field.
std::optional<std::string> validate(const Calibration& cal);

// Direction in the site frame for native pan/tilt (no clamping: the map is linear).
Eigen::Vector3d direction(const Calibration& cal, double native_pan, double native_tilt);
ModelPose to_model(const Calibration& cal, const NativePose& native);

// Nearest reachable native pose for (v, alpha). `hint` picks among equivalent pans (wrapping
// ranges, or the pole where pan is free): the one nearest the hint's pan.
NativePose to_native(const Calibration& cal, const Eigen::Vector3d& v, double alpha,
                     const std::optional<NativePose>& hint = std::nullopt);

// Columns: the optical frame's x, y, z axes in the site frame.
Eigen::Matrix3d optical_rotation(const Calibration& cal, const NativePose& native);

// Rotation from yaw/pitch/roll (radians), Z-Y-X: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_ypr(double yaw, double pitch, double roll);

}  // namespace ptzcov::drivers
