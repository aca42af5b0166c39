#include "ptzcov/coverage/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "slab.hpp"

namespace ptzcov::coverage {

void validate(std::span<const Obstacle> obstacles, int dim) {
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const std::string at = "obstacles[" + std::to_string(k) + "].";
    const Obstacle& b = obstacles[k];
    if (b.min.size() != dim) {
      throw std::invalid_argument(at + "min: expected " + std::to_string(dim) + " numbers");
    }
    if (b.max.size() != dim) {
      throw std::invalid_argument(at + "max: expected " + std::to_string(dim) + " numbers");
    }
    for (int d = 0; d < dim; ++d) {
      const std::string axis = "[" + std::to_string(d) + "]";
      if (!std::isfinite(b.min[d])) throw std::invalid_argument(at + "min" + axis + ": not finite");
      if (!std::isfinite(b.max[d])) throw std::invalid_argument(at + "max" + axis + ": not finite");
      if (b.min[d] > b.max[d]) {
        throw std::invalid_argument(at + "max" + axis + ": must be >= min" + axis);
      }
    }
  }
}

bool contains(const Obstacle& box, const Eigen::Ref<const Eigen::VectorXd>& x) {
  for (Eigen::Index d = 0; d < x.size(); ++d) {
    if (!(box.min[d] <= x[d] && x[d] <= box.max[d])) return false;
  }
  return true;
}

bool segment_meets(const Obstacle& box, const Eigen::Ref<const Eigen::VectorXd>& p,
                   const Eigen::Ref<const Eigen::VectorXd>& x) {
  detail::SlabSpan t;
  for (Eigen::Index d = 0; d < x.size() && !t.empty(); ++d) {
    t.clip(box.min[d], box.max[d], p[d], x[d]);
  }
  return !t.empty();
}

bool clear_line_of_sight(std::span<const Obstacle> obstacles,
                         const Eigen::Ref<const Eigen::VectorXd>& p,
                         const Eigen::Ref<const Eigen::VectorXd>& x) {
  return std::none_of(obstacles.begin(), obstacles.end(),
                      [&](const Obstacle& b) { return segment_meets(b, p, x); });
}

}  // namespace ptzcov::coverage
