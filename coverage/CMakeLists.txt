# ptzcov_coverage: the pure numeric core (Eigen only): sensing models, conic Voronoi, laws.
add_library(ptzcov_coverage
  src/grid.cpp
  src/density.cpp
  src/camera.cpp
  src/quality.cpp
  src/centroid.cpp
  src/limits.cpp
  src/gradient.cpp
  src/worker_pool.cpp
  src/engine.cpp
  src/site.cpp
  src/obstacle.cpp
  src/sight.cpp
  src/kernel_common.cpp
  src/kernel_2d.cpp
  src/kernel_3d.cpp
  src/laws.cpp)
target_include_directories(ptzcov_coverage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ptzcov_coverage PUBLIC Eigen3::Eigen Threads::Threads PRIVATE ptzcov_flags)
# The diagram kernels are the hot loop: -O3 turns on the vectoriser's full cost model, and
# -fno-math-errno lets sqrt vectorise (errno is never read here), -fno-trapping-math lets
# selects vectorise (FP exception flags are never read; values do not change). -ffp-contract=off (from
# ptzcov_flags) keeps every ISA variant bit-identical, so results never depend on the CPU.
set_source_files_properties(src/kernel_2d.cpp src/kernel_3d.cpp PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-Wno-psabi")
