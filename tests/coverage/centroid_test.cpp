// The centroidal half-angles (15) and (20) are the zeros of dH/dalpha, (14b) and (19b).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ptzcov/coverage/centroid.hpp"

namespace ptzcov {
namespace {

TEST(Centroid, UnlimitedAngleZeroesEq14b) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const double delta = 1e-6 + (1 - 2e-6) * u(rng);
    const double kappa = 0.1 + 20.0 * u(rng);
    const double a = coverage::centroidal_half_angle_unlimited(delta, kappa);
    ASSERT_GT(a, 0.0);
    ASSERT_LT(a, M_PI / 2);
    const double y = 1 - std::cos(a);
    ASSERT_NEAR(kappa * y * y - ((kappa - 1) * y + 1) * delta, 0.0, 1e-12 * (1 + kappa));
  }
}

TEST(Centroid, LimitedAngleZeroesEq19b) {
  for (double delta = 1e-6; delta < 1.0; delta += 1e-3) {
    const double a = coverage::centroidal_half_angle_limited(delta);
    ASSERT_GT(a, 0.0);
    ASSERT_LT(a, M_PI / 2);
    ASSERT_NEAR(std::pow(1 - std::cos(a), 2), delta, 1e-12);
  }
}

TEST(Centroid, RejectsApertureOutsideOpenUnitInterval) {
  EXPECT_THROW(coverage::centroidal_half_angle_unlimited(0.0, 3.0), std::invalid_argument);
  EXPECT_THROW(coverage::centroidal_half_angle_unlimited(1.0, 3.0), std::invalid_argument);
  EXPECT_THROW(coverage::centroidal_half_angle_unlimited(0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(coverage::centroidal_half_angle_limited(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace ptzcov
