// The kernel's vector width, apart from the vector types, for headers compiled without AVX.
#pragma once

namespace ptzcov::coverage::detail {

// Four lanes: one AVX2 register, or two SSE2 registers in the baseline build. The lane count
// fixes the order of the partial sums, so changing it changes results in the last bits.
inline constexpr int kLanes = 4;

}  // namespace ptzcov::coverage::detail
