// Centroidal angles of view: the zero of dH/dalpha for a given centroidal aperture delta.
#pragma once

namespace ptzcov::coverage {

// (15): arccos(1 - ((kappa-1) delta + sqrt((kappa-1)^2 delta^2 + 4 kappa delta)) / (2 kappa)).
// Requires kappa > 0 and delta in (0, 1); throws std::invalid_argument otherwise.
double centroidal_half_angle_unlimited(double delta, double kappa);

// (20): arccos(1 - sqrt(delta)), delta in (0, 1).
double centroidal_half_angle_limited(double delta);

}  // namespace ptzcov::coverage
