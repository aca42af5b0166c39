// The vectorisable exp against the C library's, over its whole domain.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fast_exp.hpp"

namespace ptzcov {
namespace {

TEST(FastExp, WithinTwoUlpOfStdExp) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-708.0, 0.0);
  for (int i = 0; i < 200000; ++i) {
    const double x = i < 1000 ? -i * 1e-3 : u(rng);
    const double want = std::exp(x);
    const double got = coverage::detail::exp_nonpositive(x);
    ASSERT_LE(std::abs(got - want), 2.0 * std::abs(std::nextafter(want, 0.0) - want) + 1e-300)
        << "x = " << x;
  }
}

TEST(FastExp, ExactAtZeroAndZeroBelowRange) {
  EXPECT_EQ(coverage::detail::exp_nonpositive(0.0), 1.0);
  EXPECT_EQ(coverage::detail::exp_nonpositive(-709.0), 0.0);
  EXPECT_EQ(coverage::detail::exp_nonpositive(-1e300), 0.0);
}

}  // namespace
}  // namespace ptzcov
