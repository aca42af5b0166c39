# Benchmarks (Google Benchmark): one discrete iteration (24) on the three reference cases.
add_executable(coverage_bench coverage_bench.cpp)
target_link_libraries(coverage_bench PRIVATE ptzcov_flags ptzcov_scenario benchmark::benchmark)
target_compile_definitions(coverage_bench PRIVATE
  PTZCOV_BENCH_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
