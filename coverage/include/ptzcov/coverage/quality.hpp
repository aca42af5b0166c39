// Sensing quality of one camera at one point: perspective (1), visibility (5), q (4a)/(4b).
// These scalar forms define the model; the diagram kernels compute the same numbers in bulk.
#pragma once

#include <Eigen/Core>

#include "ptzcov/coverage/camera.hpp"

namespace ptzcov::coverage {

// s(x) = (x - p)^T v / |x - p|, with u := 0 at the camera position (footnote 2).
double perspective(const Camera& camera, const Eigen::Ref<const Eigen::VectorXd>& x);

// Effective range of the limited model, (lambda + 1)/lambda R cos(alpha); infinite when
// lambda = 0 or the model is unlimited.
double range_limit(const Camera& camera, Sensing sensing);

// x is in the camera's field of view (5a)/(5b), tested explicitly: outside both bounds of (4b)
// the two factors are negative and q is positive, so the sign of q is no test.
bool sees(const Camera& camera, Sensing sensing, const Eigen::Ref<const Eigen::VectorXd>& x);

// q(x) of (12) or (17); meaningful where sees() holds.
double quality(const Camera& camera, Sensing sensing, const Eigen::Ref<const Eigen::VectorXd>& x);

}  // namespace ptzcov::coverage
