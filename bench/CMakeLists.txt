# Benchmarks (Google Benchmark): one discrete iteration (24) on the three reference cases.
add_executable(coverage_bench coverage_bench.cpp)
target_link_libraries(coverage_bench PRIVATE ptzcov_flags ptzcov_scenario benchmark::benchmark)
target_compile_definitions(coverage_bench PRIVATE
  PTZCOV_BENCH_SCENARIOS="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")

# The WebSocket side of scripts/loadbench.sh: many stream clients on one io_context.
if(PTZCOV_BUILD_API)
  find_package(Boost 1.81 REQUIRED)
  add_executable(ws_load ws_load.cpp)
  target_link_libraries(ws_load PRIVATE ptzcov_flags Boost::headers Threads::Threads)
endif()

# A snapshot through decoding and tag detection (what the daemon's detection workers do).
add_executable(vision_bench vision_bench.cpp)
target_link_libraries(vision_bench PRIVATE ptzcov_flags ptzcov_vision ptzcov_camsim benchmark::benchmark)
target_compile_definitions(vision_bench PRIVATE
  PTZCOV_DEMO_SCENE="${PROJECT_SOURCE_DIR}/config/demo-scene.json")
