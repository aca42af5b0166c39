#include "ptzcov/coverage/engine.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

#include "kernel.hpp"
#include "ptzcov/coverage/centroid.hpp"
#include "worker_pool.hpp"

namespace ptzcov::coverage {
namespace {

// Row chunks depend on the grid only, and their sums are added in chunk order, so the result is
// bit-identical whatever the thread count or the order in which threads take chunks.
constexpr std::int64_t kMaxChunks = 64;

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

CellSummary summarise(const detail::CellSums& sums, const Camera& camera, const Model& model) {
  const auto dim = camera.direction.size();
  CellSummary cell;
  cell.mass = sums.mass;
  cell.cells = sums.cells;
  cell.coverage = sums.coverage;
  cell.empty = !(sums.mass > 0.0);
  if (cell.empty) {
    cell.perspective = (1.0 - model.epsilon) * camera.direction;
    cell.aperture = model.epsilon;
  } else {
    cell.perspective = Eigen::Map<const Eigen::VectorXd>(sums.vec, dim) / sums.mass;
    cell.aperture = model.sensing == Sensing::kUnlimited
                        ? 1.0 - cell.perspective.dot(camera.direction)
                        : sums.aperture / sums.mass;
    // Rounding can only push a cell lying on its camera's axis (a single row of cells) to the
    // ends of (0, 1); the paper's empty-cell default is the meaningful answer there.
    if (!(cell.aperture > 0.0 && cell.aperture < 1.0)) cell.aperture = model.epsilon;
  }
  cell.centroidal_half_angle =
      model.sensing == Sensing::kUnlimited
          ? centroidal_half_angle_unlimited(cell.aperture, camera.params.kappa)
          : centroidal_half_angle_limited(cell.aperture);
  return cell;
}

}  // namespace

void validate(const Model& model) {
  if (!(model.epsilon > 0.0 && model.epsilon < 1.0)) {
    throw std::invalid_argument("epsilon: must be in (0, 1)");
  }
}

struct Engine::Workers {
  explicit Workers(int threads) : pool(threads), scratch(static_cast<std::size_t>(threads)) {}
  WorkerPool pool;
  std::vector<detail::RowScratch> scratch;  // one per pool slot
};

Engine::Engine(EngineOptions options)
    : workers_(std::make_unique<Workers>(resolve_threads(options.threads))) {}

Engine::~Engine() = default;

int Engine::threads() const noexcept { return workers_->pool.threads(); }

Diagram Engine::diagram(const Site& site, const Model& model, std::span<const Camera> cameras,
                        const DiagramOptions& options) {
  validate(model);
  const int dim = site.grid().dim();
  std::vector<detail::KernelCamera> kernel_cameras;
  kernel_cameras.reserve(cameras.size());
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    try {
      validate(cameras[i], dim);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("cameras[" + std::to_string(i) + "]." + e.what());
    }
    kernel_cameras.push_back(detail::make_kernel_camera(cameras[i], model.sensing));
  }

  Diagram result;
  if (options.raster) {
    const auto cells = static_cast<std::size_t>(site.grid().cell_count());
    result.raster = Raster{std::vector<std::int32_t>(cells, -1), std::vector<double>(cells, 0.0)};
  }
  const detail::PassInput input{&site, model.sensing, kernel_cameras,
                                result.raster ? &*result.raster : nullptr};

  const auto& res = site.grid().resolution();
  const std::int64_t rows = dim == 2 ? res[1] : std::int64_t{res[1]} * res[2];
  const std::int64_t chunks = std::min(rows, kMaxChunks);
  const std::size_t m = cameras.size();
  std::vector<detail::CellSums> partial(static_cast<std::size_t>(chunks) * m);
  workers_->pool.run(static_cast<std::size_t>(chunks), [&](std::size_t chunk, int slot) {
    detail::RowScratch& scratch = workers_->scratch[static_cast<std::size_t>(slot)];
    const auto c = static_cast<std::int64_t>(chunk);
    const std::int64_t begin = rows * c / chunks;
    const std::int64_t end = rows * (c + 1) / chunks;
    detail::CellSums* sums = partial.data() + chunk * m;
    if (dim == 2) {
      detail::run_rows_2d(input, begin, end, sums, scratch);
    } else {
      detail::run_rows_3d(input, begin, end, sums, scratch);
    }
  });

  result.cells.reserve(m);
  for (std::size_t i = 0; i < m; ++i) {
    detail::CellSums total;
    for (std::int64_t c = 0; c < chunks; ++c) {
      const auto& p = partial[static_cast<std::size_t>(c) * m + i];
      total.mass += p.mass;
      for (int d = 0; d < 3; ++d) total.vec[d] += p.vec[d];
      total.aperture += p.aperture;
      total.coverage += p.coverage;
      total.cells += p.cells;
    }
    result.cells.push_back(summarise(total, cameras[i], model));
    result.H += total.coverage;
  }
  return result;
}

}  // namespace ptzcov::coverage
