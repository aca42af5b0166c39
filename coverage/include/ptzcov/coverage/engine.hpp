// Engine: computes conic Voronoi diagrams on a small worker pool it owns (one per core).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "ptzcov/coverage/diagram.hpp"
#include "ptzcov/coverage/sight.hpp"
#include "ptzcov/coverage/site.hpp"

namespace ptzcov::coverage {

struct EngineOptions {
  int threads = 0;  // 0: one per hardware thread. Results never depend on this number.
};

class Engine {
 public:
  explicit Engine(EngineOptions options = {});
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  int threads() const noexcept;

  // The diagram of `cameras` on `site`. Throws std::invalid_argument naming the camera and field
  // when a camera does not fit the site or the model. Deterministic: bit-identical results for
  // the same inputs whatever the thread count. On a site with obstacles each camera sees only
  // its line-of-sight set, computed at the first diagram from its position and kept for the
  // following ones while the position and the site's geometry stay the same.
  Diagram diagram(const Site& site, const Model& model, std::span<const Camera> cameras,
                  const DiagramOptions& options = {});

  // The sets seen from `positions` on `site`, computed on the workers. Throws
  // std::invalid_argument ("positions[i]: inside obstacles[k]") as compute_sight_set does.
  std::vector<SightSet> sight_sets(const Site& site, std::span<const Eigen::VectorXd> positions);

 private:
  std::vector<const SightSet*> sight_sets_for(const Site& site, std::span<const Camera> cameras);

  struct Workers;     // the thread pool and each thread's row buffers
  struct SightCache;  // the sets of recent camera positions, for one site geometry
  std::unique_ptr<Workers> workers_;
  std::unique_ptr<SightCache> sight_cache_;
};

}  // namespace ptzcov::coverage
