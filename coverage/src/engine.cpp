#include "ptzcov/coverage/engine.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

#include "kernel.hpp"
#include "ptzcov/coverage/centroid.hpp"
#include "sight_builder.hpp"
#include "worker_pool.hpp"

namespace ptzcov::coverage {
namespace {

// Row chunks depend on the grid only, and their sums are added in chunk order, so the result is
// bit-identical whatever the thread count or the order in which threads take chunks.
constexpr std::int64_t kMaxChunks = 64;
constexpr std::size_t kSightCacheEntries = 64;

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
  explicit Workers(int threads)
      : pool(threads),
        scratch(static_cast<std::size_t>(threads)),
        hidden(static_cast<std::size_t>(threads)) {}
  WorkerPool pool;
  std::vector<detail::RowScratch> scratch;        // one per pool slot
  std::vector<std::vector<std::uint8_t>> hidden;  // one per pool slot, for sight sets
};

// Sets are kept for the geometry of the last site seen; a different grid or obstacle list
// starts afresh. Up to kSightCacheEntries positions are kept, least recently used going first,
// so that a planner trying mounts in turn finds each again while memory stays bounded.
struct Engine::SightCache {
  Eigen::VectorXd min, max;
  Eigen::VectorXi resolution;
  std::vector<Obstacle> obstacles;
  struct Entry {
    SightSet set;
    std::uint64_t last_use = 0;
  };
  std::vector<Entry> entries;
  std::uint64_t clock = 0;

  bool matches(const Site& site) const {
    const Grid& g = site.grid();
    if (g.min().size() != min.size() || g.min() != min || g.max() != max ||
        g.resolution() != resolution || site.obstacles().size() != obstacles.size()) {
      return false;
    }
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      if (site.obstacles()[k].min != obstacles[k].min ||
          site.obstacles()[k].max != obstacles[k].max) {
        return false;
      }
    }
    return true;
  }
  void reset(const Site& site) {
    min = site.grid().min();
    max = site.grid().max();
    resolution = site.grid().resolution();
    obstacles = site.obstacles();
    entries.clear();
  }
  const SightSet* find(const Eigen::VectorXd& position) {
    for (Entry& e : entries) {
      if (e.set.position() == position) {
        e.last_use = clock;
        return &e.set;
      }
    }
    return nullptr;
  }
  // Least recently used first, down to `keep` entries (never one this diagram uses).
  void evict(std::size_t keep) {
    if (entries.size() <= keep) return;
    std::sort(entries.begin(), entries.end(),
              [](const Entry& a, const Entry& b) { return a.last_use > b.last_use; });
    entries.resize(keep);
  }
};

Engine::Engine(EngineOptions options)
    : workers_(std::make_unique<Workers>(resolve_threads(options.threads))),
      sight_cache_(std::make_unique<SightCache>()) {}

Engine::~Engine() = default;

int Engine::threads() const noexcept {
  return workers_->pool.threads();
}

std::vector<SightSet> Engine::sight_sets(const Site& site,
                                         std::span<const Eigen::VectorXd> positions) {
  std::vector<SightSetBuilder> builders;
  builders.reserve(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    try {
      builders.emplace_back(site, positions[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("positions[" + std::to_string(i) + "]." + e.what());
    }
  }
  const std::int64_t rows = builders.empty() ? 0 : builders.front().rows();
  const std::int64_t chunks = std::min(rows, kMaxChunks);
  std::vector<SightSetBuilder::RowChunk> parts(builders.size() * static_cast<std::size_t>(chunks));
  workers_->pool.run(parts.size(), [&](std::size_t task, int slot) {
    const std::size_t i = task / static_cast<std::size_t>(chunks);
    const auto c = static_cast<std::int64_t>(task % static_cast<std::size_t>(chunks));
    builders[i].build_rows(rows * c / chunks, rows * (c + 1) / chunks, parts[task],
                           workers_->hidden[static_cast<std::size_t>(slot)]);
  });
  std::vector<SightSet> sets;
  sets.reserve(builders.size());
  for (std::size_t i = 0; i < builders.size(); ++i) {
    sets.push_back(builders[i].assemble(std::span(parts).subspan(
        i * static_cast<std::size_t>(chunks), static_cast<std::size_t>(chunks))));
  }
  return sets;
}

std::vector<const SightSet*> Engine::sight_sets_for(const Site& site,
                                                    std::span<const Camera> cameras) {
  SightCache& cache = *sight_cache_;
  if (!cache.matches(site)) cache.reset(site);
  ++cache.clock;
  std::vector<Eigen::VectorXd> missing;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    // A cached position was checked when its set was built.
    if (cache.find(cameras[i].position) != nullptr) continue;
    const auto& boxes = site.obstacles();
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      if (contains(boxes[k], cameras[i].position)) {
        throw std::invalid_argument("cameras[" + std::to_string(i) +
                                    "].position: inside obstacles[" + std::to_string(k) + "]");
      }
    }
    if (std::find(missing.begin(), missing.end(), cameras[i].position) == missing.end()) {
      missing.push_back(cameras[i].position);
    }
  }
  cache.evict(std::max(kSightCacheEntries, cameras.size()) - missing.size());
  for (SightSet& set : sight_sets(site, missing)) {
    cache.entries.push_back({std::move(set), cache.clock});
  }
  std::vector<const SightSet*> sight;
  sight.reserve(cameras.size());
  for (const Camera& camera : cameras) sight.push_back(cache.find(camera.position));
  return sight;
}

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

  std::vector<const SightSet*> sight;
  if (!site.obstacles().empty()) sight = sight_sets_for(site, cameras);

  Diagram result;
  if (options.raster) {
    const auto cells = static_cast<std::size_t>(site.grid().cell_count());
    result.raster = Raster{std::vector<std::int32_t>(cells, -1), std::vector<double>(cells, 0.0)};
  }
  const detail::PassInput input{&site, model.sensing, kernel_cameras,
                                result.raster ? &*result.raster : nullptr, sight};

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
