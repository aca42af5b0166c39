// Scan cells: whether every direction of a cell (a pan interval x a tilt band of the mount's
// angles) lies well inside one view's image, decided exactly rather than by sampling.
#pragma once

#include <array>

#include <Eigen/Core>

namespace ptzcov::vision::scan {

// d_m(pan, tilt) of calibration.hpp, and the optical frame's axes (columns) in the mount frame.
Eigen::Vector3d mount_dir(double pan, double tilt);
Eigen::Matrix3d optical_in_mount(double pan, double tilt);

// x + 2 pi k lies in [lo, hi] for some integer k.
bool in_circular(double x, double lo, double hi);

// Minimum of g . mount_dir(p, t) over [p1, p2] x [t1, t2] (p2 - p1 <= 2 pi, tilts within
// [-pi/2, pi/2]).
double cell_min(const Eigen::Vector3d& g, double p1, double p2, double t1, double t2);

// A view's side planes as inward unit normals in its optical frame: `inner` bound the image
// shrunk by overlap / 2 on every side, `outer` the image itself, which every direction of a cell
// must clear by sin_margin (the sine of the angle a tag's ball takes at the nearest distance).
struct Frustum {
  std::array<Eigen::Vector3d, 4> inner, outer;
  double sin_margin = 0.0;
};
Frustum make_frustum(double alpha, int width, int height, double overlap, double sin_margin);

// Every direction of [p1, p2] x [t1, t2] clears the view's planes at mount angles (pan, tilt).
bool cell_fits(const Frustum& f, double pan, double tilt, double p1, double p2, double t1,
               double t2);

// Largest pan step (<= span) whose cell in band [t1, t2] fits the view at the band's middle
// tilt and the step's middle pan; 0 when none does.
double widest_step(const Frustum& f, double t1, double t2, double span);

// Highest t2 with the cap [-pi/2, t2] inside the view looking down the pan axis (south), or the
// lowest t1 with [t1, pi/2] inside the one looking up it; NaN when no cap fits.
double cap_edge(const Frustum& f, bool south, double limit);

}  // namespace ptzcov::vision::scan
