#include "ptzcov/coverage/gradient.hpp"

#include <cmath>
#include <stdexcept>

namespace ptzcov::coverage {

CameraGradient gradient(const CellSummary& cell, const Camera& camera, Sensing sensing) {
  const double c = std::cos(camera.half_angle);
  const double one_c = 1.0 - c;
  const double mu = cell.mass;
  const double delta = cell.aperture;
  const auto& p = camera.params;
  CameraGradient g;
  if (sensing == Sensing::kUnlimited) {
    const double ck = std::pow(c, p.kappa);
    g.d_direction = mu * ck / one_c * cell.perspective;
    g.d_half_angle = -mu * std::tan(camera.half_angle) * ck / (one_c * one_c) *
                     (p.kappa * one_c * one_c - ((p.kappa - 1.0) * one_c + 1.0) * delta);
  } else {
    g.d_direction = mu * (p.lambda + 1.0) / one_c * cell.perspective;
    // The paper's (19b) drops the positive factor (lambda + 1); it is kept here so that the
    // value is the derivative itself (the finite-difference tests hold it to that).
    g.d_half_angle = -(p.lambda + 1.0) * mu * std::sin(camera.half_angle) / (one_c * one_c) *
                     (one_c * one_c - delta);
  }
  if (cell.empty) {
    g.d_direction.setZero();
    g.d_half_angle = 0.0;
  }
  return g;
}

std::vector<CameraGradient> gradients(const Diagram& diagram, std::span<const Camera> cameras,
                                      Sensing sensing) {
  if (diagram.cells.size() != cameras.size()) {
    throw std::invalid_argument("cameras: count differs from the diagram's cells");
  }
  std::vector<CameraGradient> out;
  out.reserve(cameras.size());
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    out.push_back(gradient(diagram.cells[i], cameras[i], sensing));
  }
  return out;
}

}  // namespace ptzcov::coverage
