// Laws: the discrete-time (24) and continuous-time (22) coverage laws, with physical limits.
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "ptzcov/coverage/camera.hpp"
#include "ptzcov/coverage/diagram.hpp"
#include "ptzcov/coverage/engine.hpp"
#include "ptzcov/coverage/site.hpp"

namespace ptzcov::coverage {

// (24a): every camera turns to its normalised centroidal perspective in `diagram` (computed at
// the cameras' current pose), clamped to its reachable directions.
std::vector<Camera> move_to_centroidal_perspective(const Diagram& diagram,
                                                   std::span<const Camera> cameras);

// (24b): every camera takes the centroidal half-angle of its cell in `diagram` (computed at the
// new directions and the old half-angles), clamped to [alpha_min, alpha_max].
std::vector<Camera> move_to_centroidal_angle(const Diagram& diagram,
                                             std::span<const Camera> cameras);

struct DiscreteStep {
  std::vector<Camera> next;  // (v[k+1], alpha[k+1])
  Diagram start;             // at (v[k], alpha[k]); start.H is H for iteration k
  Diagram turned;            // at (v[k+1], alpha[k])
};

// One iteration k -> k+1 of (24). `start` may be given when already computed at `cameras`.
DiscreteStep discrete_step(Engine& engine, const Site& site, const Model& model,
                           std::span<const Camera> cameras, const Diagram* start = nullptr);

struct ContinuousOptions {
  double dt = 0.1;       // Euler step, > 0
  double k_v = 1.0;      // K_v, > 0
  double k_alpha = 1.0;  // K_alpha, > 0, with dt * K_alpha <= 1 so alpha stays in (0, pi/2)
};

// Throws std::invalid_argument naming the offending option.
void validate(const ContinuousOptions& options);

// One explicit Euler step of (22) from `diagram` (computed at the cameras' current pose); v is
// renormalised, then both targets are clamped to the camera's limits.
std::vector<Camera> continuous_step(const Diagram& diagram, std::span<const Camera> cameras,
                                    const ContinuousOptions& options);

enum class Law { kDiscrete, kContinuous };

struct SimulationOptions {
  Law law = Law::kDiscrete;
  int iterations = 20;
  ContinuousOptions continuous;
  // Called after each iteration with (done, total); for progress reporting.
  std::function<void(int, int)> progress;
};

struct TrajectoryPoint {
  int iteration = 0;
  double H = 0.0;  // at this iteration's pose
  std::vector<Camera> cameras;
};

// iterations + 1 points: the initial pose (iteration 0) and one after each step.
std::vector<TrajectoryPoint> simulate(Engine& engine, const Site& site, const Model& model,
                                      std::vector<Camera> cameras,
                                      const SimulationOptions& options);

}  // namespace ptzcov::coverage
