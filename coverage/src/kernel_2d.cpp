#include "kernel_impl.hpp"

namespace ptzcov::coverage::detail {

// Compiled for each of PTZCOV_KERNEL_CLONES' targets (x86-64-v4, x86-64-v3 and the baseline),
// picked at load time by the CPU. Without FMA contraction all give the same bits.
PTZCOV_KERNEL_CLONES
void run_rows_2d(const PassInput& in, std::int64_t row_begin, std::int64_t row_end, CellSums* sums,
                 RowScratch& scratch) {
  if (in.sensing == Sensing::kLimited) {
    run_rows<2, Sensing::kLimited>(in, row_begin, row_end, sums, scratch);
  } else {
    run_rows<2, Sensing::kUnlimited>(in, row_begin, row_end, sums, scratch);
  }
}

}  // namespace ptzcov::coverage::detail
