// exp for non-positive arguments, branch-free so that the compiler vectorises the loops using it.
// Within 2 ulp of std::exp on [-708, 0]; 0 below (those weights vanish against any other).
#pragma once

#include <bit>
#include <cstdint>

namespace ptzcov::coverage::detail {

[[gnu::always_inline]] inline double exp_nonpositive(double x) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm's split of ln 2: n * kLn2Hi
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // is exact for |n| < 2^11
  constexpr double kShift = 6755399441055744.0;          // 1.5 * 2^52: rounds to an integer
  const bool underflow = x < -708.0;
  x = underflow ? 0.0 : x;
  const double t = x * kLog2e + kShift;
  const double n = t - kShift;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;  // |r| <= ln2 / 2
  // Taylor series to degree 13: the remainder is below 2^-55 on |r| <= ln2 / 2.
  double p = 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const std::int64_t exponent =
      std::bit_cast<std::int64_t>(t) - std::bit_cast<std::int64_t>(kShift);
  const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(exponent + 1023) << 52);
  return underflow ? 0.0 : p * scale;
}

}  // namespace ptzcov::coverage::detail
