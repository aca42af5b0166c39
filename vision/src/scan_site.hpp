// The site as one camera reaches it: which points it can point at, the nearest and farthest of
// them, and whether a cell of its mount angles sees any of the site's scanned planes.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ptzcov/drivers/calibration.hpp"

namespace ptzcov::vision::scan {

struct Reach {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d mount = Eigen::Matrix3d::Identity();
  double pan_lo = 0.0, pan_hi = 0.0, tilt_lo = 0.0, tilt_hi = 0.0;  // mount angles
  bool wraps = false;  // the pan range spans a full turn
  double span = 0.0;   // of a row's cells: the pan range, or 2 pi when it wraps
};
Reach make_reach(const drivers::Calibration& cal);

// The camera can point at q (to within 1e-9 rad of its ranges).
bool reachable(const Reach& r, const Eigen::Vector3d& q);

// The rectangle [x0, x1] x [y0, y1] at each of the heights in `planes` (all below the camera).
struct Site {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  std::vector<double> planes;
};

// Distances to the nearest and farthest reachable points of the site; empty (far = 0) when
// there is none.
struct Extent {
  double near = 0.0, far = 0.0;
};
Extent extent(const Reach& r, const Site& site);

// Some direction of [p1, p2] x [t1, t2] (p2 - p1 <= 2 pi) meets the site.
bool sees(const Reach& r, const Site& site, double p1, double p2, double t1, double t2);

}  // namespace ptzcov::vision::scan
