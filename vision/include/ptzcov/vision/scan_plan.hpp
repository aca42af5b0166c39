// Scan planner: the views one camera visits, at one zoom, to see every floor point it can reach
// with a tag there whole and big enough in at least one snapshot (issue 9's search for tags).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ptzcov/drivers/calibration.hpp"
#include "ptzcov/drivers/ptz_camera.hpp"

namespace ptzcov::vision {

struct ScanOptions {
  double tag_size_m = 0.0;       // edge of the tags looked for (> 0)
  double min_tag_pixels = 24.0;  // apparent edge wanted at the farthest reachable point (> 0)
  double overlap = 0.2;          // fraction of the image neighbouring views share, [0, 0.9)
  int max_views = 200;           // the plan stops there (complete = false), >= 1
  // Planes scanned besides the floor (z = site_min.z), e.g. table tops; each within the box.
  // A plane not below the camera is skipped: a tag lying on it faces away.
  std::vector<double> heights;
};

struct ScanView {
  drivers::NativePose pose;                              // reachable (drivers::to_native)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // of the pose, site frame
  double half_angle = 0.0;                               // alpha of the pose's zoom
  int row = 0;  // its tilt row, counting rows with views from the lowest tilt
};

// Guarantee of a complete plan (complete = true). Let r = tag_size_m * sqrt(2) / 2, the radius
// of the disk around a tag's corners, and call a point q of the site rectangle
// [min.x, max.x] x [min.y, max.y] at the floor or one of `heights` below the camera reachable
// when the camera can point at it: the direction q - position has a pan within the pan range
// (mod 2 pi) and a tilt within the tilt range, the mount's angles of the calibration. Then
// every reachable q has one view whose image (width x height, fy = fx = (height / 2) /
// tan(half_angle), principal point at the centre) holds
//   1. the whole ball of radius r around q: every point of it projects into [0, width] x
//      [0, height], so a tag of tag_size_m centred on q is whole in that view whatever its
//      orientation (flat on the floor or not); and
//   2. q itself at least overlap / 2 of the image's width inside its left and right edges and
//      overlap / 2 of its height inside its top and bottom (|u - w/2| <= (1 - overlap) w / 2,
//      |v - h/2| <= (1 - overlap) h / 2): no point is seen only near the edge of an image, and
//      views that cover neighbouring points overlap by about `overlap` of the image or more.
// Resolution: when resolution_met, a tag of tag_size_m at far_distance_m (the exact farthest
// reachable point) spans f * tag_size_m / far_distance_m >= min_tag_pixels pixels (f at the
// plan's half_angle; a tag seen obliquely is foreshortened below this fronto-parallel figure).
struct ScanPlan {
  std::vector<ScanView> views;   // in visiting order: rows of rising tilt, serpentine in pan
  double half_angle = 0.0;       // alpha of every view, radians
  double zoom = 0.0;             // its native zoom
  double far_distance_m = 0.0;   // camera to the farthest reachable point (0: none)
  double near_distance_m = 0.0;  // and to the nearest: it sets the margin a tag's ball needs
  double far_tag_pixels = 0.0;   // f * tag_size_m / far_distance_m at half_angle
  int rows = 0;                  // tilt rows holding views
  bool resolution_met = true;    // false: even the narrowest zoom is too wide, or near tags
                                 // needed a wider one (see note)
  bool complete = true;          // false: max_views cut the plan, or no view could hold a tag
  std::string note;              // why a flag is down, or why the plan is empty; else empty
};

// The zoom: the widest alpha (fewest views) with f * tag_size_m / far_distance_m >=
// min_tag_pixels, clamped to the zoom table; widened, if need be, until the ball around a tag at
// the nearest reachable point spans at most half the image height (tan alpha >= 2 r /
// near_distance_m), since in a narrower view hardly any position holds such a tag whole.
//
// The views: the mount's tilt range in rows (a reachable pole may be one view looking along the
// pan axis), each row's cells the widest pan step for which every direction of a cell (the step
// x the row's tilt band) meets 1. and 2. in the cell's view, with the ball's margin taken at
// near_distance_m. Those checks are exact (minima of linear functions over the cell), and so is
// the test that decides which cells a row needs: those with a direction meeting the site's
// rectangle at a scanned plane; they are laid greedily from where the row starts to see the
// site, to an eighth of a step, and only they get views. Rows run from the lowest tilt up; along
// a row pan is monotone in native units (no move across the pan range's ends), each row starting
// at the end nearer the previous row's last view.
//
// std::invalid_argument naming the field for an invalid calibration ("cal: ..."), a box that is
// not finite or empty in x or y (z may be flat), a non-positive image size, or a bad option.
ScanPlan plan_scan(const drivers::Calibration& cal, const Eigen::Vector3d& site_min,
                   const Eigen::Vector3d& site_max, int width, int height,
                   const ScanOptions& options);

}  // namespace ptzcov::vision
