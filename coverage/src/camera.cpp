#include "ptzcov/coverage/camera.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/LU>
#include <string>

namespace ptzcov::coverage {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

void require_vector(const Eigen::VectorXd& v, int dim, const std::string& name) {
  require(v.size() == dim, name + ": expected " + std::to_string(dim) + " components, got " +
                               std::to_string(v.size()));
  require(v.allFinite(), name + ": must be finite");
}

void validate_direction_limit(const DirectionLimit& limit, int dim) {
  if (const auto* cone = std::get_if<ConeLimit>(&limit)) {
    require_vector(cone->axis, dim, "limits.cone.axis");
    require(std::abs(cone->axis.norm() - 1.0) < 1e-9, "limits.cone.axis: must be a unit vector");
    require(std::isfinite(cone->half_angle) && cone->half_angle >= 0.0,
            "limits.cone.half_angle: must be finite and >= 0");
  } else if (const auto* pt = std::get_if<PanTiltLimit>(&limit)) {
    require(pt->frame.rows() == dim && pt->frame.cols() == dim,
            "limits.pan_tilt.frame: expected a " + std::to_string(dim) + "x" + std::to_string(dim) +
                " matrix");
    require(pt->frame.allFinite(), "limits.pan_tilt.frame: must be finite");
    const Eigen::MatrixXd gram = pt->frame.transpose() * pt->frame;
    require((gram - Eigen::MatrixXd::Identity(dim, dim)).cwiseAbs().maxCoeff() < 1e-9,
            "limits.pan_tilt.frame: columns must be orthonormal");
    if (dim == 3) {
      require(pt->frame.determinant() > 0.0, "limits.pan_tilt.frame: must be right-handed");
    }
    require(std::isfinite(pt->pan_min) && std::isfinite(pt->pan_max) && pt->pan_min <= pt->pan_max,
            "limits.pan_tilt.pan: need finite pan_min <= pan_max");
    require(std::isfinite(pt->tilt_min) && std::isfinite(pt->tilt_max) &&
                pt->tilt_min <= pt->tilt_max && pt->tilt_min >= -std::numbers::pi / 2 &&
                pt->tilt_max <= std::numbers::pi / 2,
            "limits.pan_tilt.tilt: need -90 deg <= tilt_min <= tilt_max <= 90 deg");
  }
}

}  // namespace

void validate(const Camera& camera, int dim) {
  require_vector(camera.position, dim, "position");
  require_vector(camera.direction, dim, "direction");
  require(std::abs(camera.direction.norm() - 1.0) < 1e-9, "direction: must be a unit vector");
  require(std::isfinite(camera.half_angle) && camera.half_angle > 0.0 &&
              camera.half_angle < std::numbers::pi / 2,
          "half_angle: must be in (0, 90) degrees");
  const auto& p = camera.params;
  require(std::isfinite(p.R) && p.R > 0.0, "R: must be finite and > 0");
  require(std::isfinite(p.kappa) && p.kappa > 0.0, "kappa: must be finite and > 0");
  require(std::isfinite(p.sigma) && p.sigma > 0.0, "sigma: must be finite and > 0");
  require(std::isfinite(p.lambda) && p.lambda >= 0.0, "lambda: must be finite and >= 0");
  const auto& l = camera.limits;
  require(std::isfinite(l.alpha_min) && std::isfinite(l.alpha_max) && l.alpha_min >= 0.0 &&
              l.alpha_max <= std::numbers::pi / 2 && l.alpha_min <= l.alpha_max,
          "limits.half_angle: need 0 <= alpha_min <= alpha_max <= 90 degrees");
  validate_direction_limit(l.direction, dim);
}

}  // namespace ptzcov::coverage
