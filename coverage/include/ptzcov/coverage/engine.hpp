// Engine: computes conic Voronoi diagrams on a small worker pool it owns (one per core).
#pragma once

#include <memory>
#include <span>

#include "ptzcov/coverage/diagram.hpp"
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
  // the same inputs whatever the thread count.
  Diagram diagram(const Site& site, const Model& model, std::span<const Camera> cameras,
                  const DiagramOptions& options = {});

 private:
  struct Workers;  // the thread pool and each thread's row buffers
  std::unique_ptr<Workers> workers_;
};

}  // namespace ptzcov::coverage
