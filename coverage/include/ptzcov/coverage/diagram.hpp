// Diagram: the conic Voronoi diagram (8) of a camera network on a site and its cell integrals.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ptzcov/coverage/camera.hpp"

namespace ptzcov::coverage {

struct Model {
  Sensing sensing = Sensing::kUnlimited;
  double epsilon = 0.01;  // default aperture of an empty cell, in (0, 1)
};

// Throws std::invalid_argument when epsilon is outside (0, 1).
void validate(const Model& model);

// One camera's conic Voronoi cell V_i and the integrals over it.
struct CellSummary {
  double mass = 0.0;                   // mu, (13a) or (18a)
  Eigen::VectorXd perspective;         // centroidal perspective v_V, (13b) or (18b), not normalised
  double aperture = 0.0;               // centroidal aperture delta against the camera's direction
  double centroidal_half_angle = 0.0;  // (15) or (20)
  double coverage = 0.0;               // the cell's share of H
  std::int64_t cells = 0;              // grid cells owned
  // Mass 0 (no owned cell carries weight): v_V = (1 - epsilon) v, delta = epsilon.
  bool empty = true;
};

// Per grid cell: the owning camera's index (-1: seen by none) and its quality there.
struct Raster {
  std::vector<std::int32_t> owner;
  std::vector<double> quality;
};

struct Diagram {
  double H = 0.0;  // (9)
  std::vector<CellSummary> cells;
  std::optional<Raster> raster;  // when requested
};

struct DiagramOptions {
  bool raster = false;
};

}  // namespace ptzcov::coverage
