// Obstacle: a closed axis-aligned box that takes its cells out of the site and blocks sight.
#pragma once

#include <span>

#include <Eigen/Core>

namespace ptzcov::coverage {

struct Obstacle {
  Eigen::VectorXd min;  // min <= max on every axis; walls are thin boxes
  Eigen::VectorXd max;
};

// Throws std::invalid_argument ("obstacles[k].min: ...") when a box has the wrong dimension, a
// non-finite bound or min > max on some axis.
void validate(std::span<const Obstacle> obstacles, int dim);

// x lies in the closed box: min <= x <= max on every axis.
bool contains(const Obstacle& box, const Eigen::Ref<const Eigen::VectorXd>& x);

// The closed segment from p to x meets the closed box: the slab test on t in [0, 1], with
// t = (bound - p) / (x - p) per axis and an axis along which the segment does not move tested
// as p's coordinate against the slab. Every implementation of the spec computes exactly this.
bool segment_meets(const Obstacle& box, const Eigen::Ref<const Eigen::VectorXd>& p,
                   const Eigen::Ref<const Eigen::VectorXd>& x);

// No box meets the closed segment from p to x.
bool clear_line_of_sight(std::span<const Obstacle> obstacles,
                         const Eigen::Ref<const Eigen::VectorXd>& p,
                         const Eigen::Ref<const Eigen::VectorXd>& x);

}  // namespace ptzcov::coverage
