#include "kernel_impl.hpp"

namespace ptzcov::coverage::detail {

void run_rows_2d(const PassInput& in, std::int64_t row_begin, std::int64_t row_end, CellSums* sums) {
  run_rows<2>(in, row_begin, row_end, sums);
}

}  // namespace ptzcov::coverage::detail
