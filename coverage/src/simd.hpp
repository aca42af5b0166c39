// Fixed-width double/int64 vectors (GCC/Clang vector extensions) for the kernel's select-heavy
// loop, which the auto-vectoriser leaves scalar. Lane-wise IEEE operations, so any width gives
// the same bits as the scalar code.
#pragma once

#include <cstdint>
#include <cstring>

#include "lanes.hpp"

namespace ptzcov::coverage::detail {

using vdouble = double __attribute__((vector_size(kLanes * sizeof(double))));
using vint64 = std::int64_t __attribute__((vector_size(kLanes * sizeof(std::int64_t))));

[[gnu::always_inline]] inline vdouble load(const double* p) {
  vdouble v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, vdouble v) {
  std::memcpy(p, &v, sizeof v);
}
[[gnu::always_inline]] inline vint64 load(const std::int64_t* p) {
  vint64 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(std::int64_t* p, vint64 v) {
  std::memcpy(p, &v, sizeof v);
}
[[gnu::always_inline]] inline vdouble broadcast(double x) {
  return x - vdouble{};
}
[[gnu::always_inline]] inline vint64 broadcast(std::int64_t x) {
  return x - vint64{};
}

}  // namespace ptzcov::coverage::detail
