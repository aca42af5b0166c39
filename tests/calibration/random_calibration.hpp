// Seeded random calibrations and poses, for the property tests of the calibration maps.
#pragma once

#include <random>

#include <Eigen/Core>

#include "ptzcov/drivers/calibration.hpp"

namespace ptzcov::calibration_test {

Eigen::Vector3d random_unit(std::mt19937_64& rng);
Eigen::Matrix3d random_rotation(std::mt19937_64& rng);

// A random camera: generic or degree spaces, axes possibly reversed, partial pan ranges.
drivers::Calibration random_calibration(std::mt19937_64& rng);

// A native pose strictly inside the ranges: at the range ends pan may have an equivalent twin
// (a 360-degree span).
drivers::NativePose random_inside(const drivers::Calibration& c, std::mt19937_64& rng);

}  // namespace ptzcov::calibration_test
