// Gradient: the partial derivatives (14)/(19) of H with respect to each camera's v and alpha.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "ptzcov/coverage/camera.hpp"
#include "ptzcov/coverage/diagram.hpp"

namespace ptzcov::coverage {

struct CameraGradient {
  Eigen::VectorXd d_direction;  // dH/dv in R^n, (14a) or (19a)
  double d_half_angle = 0.0;    // dH/dalpha, (14b) or (19b) times (lambda + 1), the exact value
  // dH/dv projected on the tangent space of the sphere at v: the direction H climbs fastest.
  Eigen::VectorXd tangent(const Eigen::VectorXd& v) const {
    return d_direction - v * v.dot(d_direction);
  }
};

// From the camera's cell in a diagram computed at the camera's current pose.
CameraGradient gradient(const CellSummary& cell, const Camera& camera, Sensing sensing);

std::vector<CameraGradient> gradients(const Diagram& diagram, std::span<const Camera> cameras,
                                      Sensing sensing);

}  // namespace ptzcov::coverage
