// Delegates to apriltag_pose.h's estimate_tag_pose on a detection rebuilt from ours.
//
// Debian's libapriltag exports estimate_tag_pose but none of the matd_* functions, so the
// homography it reads is allocated here in the library's own layout (a matd_t with its data
// inline, as matd_create callocs it), and the pose it returns is released with free(), which is
// all matd_destroy does.
#include "ptzcov/vision/tag_pose.hpp"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>

#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>

namespace ptzcov::vision {

namespace {

bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

struct FreeMatd {
  void operator()(matd_t* m) const noexcept { std::free(m); }
};
using MatdPtr = std::unique_ptr<matd_t, FreeMatd>;

MatdPtr make_matd(unsigned rows, unsigned cols) {
  auto* m = static_cast<matd_t*>(std::calloc(1, sizeof(matd_t) + sizeof(double) * rows * cols));
  if (m == nullptr) throw std::bad_alloc();
  m->nrows = rows;
  m->ncols = cols;
  return MatdPtr(m);
}

}  // namespace

TagPose estimate_pose(const Detection& d, const Intrinsics& k, double tag_size) {
  if (!positive(tag_size)) throw std::invalid_argument("tag_size: must be positive and finite");
  if (!positive(k.fx) || !positive(k.fy)) throw std::invalid_argument("fx, fy: must be positive");
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy))
    throw std::invalid_argument("cx, cy: must be finite");
  apriltag_detection_t det{};
  det.id = d.id;
  det.hamming = d.hamming;
  det.decision_margin = static_cast<float>(d.decision_margin);
  const MatdPtr h = make_matd(3, 3);
  det.H = h.get();
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) MATD_EL(det.H, r, c) = d.homography(r, c);
  }
  for (std::size_t i = 0; i < 4; ++i) {
    det.p[i][0] = d.corners[i].x();
    det.p[i][1] = d.corners[i].y();
  }
  det.c[0] = d.center.x();
  det.c[1] = d.center.y();
  apriltag_detection_info_t info{&det, tag_size, k.fx, k.fy, k.cx, k.cy};
  apriltag_pose_t pose{nullptr, nullptr};
  TagPose out;
  out.error = estimate_tag_pose(&info, &pose);
  const MatdPtr owned_r(pose.R), owned_t(pose.t);
  if (pose.R != nullptr && pose.t != nullptr) {
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned c = 0; c < 3; ++c) out.R(r, c) = MATD_EL(pose.R, r, c);
      out.t[r] = MATD_EL(pose.t, r, 0);
    }
  }
  return out;
}

}  // namespace ptzcov::vision
